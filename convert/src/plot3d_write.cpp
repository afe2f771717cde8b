// SPDX-License-Identifier: MIT
// The PLOT3D writer: one encoder, driven by a Plot3dLayout, for grid, Q and function files.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "polyvol/convert/plot3d.hpp"

namespace polyvol {

namespace {

/// Appends values in the layout's encoding; records are framed by begin/end_record.
class Encoder {
public:
    Encoder(const Plot3dLayout& layout, std::string file) : layout_(layout), file_(std::move(file)) {
        if (!layout.ascii && layout.real_bytes != 4 && layout.real_bytes != 8)
            throw Error("PLOT3D layout: real_bytes must be 4 or 8, not " + std::to_string(layout.real_bytes),
                        file_);
        if (!layout.ascii && layout.record_marker_bytes != 0 && layout.record_marker_bytes != 4 &&
            layout.record_marker_bytes != 8)
            throw Error("PLOT3D layout: record_marker_bytes must be 0, 4 or 8, not " +
                            std::to_string(layout.record_marker_bytes),
                        file_);
    }

    void begin_record() {
        record_start_ = bytes_.size();
        if (markers()) bytes_.resize(bytes_.size() + std::size_t(layout_.record_marker_bytes));
        values_on_line_ = 0;
    }
    void end_record() {
        if (layout_.ascii) {
            if (values_on_line_ != 0) bytes_.push_back('\n');
            return;
        }
        if (!markers()) return;
        const std::size_t m = std::size_t(layout_.record_marker_bytes);
        const std::uint64_t size = bytes_.size() - record_start_ - m;
        if (m == 4 && size > std::uint64_t(std::numeric_limits<std::int32_t>::max()))
            throw Error("a record of " + std::to_string(size) +
                            " bytes is too long for int32 record markers; use record_marker_bytes = 8",
                        file_);
        const std::size_t at = bytes_.size();
        bytes_.resize(at + m);
        put_marker(record_start_, size);
        put_marker(at, size);
    }

    void put_int(std::int32_t v) {
        if (layout_.ascii) return put_text(v);
        put_binary(v);
    }
    /// n reals, the p-th being value(p).
    template <class F>
    void put_reals(std::size_t n, F value) {
        for (std::size_t p = 0; p < n; ++p) {
            const double v = value(p);
            if (layout_.real_bytes == 4) {
                if (layout_.ascii)
                    put_text(static_cast<float>(v));
                else
                    put_binary(static_cast<float>(v));
            } else {
                if (layout_.ascii)
                    put_text(v);
                else
                    put_binary(v);
            }
        }
    }

    void write(const std::string& path) const {
        write_file_atomically(path, [&](std::FILE* f) {
            if (std::fwrite(bytes_.data(), 1, bytes_.size(), f) != bytes_.size())
                throw Error("write error", path);
        });
    }

private:
    bool markers() const { return !layout_.ascii && layout_.record_marker_bytes != 0; }

    template <class T>
    void put_binary(T v) {
        if (layout_.endian != native_endian) v = byteswap_value(v);
        const std::size_t at = bytes_.size();
        bytes_.resize(at + sizeof(T));
        std::memcpy(bytes_.data() + at, &v, sizeof(T));
    }
    void put_marker(std::size_t at, std::uint64_t size) {
        unsigned char b[8];
        if (layout_.record_marker_bytes == 8) {
            auto v = static_cast<std::int64_t>(size);
            if (layout_.endian != native_endian) v = byteswap_value(v);
            std::memcpy(b, &v, 8);
        } else {
            auto v = static_cast<std::int32_t>(size);
            if (layout_.endian != native_endian) v = byteswap_value(v);
            std::memcpy(b, &v, 4);
        }
        std::memcpy(bytes_.data() + at, b, std::size_t(layout_.record_marker_bytes));
    }
    /// Shortest text that reads back to the same value; 6 values to a line.
    template <class T>
    void put_text(T v) {
        char buf[40];
        const auto r = std::to_chars(buf, buf + sizeof buf, v);
        if (values_on_line_ == 6) {
            bytes_.push_back('\n');
            values_on_line_ = 0;
        } else if (values_on_line_ != 0) {
            bytes_.push_back(' ');
        }
        bytes_.insert(bytes_.end(), buf, r.ptr);
        ++values_on_line_;
    }

