// SPDX-License-Identifier: MIT
#pragma once
/// The wire format between polyvol and its TetGen helper executable `polyvol-tetgen`.
/// Standard library only: the helper includes this header and links nothing of polyvol.
///
/// One message (request or response), all integers and reals in the machine's native byte
/// order (helper and caller run on the same machine), no padding:
///
///   offset  type               field
///   0       char[4]            magic "PVTG"
///   4       u32                version (1)
///   8       u32                kind: 1 = request, 2 = response
///   12      u32                switch_bytes (0 in a response)
///   16      char[switch_bytes] TetGen switches, e.g. "pzQq1.5/10a0.1" (no NUL)
///   ..      u64                n_points
///   ..      u32                n_attributes (values per point)
///   ..      f64[3 n_points]    x y z of each point
///   ..      f64[n_attributes n_points]  attributes, point by point
///   ..      u32                corners: 3 (request: closed surface triangles), 4 (response:
///                              tetrahedra) or 0 (request: a point set, no cells)
///   ..      u64                n_cells
///   ..      i32[corners n_cells]  0-based point indices
///
/// The message ends there; trailing bytes are an error.
///
/// The helper's exit code says what happened (see exit_code_meaning()).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace polyvol::tetgen_wire {

inline constexpr char magic[4] = {'P', 'V', 'T', 'G'};
inline constexpr std::uint32_t version = 1;

enum class Kind : std::uint32_t { request = 1, response = 2 };

struct Message {
    Kind kind = Kind::request;
    std::string switches;
    std::vector<double> points;      ///< n_points x 3
    std::uint32_t n_attributes = 0;
    std::vector<double> attributes;  ///< n_points x n_attributes
    std::uint32_t corners = 0;       ///< 0, 3 or 4
    std::vector<std::int32_t> cells; ///< n_cells x corners

    std::size_t n_points() const { return points.size() / 3; }
    std::size_t n_cells() const { return corners == 0 ? 0 : cells.size() / corners; }
};

/// A malformed message: what is wrong and at which byte.
class FormatError : public std::runtime_error {
public:
    FormatError(const std::string& what, std::size_t offset)
        : std::runtime_error(what + " (byte " + std::to_string(offset) + ")"), offset_(offset) {}
    std::size_t offset() const { return offset_; }

private:
    std::size_t offset_;
};

/// Exit codes of polyvol-tetgen.
namespace exit_code {
inline constexpr int ok = 0;
inline constexpr int usage = 64;          ///< bad command line
inline constexpr int bad_request = 65;    ///< the request is not a valid message
inline constexpr int io = 74;             ///< cannot read the request or write the response
inline constexpr int internal = 70;       ///< a C++ exception other than TetGen's int
inline constexpr int tetgen_base = 100;   ///< TetGen threw the int x: exit code 100 + x
}  // namespace exit_code

/// What TetGen's thrown (or, from a TetGen built without TETLIBRARY, exit()) code x means.
inline const char* tetgen_code_meaning(int x) {
    switch (x) {
        case 1: return "out of memory";
        case 2: return "internal error in TetGen (a TetGen bug, or a badly degenerate input)";
        case 3: return "the surface intersects itself";
        case 4: return "an input feature is smaller than TetGen's tolerance";
        case 5: return "two input facets are too close to each other";
        case 10: return "input error (e.g. all points coplanar, too few points, or a bad facet)";
        default: return "unknown TetGen error";
    }
}

/// What an exit code of polyvol-tetgen means.
inline std::string exit_code_meaning(int code) {
    switch (code) {
        case exit_code::ok: return "success";
        case exit_code::usage: return "the helper was called with a bad command line";
        case exit_code::bad_request: return "the helper could not parse the request";
        case exit_code::io: return "the helper could not read its request or write its response";
        case exit_code::internal: return "the helper failed with an unexpected C++ exception";
        default: break;
    }
    if (code > exit_code::tetgen_base && code < exit_code::tetgen_base + 30)
        return "TetGen stopped with error " + std::to_string(code - exit_code::tetgen_base) + ": " +
               tetgen_code_meaning(code - exit_code::tetgen_base);
    if (code >= 1 && code <= 10)  // TetGen called exit() itself
        return "TetGen exited with code " + std::to_string(code) + ": " + tetgen_code_meaning(code);
    return "unknown exit code " + std::to_string(code);
}

