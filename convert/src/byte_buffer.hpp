// SPDX-License-Identifier: MIT
#pragma once
/// Internal to convert/: an output file assembled in memory (written in one go, or streamed
/// to the file as it grows) through write_file_atomically, and small helpers every format
/// reader shares.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "polyvol/convert/file_io.hpp"
#include "polyvol/convert/mesh_data.hpp"
#include "polyvol/mesh/default_init.hpp"
#include "polyvol/mesh/grid.hpp"
#include "polyvol/mesh/huge_pages.hpp"

namespace polyvol::detail {

class ByteBuffer {
public:
    /// Writes `path` through write_file_atomically, streaming: what `fill` puts into the
    /// buffer goes to the temporary file every stream_chunk bytes, so a writer never holds
    /// its whole output (and never touches a fresh page for each byte of it).
    static void stream_to(const std::string& path, const std::function<void(ByteBuffer&)>& fill) {
        write_file_atomically(path, [&](std::FILE* f) {
            ByteBuffer b;
            b.sink_ = f;
            b.sink_path_ = &path;
            reserve_huge(b.bytes_, stream_chunk);
            fill(b);
            b.flush();
        });
    }

    void text(std::string_view s) { raw(s.data(), s.size()); }
    void byte(std::uint8_t b) {
        if (sink_ && bytes_.size() >= stream_chunk) flush();
        bytes_.push_back(b);
    }
    // resize (which leaves the new bytes unwritten) + memcpy rather than insert: GCC 12 warns
    // falsely (-Wstringop-overflow) on the latter.
    void raw(const void* p, std::size_t n) {
        if (n == 0) return;
        if (sink_ && bytes_.size() + n > stream_chunk) {
            flush();
            if (n >= stream_chunk) return put(p, n);
        }
        const std::size_t old = bytes_.size();
        bytes_.resize(old + n);
        std::memcpy(bytes_.data() + old, p, n);
    }
    template <class T>
    void value(T v, Endian e = native_endian) {
        if (e != native_endian) v = byteswap_value(v);
        raw(&v, sizeof v);
    }
    /// Every value of `v` as a To in byte order `e`, converted and swapped a chunk at a time.
    template <class To, class From>
    void values(std::span<const From> v, Endian e = native_endian) {
        if constexpr (std::is_same_v<To, From>)
            if (e == native_endian) return raw(v.data(), v.size() * sizeof(To));
        constexpr std::size_t chunk = 8192;
        To tmp[chunk];
        for (std::size_t at = 0; at < v.size(); at += chunk) {
            const std::size_t n = std::min(chunk, v.size() - at);
            for (std::size_t i = 0; i < n; ++i) tmp[i] = static_cast<To>(v[at + i]);
            if (e != native_endian)
                for (std::size_t i = 0; i < n; ++i) tmp[i] = byteswap_value(tmp[i]);
            raw(tmp, n * sizeof(To));
        }
    }
    /// Shortest text that reads back to exactly the same double.
    void number(double v) {
        char buf[32];
        const auto r = std::to_chars(buf, buf + sizeof buf, v);
        raw(buf, static_cast<std::size_t>(r.ptr - buf));
    }
    void number(float v) {
        char buf[32];
        const auto r = std::to_chars(buf, buf + sizeof buf, v);
        raw(buf, static_cast<std::size_t>(r.ptr - buf));
    }
    template <class I>
        requires std::is_integral_v<I>
    void number(I v) {
        char buf[24];
        const auto r = std::to_chars(buf, buf + sizeof buf, v);
        raw(buf, static_cast<std::size_t>(r.ptr - buf));
    }
    /// Bytes held (not yet streamed).
    std::size_t size() const { return bytes_.size(); }
    /// The whole output; only for a buffer that does not stream.
    DefaultInitVector<std::uint8_t>& bytes() { return bytes_; }
    const DefaultInitVector<std::uint8_t>& bytes() const { return bytes_; }

    /// Writes everything to `path` through a temporary file.
    void write_to(const std::string& path) const {
        write_file_atomically(path, [&](std::FILE* f) {
            if (!bytes_.empty() && std::fwrite(bytes_.data(), 1, bytes_.size(), f) != bytes_.size())
                throw Error("write error", path);
        });
    }

private:
    static constexpr std::size_t stream_chunk = std::size_t(4) << 20;

    void put(const void* p, std::size_t n) {
        if (std::fwrite(p, 1, n, sink_) != n) throw Error("write error", *sink_path_);
    }
    void flush() {
        if (!bytes_.empty()) put(bytes_.data(), bytes_.size());
        bytes_.clear();
    }

    DefaultInitVector<std::uint8_t> bytes_;
    std::FILE* sink_ = nullptr;  ///< set while streaming
    const std::string* sink_path_ = nullptr;
};

/// A Grid from a reader's arrays; topology errors (repeated vertices, a face shared by three
/// cells, ...) are raised again naming the file.
inline Grid make_grid_from_file(const std::string& file, std::string name,
                                std::vector<glm::dvec3> positions, CellArrays cells) {
    try {
        return Grid(std::move(name), std::move(positions), std::move(cells));
    } catch (const Error& e) {
        if (!e.file().empty()) throw;
        throw Error(e.message(), file);
    }
}

/// A MeshData from a reader's arrays (checked by the reader), its property sets sized.
inline MeshData make_mesh_data(std::string name, std::vector<glm::dvec3> positions, CellArrays cells) {
    MeshData m;
    m.name = std::move(name);
    m.positions = std::move(positions);
    m.cells = std::move(cells);
    m.vertex_properties.set_n_entities(m.positions.size());
    m.cell_properties.set_n_entities(m.cells.size());
    return m;
}

/// Adds a property to a set, naming the file when the count is wrong.
template <class T>
void add_property_from_file(const std::string& file, PropertySet& set, const std::string& name,
                            std::vector<T> values) {
    try {
        set.add<T>(name, std::move(values));
    } catch (const Error& e) {
        throw Error(e.message(), file);
    }
}

/// A polygon split into triangles from its smallest index (quads along the diagonal through
/// it), keeping the polygon's orientation: out(a, b, c) for each triangle.
template <class Out>
void triangulate_from_smallest(std::span<const Index> poly, Out&& out) {
    const std::size_t n = poly.size();
    const std::size_t s = static_cast<std::size_t>(std::min_element(poly.begin(), poly.end()) - poly.begin());
    for (std::size_t i = 1; i + 1 < n; ++i) out(poly[s], poly[(s + i) % n], poly[(s + i + 1) % n]);
}

/// The file name without directories and extension: the default grid name.
std::string file_stem(const std::string& path);

/// Says once on stderr that a file's quadratic cells were read by their corners.
void note_quadratic_cells(const std::string& file, std::size_t count);

/// Whether a property should be written: every one when `fields` is empty.
bool field_selected(std::span<const std::string> fields, std::string_view name);

}  // namespace polyvol::detail