    Plot3dLayout layout_;
    std::string file_;
    std::vector<std::uint8_t> bytes_;
    std::size_t record_start_ = 0;
    int values_on_line_ = 0;
};

void check_grids(std::span<const Grid> grids, const Plot3dLayout& layout, const std::string& path) {
    if (grids.empty()) throw Error("no grids to write as PLOT3D", path);
    if (grids.size() > 1 && !layout.multi_grid)
        throw Error(std::to_string(grids.size()) + " grids need a multi-grid PLOT3D layout", path);
    for (const Grid& g : grids) {
        const std::uint64_t n = std::uint64_t(g.dims[0]) * g.dims[1] * g.dims[2];
        if (g.kind != GridKind::curvilinear || n == 0 || n != g.positions.size())
            throw Error("grid '" + g.name + "' is not a curvilinear block; PLOT3D holds only those", path);
        if (g.dims[0] > std::uint64_t(std::numeric_limits<std::int32_t>::max()) ||
            g.dims[1] > std::uint64_t(std::numeric_limits<std::int32_t>::max()) ||
            g.dims[2] > std::uint64_t(std::numeric_limits<std::int32_t>::max()))
            throw Error("grid '" + g.name + "' has dimensions too large for PLOT3D's int32", path);
    }
}

/// The grid count (multi-grid) and dimension records every PLOT3D file kind starts with.
void put_header(Encoder& e, std::span<const Grid> grids, const Plot3dLayout& layout, std::int32_t nvar) {
    if (layout.multi_grid) {
        e.begin_record();
        e.put_int(static_cast<std::int32_t>(grids.size()));
        e.end_record();
    }
    e.begin_record();
    for (const Grid& g : grids) {
        for (Index d : g.dims) e.put_int(static_cast<std::int32_t>(d));
        if (nvar > 0) e.put_int(nvar);
    }
    e.end_record();
}

template <class T>
const std::vector<T>& require_property(const Grid& g, const std::string& name, const std::string& path) {
    if (const auto* p = g.vertex_properties.find<T>(name)) return *p;
    throw Error("grid '" + g.name + "' has no " + (std::is_same_v<T, double> ? "scalar" : "vector") +
                    " vertex property '" + name + "' to write",
                path);
}

}  // namespace

void write_plot3d(const std::string& xyz_path, const std::string& q_path, std::span<const Grid> grids,
                  const Plot3dLayout& layout) {
    check_grids(grids, layout, xyz_path);
    {
        Encoder e(layout, xyz_path);
        put_header(e, grids, layout, 0);
        for (const Grid& g : grids) {
            const auto& p = g.positions;
            for (std::size_t v = 0; v < p.size(); ++v)
                if (!std::isfinite(p[v].x) || !std::isfinite(p[v].y) || !std::isfinite(p[v].z))
                    throw Error(
                        "grid '" + g.name + "' point " + std::to_string(v) + " has a non-finite coordinate",
                        xyz_path);
            e.begin_record();
            for (int a = 0; a < 3; ++a) e.put_reals(p.size(), [&](std::size_t v) { return p[v][a]; });
            if (layout.iblank) {
                const auto* iblank = g.vertex_properties.find<std::int32_t>("iblank");
                for (std::size_t v = 0; v < p.size(); ++v) e.put_int(iblank ? (*iblank)[v] : 1);
            }
            e.end_record();
        }
        e.write(xyz_path);
    }
    if (q_path.empty()) return;
    Plot3dLayout q_layout = layout;
    q_layout.iblank = false;
    Encoder e(q_layout, q_path);
    put_header(e, grids, q_layout, 0);
    for (const Grid& g : grids) {
        const auto& density = require_property<double>(g, "density", q_path);
        const auto& momentum = require_property<glm::dvec3>(g, "momentum", q_path);
        const auto& energy = require_property<double>(g, "energy", q_path);
        const char* names[] = {"mach", "alpha", "reynolds", "time"};
        e.begin_record();
        e.put_reals(4, [&](std::size_t i) {
            const auto it = g.attributes.find(names[i]);
            return it == g.attributes.end() ? 0.0 : it->second;
        });
        e.end_record();
        e.begin_record();
        const std::size_t n = g.positions.size();
        e.put_reals(n, [&](std::size_t v) { return density[v]; });
        for (int a = 0; a < 3; ++a) e.put_reals(n, [&](std::size_t v) { return momentum[v][a]; });
        e.put_reals(n, [&](std::size_t v) { return energy[v]; });
        e.end_record();
    }
    e.write(q_path);
}

std::vector<std::string> plot3d_function_variables(std::span<const Grid> grids, std::span<const std::string> fields) {
    std::vector<std::string> names;
    for (const std::string& f : fields) {
        const bool vector = !grids.empty() && grids[0].vertex_properties.find<glm::dvec3>(f);
        if (!vector) names.push_back(f);
        else
            for (const char* axis : {"_x", "_y", "_z"}) names.push_back(f + axis);
    }
    return names;
}

void write_plot3d_function(const std::string& path, std::span<const Grid> grids,
                           std::span<const std::string> fields, const Plot3dLayout& layout) {
    check_grids(grids, layout, path);
    if (fields.empty()) throw Error("no fields to write as a PLOT3D function file", path);
    const std::vector<std::string> variables = plot3d_function_variables(grids, fields);
    Plot3dLayout f_layout = layout;
    f_layout.iblank = false;
    Encoder e(f_layout, path);
    put_header(e, grids, f_layout, static_cast<std::int32_t>(variables.size()));
    for (const Grid& g : grids) {
        e.begin_record();
        for (const std::string& name : fields) {
            if (grids[0].vertex_properties.find<glm::dvec3>(name)) {
                const auto& values = require_property<glm::dvec3>(g, name, path);
                for (int a = 0; a < 3; ++a) e.put_reals(values.size(), [&](std::size_t v) { return values[v][a]; });
            } else {
                const auto& values = require_property<double>(g, name, path);
                e.put_reals(values.size(), [&](std::size_t v) { return values[v]; });
            }
        }
        e.end_record();
    }
    e.write(path);
    // The variables' names, one a line, beside the file (read back by read_plot3d_meshes).
    const std::string names_path = std::filesystem::path(path).replace_extension(".nam").string();
    write_file_atomically(names_path, [&](std::FILE* f) {
        for (const std::string& n : variables) std::fprintf(f, "%s\n", n.c_str());
    });
}

}  // namespace polyvol