namespace detail {

// resize + memcpy rather than insert: GCC 12 warns falsely (-Wstringop-overflow) on the latter.
inline void put_bytes(std::vector<std::uint8_t>& out, const void* p, std::size_t n) {
    if (n == 0) return;
    const std::size_t at = out.size();
    out.resize(at + n);
    std::memcpy(out.data() + at, p, n);
}

template <class T>
void put(std::vector<std::uint8_t>& out, const T& v) {
    put_bytes(out, &v, sizeof(T));
}

template <class T>
void put_array(std::vector<std::uint8_t>& out, const std::vector<T>& v) {
    put_bytes(out, v.data(), v.size() * sizeof(T));
}

class Reader {
public:
    explicit Reader(std::span<const std::uint8_t> bytes) : bytes_(bytes) {}
    template <class T>
    T get(const char* what) {
        need(sizeof(T), what);
        T v;
        std::memcpy(&v, bytes_.data() + at_, sizeof(T));
        at_ += sizeof(T);
        return v;
    }
    template <class T>
    void get_array(std::vector<T>& out, std::uint64_t n, const char* what) {
        if (n > (bytes_.size() - at_) / sizeof(T))
            throw FormatError(std::string("message ends early: ") + what + " needs " +
                                  std::to_string(n) + " values",
                              at_);
        out.resize(static_cast<std::size_t>(n));
        if (n == 0) return;  // memcpy from or to a null pointer is undefined even for 0 bytes
        std::memcpy(out.data(), bytes_.data() + at_, static_cast<std::size_t>(n) * sizeof(T));
        at_ += static_cast<std::size_t>(n) * sizeof(T);
    }
    void need(std::size_t n, const char* what) const {
        if (n > bytes_.size() - at_)
            throw FormatError(std::string("message ends early reading ") + what, at_);
    }
    std::size_t at() const { return at_; }
    std::size_t size() const { return bytes_.size(); }
    const std::uint8_t* here() const { return bytes_.data() + at_; }
    void advance(std::size_t n) { at_ += n; }

private:
    std::span<const std::uint8_t> bytes_;
    std::size_t at_ = 0;
};

}  // namespace detail

/// Throws std::invalid_argument when the arrays' sizes do not agree with each other.
inline std::vector<std::uint8_t> encode(const Message& m) {
    if (m.points.size() % 3 != 0) throw std::invalid_argument("points is not a multiple of 3");
    if (m.attributes.size() != m.n_points() * m.n_attributes)
        throw std::invalid_argument("attributes do not match n_points x n_attributes");
    if (m.corners != 0 && m.corners != 3 && m.corners != 4)
        throw std::invalid_argument("corners must be 0, 3 or 4");
    if ((m.corners == 0 && !m.cells.empty()) || (m.corners != 0 && m.cells.size() % m.corners != 0))
        throw std::invalid_argument("cells is not a multiple of corners");
    std::vector<std::uint8_t> out;
    out.reserve(64 + m.switches.size() + 8 * (m.points.size() + m.attributes.size()) + 4 * m.cells.size());
    detail::put_bytes(out, magic, 4);
    detail::put(out, version);
    detail::put(out, static_cast<std::uint32_t>(m.kind));
    detail::put(out, static_cast<std::uint32_t>(m.switches.size()));
    detail::put_bytes(out, m.switches.data(), m.switches.size());
    detail::put(out, static_cast<std::uint64_t>(m.n_points()));
    detail::put(out, m.n_attributes);
    detail::put_array(out, m.points);
    detail::put_array(out, m.attributes);
    detail::put(out, m.corners);
    detail::put(out, static_cast<std::uint64_t>(m.n_cells()));
    detail::put_array(out, m.cells);
    return out;
}

/// Throws FormatError naming the byte at fault. Cell indices are checked against n_points.
inline Message decode(std::span<const std::uint8_t> bytes) {
    detail::Reader r(bytes);
    r.need(4, "magic");
    if (std::memcmp(r.here(), magic, 4) != 0) throw FormatError("not a polyvol-tetgen message (magic)", 0);
    r.advance(4);
    if (const auto v = r.get<std::uint32_t>("version"); v != version)
        throw FormatError("unsupported message version " + std::to_string(v), 4);
    Message m;
    const auto kind = r.get<std::uint32_t>("kind");
    if (kind != 1 && kind != 2) throw FormatError("bad message kind " + std::to_string(kind), 8);
    m.kind = static_cast<Kind>(kind);
    const auto n_switch = r.get<std::uint32_t>("switch length");
    r.need(n_switch, "switches");
    m.switches.assign(reinterpret_cast<const char*>(r.here()), n_switch);
    r.advance(n_switch);
    const auto n_points = r.get<std::uint64_t>("n_points");
    if (n_points > 0x7fffffffu) throw FormatError("too many points for TetGen", r.at() - 8);
    m.n_attributes = r.get<std::uint32_t>("n_attributes");
    r.get_array(m.points, 3 * n_points, "points");
    r.get_array(m.attributes, n_points * m.n_attributes, "attributes");
    const std::size_t corners_at = r.at();
    m.corners = r.get<std::uint32_t>("corners");
    if (m.corners != 0 && m.corners != 3 && m.corners != 4)
        throw FormatError("corners must be 0, 3 or 4, not " + std::to_string(m.corners), corners_at);
    const auto n_cells = r.get<std::uint64_t>("n_cells");
    if (m.corners == 0 && n_cells != 0) throw FormatError("cells without corners", r.at() - 8);
    const std::size_t cells_at = r.at();
    r.get_array(m.cells, n_cells * m.corners, "cells");
    for (std::size_t i = 0; i < m.cells.size(); ++i)
        if (m.cells[i] < 0 || static_cast<std::uint64_t>(m.cells[i]) >= n_points)
            throw FormatError("cell index " + std::to_string(m.cells[i]) + " out of range",
                              cells_at + 4 * i);
    if (r.at() != r.size()) throw FormatError("trailing bytes after the message", r.at());
    return m;
}

}  // namespace polyvol::tetgen_wire
