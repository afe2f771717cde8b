// SPDX-License-Identifier: MIT
#pragma once
/// Internal to convert/: an output file assembled in memory, then written in one go through
/// write_file_atomically, and small helpers every format reader shares.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "polyvol/convert/file_io.hpp"
#include "polyvol/mesh/grid.hpp"

namespace polyvol::detail {

class ByteBuffer {
public:
    void text(std::string_view s) { raw(s.data(), s.size()); }
    void byte(std::uint8_t b) { bytes_.push_back(b); }
    // resize + memcpy rather than insert: GCC 12 warns falsely (-Wstringop-overflow) on the latter.
    void raw(const void* p, std::size_t n) {
        if (n == 0) return;
        const std::size_t old = bytes_.size();
        bytes_.resize(old + n);
        std::memcpy(bytes_.data() + old, p, n);
    }
    template <class T>
    void value(T v, Endian e = native_endian) {
        if (e != native_endian) v = byteswap_value(v);
        raw(&v, sizeof v);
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
    std::size_t size() const { return bytes_.size(); }
    std::vector<std::uint8_t>& bytes() { return bytes_; }
    const std::vector<std::uint8_t>& bytes() const { return bytes_; }

    /// Writes everything to `path` through a temporary file.
    void write_to(const std::string& path) const {
        write_file_atomically(path, [&](std::FILE* f) {
            if (!bytes_.empty() && std::fwrite(bytes_.data(), 1, bytes_.size(), f) != bytes_.size())
                throw Error("write error", path);
        });
    }

private:
    std::vector<std::uint8_t> bytes_;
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

/// The file name without directories and extension: the default grid name.
std::string file_stem(const std::string& path);

/// Says once on stderr that a file's quadratic cells were read by their corners.
void note_quadratic_cells(const std::string& file, std::size_t count);

/// Whether a property should be written: every one when `fields` is empty.
bool field_selected(std::span<const std::string> fields, std::string_view name);

}  // namespace polyvol::detail
