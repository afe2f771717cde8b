// SPDX-License-Identifier: MIT
#pragma once
// Shared by the format tests: temporary files, a hand-built mesh with every cell type and
// fields, geometric cell volumes and exact grid comparison.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "polyvol/convert/file_io.hpp"
#include "polyvol/mesh/grid.hpp"

namespace polyvol::test {

inline std::string temp_path(const std::string& name) {
    const auto dir = std::filesystem::temp_directory_path() / "polyvol_format_tests";
    std::filesystem::create_directories(dir);
    return (dir / name).string();
}

inline std::string write_file(const std::string& name, const std::string& content) {
    const std::string path = temp_path(name);
    std::ofstream(path, std::ios::binary) << content;
    return path;
}
inline std::string write_file(const std::string& name, const std::vector<std::uint8_t>& content) {
    const std::string path = temp_path(name);
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(content.data()),
                                                static_cast<std::streamsize>(content.size()));
    return path;
}

/// Bytes built by hand: text and typed values in a chosen byte order.
struct Bytes {
    std::vector<std::uint8_t> b;
    Endian endian = Endian::little;
    Bytes& text(const std::string& s) { b.insert(b.end(), s.begin(), s.end()); return *this; }
    template <class T>
    Bytes& put(T v) {
        if (endian != native_endian) v = byteswap_value(v);
        // resize + memcpy, not insert of a byte range: GCC 12 at -O3 warns falsely
        // (-Wstringop-overflow) on the inlined insert.
        const std::size_t at = b.size();
        b.resize(at + sizeof v);
        std::memcpy(b.data() + at, &v, sizeof v);
        return *this;
    }
    template <class T>
    Bytes& put_all(std::initializer_list<T> vs) { for (T v : vs) put(v); return *this; }
};

/// Signed volume of a fixed-type cell by the divergence theorem over its descriptor faces
/// (outward for a correctly ordered cell), quads fanned from their first vertex.
inline double cell_volume(const Grid& g, Index c) {
    const auto cv = g.topology.cell_vertices(CellHandle(c));
    const CellDescriptor& d = descriptor(g.topology.cell_type(CellHandle(c)));
    double v = 0;
    for (int f = 0; f < d.n_faces; ++f) {
        const glm::dvec3 p0 = g.positions[cv[d.faces[f][0]]];
        for (int k = 1; k + 1 < d.face_size[f]; ++k) {
            const glm::dvec3 p1 = g.positions[cv[d.faces[f][k]]];
            const glm::dvec3 p2 = g.positions[cv[d.faces[f][k + 1]]];
            v += glm::dot(p0, glm::cross(p1, p2));
        }
    }
    return v / 6.0;
}

inline void expect_positive_volumes(const Grid& g) {
    for (Index c = 0; c < g.topology.n_cells(); ++c)
        EXPECT_GT(cell_volume(g, c), 0.0) << "cell " << c << " (" << cell_type_name(g.topology.cell_type(CellHandle(c)))
                                          << ") is inverted";
}

/// One cell of each type (or of `only` that type), apart from each other, with vertex and
/// cell fields of every kind: "temperature" (double) and "velocity" (vector) on vertices,
/// "pressure" (double) and "zone" (int32) on cells. Values are not round in binary, to catch
/// float truncation.
inline Grid every_cell_type_grid(bool with_integers = true, std::optional<CellType> only = std::nullopt) {
    std::vector<glm::dvec3> p;
    CellArrays cells;
    std::vector<double> pressure;
    std::vector<std::int32_t> zone;
    const double pressures[4] = {101325.0 / 3.0, 2.0 / 3.0, -1e-300, 6.02214076e23};
    const std::int32_t zones[4] = {1, -2, 2147483647, 7};
    int which = 0;
    auto add = [&](CellType t, std::initializer_list<glm::dvec3> pts, glm::dvec3 at) {
        const int k = which++;
        if (only && *only != t) return;
        std::vector<Index> ids;
        for (const auto& q : pts) ids.push_back(static_cast<Index>(p.size())), p.push_back(q + at);
        cells.add(t, ids);
        pressure.push_back(pressures[k]);
        zone.push_back(zones[k]);
    };
    add(CellType::tetrahedron, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {0, 0, 0});
    add(CellType::hexahedron, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
        {2, 0, 0});
    // VTK's wedge: (0, 1, 2) clockwise seen from the top triangle.
    add(CellType::wedge, {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}, {0, 1, 1}, {1, 0, 1}}, {4, 0, 0});
    add(CellType::pyramid, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 1}}, {6, 0, 0});
    const std::size_t n = p.size();
    Grid g(only ? std::string(cell_type_name(*only)) : std::string("mixed"), p, std::move(cells));
    std::vector<double> temperature(n);
    std::vector<glm::dvec3> velocity(n);
    for (std::size_t i = 0; i < n; ++i) {
        temperature[i] = 300.0 + 0.1 * double(i) + 1.0 / 3.0;
        velocity[i] = {double(i) / 7.0, -double(i) * 1e-7, 1e10 + double(i)};
    }
    g.vertex_properties.add("temperature", temperature);
    g.vertex_properties.add("velocity", velocity);
    g.cell_properties.add<double>("pressure", pressure);
    if (with_integers) g.cell_properties.add<std::int32_t>("zone", zone);
    return g;
}

/// Counts, connectivity, cell types and every property of `b` equal to those of `a`.
/// tolerance 0 means exactly equal. int_as_double: the format stores int32 fields as doubles.
inline void expect_same_grid(const Grid& a, const Grid& b, double tolerance = 0.0, bool int_as_double = false) {
    ASSERT_EQ(a.n_vertices(), b.n_vertices());
    ASSERT_EQ(a.topology.n_cells(), b.topology.n_cells());
    for (Index v = 0; v < a.n_vertices(); ++v)
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.positions[v][k], b.positions[v][k], tolerance * std::abs(a.positions[v][k]));
    for (Index c = 0; c < a.topology.n_cells(); ++c) {
        EXPECT_EQ(a.topology.cell_type(CellHandle(c)), b.topology.cell_type(CellHandle(c)));
        const auto va = a.topology.cell_vertices(CellHandle(c));
        const auto vb = b.topology.cell_vertices(CellHandle(c));
        ASSERT_EQ(va.size(), vb.size());
        for (std::size_t k = 0; k < va.size(); ++k) EXPECT_EQ(va[k], vb[k]) << "cell " << c << " vertex " << k;
    }
    auto compare = [&](const PropertySet& pa, const PropertySet& pb) {
        for (const auto& [name, array] : pa.all()) {
            ASSERT_TRUE(pb.contains(name)) << "property " << name << " lost";
            if (auto* d = std::get_if<std::vector<double>>(&array)) {
                const auto* e = pb.find<double>(name);
                ASSERT_NE(e, nullptr) << name << " changed type";
                for (std::size_t i = 0; i < d->size(); ++i)
                    EXPECT_NEAR((*d)[i], (*e)[i], tolerance * std::abs((*d)[i])) << name << "[" << i << "]";
            } else if (auto* v = std::get_if<std::vector<glm::dvec3>>(&array)) {
                const auto* e = pb.find<glm::dvec3>(name);
                ASSERT_NE(e, nullptr) << name << " changed type";
                for (std::size_t i = 0; i < v->size(); ++i)
                    for (int k = 0; k < 3; ++k)
                        EXPECT_NEAR((*v)[i][k], (*e)[i][k], tolerance * std::abs((*v)[i][k])) << name << "[" << i << "]";
            } else if (auto* n = std::get_if<std::vector<std::int32_t>>(&array)) {
                if (int_as_double && pb.find<double>(name)) {
                    const auto& e = *pb.find<double>(name);
                    ASSERT_EQ(e.size(), n->size());
                    for (std::size_t i = 0; i < n->size(); ++i) EXPECT_EQ(double((*n)[i]), e[i]) << name;
                    continue;
                }
                const auto* e = pb.find<std::int32_t>(name);
                ASSERT_NE(e, nullptr) << name << " changed type";
                EXPECT_EQ(*n, *e) << name;
            }
        }
    };
    compare(a.vertex_properties, b.vertex_properties);
    compare(a.cell_properties, b.cell_properties);
}

/// Runs fn, which must throw polyvol::Error naming `file` at `where` `position`.
template <class Fn>
void expect_error_at(Fn&& fn, const std::string& file, Error::Where where, std::uint64_t position,
                     const std::string& words = "") {
    try {
        fn();
        ADD_FAILURE() << "no error thrown";
    } catch (const Error& e) {
        EXPECT_EQ(e.file(), file) << e.what();
        EXPECT_EQ(e.where(), where) << e.what();
        EXPECT_EQ(e.position(), position) << e.what();
        if (!words.empty()) {
            EXPECT_NE(e.message().find(words), std::string::npos) << e.what();
        }
    }
}

}  // namespace polyvol::test

namespace polyvol::test {

/// An independent base64 encoder for building fixtures (not the library's).
inline std::string base64(const std::vector<std::uint8_t>& in) {
    static const char* a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < in.size(); i += 3) {
        const std::uint32_t b0 = in[i], b1 = i + 1 < in.size() ? in[i + 1] : 0, b2 = i + 2 < in.size() ? in[i + 2] : 0;
        const std::uint32_t v = (b0 << 16) | (b1 << 8) | b2;
        out += a[v >> 18];
        out += a[(v >> 12) & 63];
        out += i + 1 < in.size() ? a[(v >> 6) & 63] : '=';
        out += i + 2 < in.size() ? a[v & 63] : '=';
    }
    return out;
}

}  // namespace polyvol::test
