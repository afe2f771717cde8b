// SPDX-License-Identifier: MIT
#pragma once
// Small grids for the decimation tests, and an independent, brute-force reference of the
// decimation rule (std::set neighbours and faces straight from the cell tables).
#include <array>
#include <functional>
#include <map>
#include <set>
#include <vector>

#include <glm/vec3.hpp>

#include "polyvol/convert/tetrahedralize.hpp"
#include "polyvol/decimate.hpp"
#include "polyvol/mesh.hpp"

namespace polyvol::test {

inline std::vector<glm::dvec3> block_positions(std::array<Index, 3> d) {
    std::vector<glm::dvec3> p;
    for (Index k = 0; k < d[2]; ++k)
        for (Index j = 0; j < d[1]; ++j)
            for (Index i = 0; i < d[0]; ++i) p.push_back({double(i), double(j), double(k)});
    return p;
}

inline Grid curvilinear_block(std::array<Index, 3> d) {
    return make_curvilinear_grid("block", d, block_positions(d));
}

/// The same hexahedra as curvilinear_block, as an unstructured grid (CSR neighbours).
inline Grid hex_block(std::array<Index, 3> d) {
    const Grid c = curvilinear_block(d);
    Grid g("hexes", c.positions, c.topology.cells());
    g.topology.build_vertex_neighbours();
    return g;
}

inline Grid tet_block(std::array<Index, 3> d) {
    Grid g("tets", block_positions(d), block_tetrahedra(d));
    g.topology.build_vertex_neighbours();
    return g;
}

/// A 3 x 3 x 3 point block whose 8 hexahedra are: 4 hexahedra; the column i, j in [0, 1]
/// (two stacked hexahedra) as 4 wedges split on the same diagonal plane; the octant
/// i, j, k in [1, 2] as 3 pyramids with their apex at the outer corner (2, 2, 2); and a
/// tetrahedron on one of those pyramids' outer triangles, with a new vertex 27 at
/// (2.5, 1.5, 1.5). Only the centre (1, 1, 1) = vertex 13 is inside.
/// By hand: 28 vertices, 50 faces (31 on the boundary), 18 faces through the centre.
inline Grid mixed_block() {
    auto at = [](Index i, Index j, Index k) { return i + 3 * (j + 3 * k); };
    auto hex = [&](Index i, Index j, Index k) {
        return std::array<Index, 8>{at(i, j, k),         at(i + 1, j, k),         at(i + 1, j + 1, k),
                                    at(i, j + 1, k),     at(i, j, k + 1),         at(i + 1, j, k + 1),
                                    at(i + 1, j + 1, k + 1), at(i, j + 1, k + 1)};
    };
    CellArrays cells;
    for (Index k = 0; k < 2; ++k)
        for (Index j = 0; j < 2; ++j)
            for (Index i = 0; i < 2; ++i) {
                const auto h = hex(i, j, k);
                if (i == 0 && j == 0) {  // two wedges, triangles (0 2 1)/(4 6 5) and (0 3 2)/(4 7 6):
                    // VTK's wedge lists its first triangle with the normal away from the second
                    cells.add(CellType::wedge, {h[0], h[2], h[1], h[4], h[6], h[5]});
                    cells.add(CellType::wedge, {h[0], h[3], h[2], h[4], h[7], h[6]});
                } else if (i == 1 && j == 1 && k == 1) {  // three pyramids, apex h[6]
                    cells.add(CellType::pyramid, {h[0], h[1], h[2], h[3], h[6]});
                    cells.add(CellType::pyramid, {h[0], h[4], h[5], h[1], h[6]});
                    cells.add(CellType::pyramid, {h[0], h[3], h[7], h[4], h[6]});
                } else {
                    cells.add(CellType::hexahedron, h);
                }
            }
    // The tetrahedron sits on the pyramid triangle (h1, h2, h6) of the octant (1, 1, 1),
    // which lies in the plane x = 2; the new vertex is outside it.
    const auto h = hex(1, 1, 1);
    cells.add(CellType::tetrahedron, {h[1], h[2], h[6], 27});
    auto pos = block_positions({3, 3, 3});
    pos.push_back({2.5, 1.5, 1.5});
    Grid g("mixed", pos, cells);
    g.topology.build_vertex_neighbours();
    return g;
}

struct Counts {
    std::size_t vertices_kept = 0;
    std::size_t faces = 0;
    std::size_t faces_kept = 0;
    bool operator==(const Counts&) const = default;
};

inline Counts counts(const Mask& m) { return {m.vertices_kept, m.n_faces(), m.faces_kept}; }

/// The rule computed the slow, obvious way from the cells alone.
inline Counts reference_decimate(const Grid& g, const std::vector<double>& values,
                                 const std::vector<double>& boundaries) {
    const CellArrays& cells = g.topology.cells();
    const std::size_t nv = g.positions.size();
    std::vector<std::set<Index>> nbr(nv);
    std::map<std::vector<Index>, int> face_uses;
    for (std::size_t c = 0; c < cells.size(); ++c) {
        const auto cv = cells.vertices[c];
        for (Index a : cv)
            for (Index b : cv)
                if (a != b) nbr[a].insert(b);
        const CellDescriptor& d = descriptor(cells.type[c]);
        for (int f = 0; f < d.n_faces; ++f) {
            std::vector<Index> key;
            for (int k = 0; k < d.face_size[f]; ++k) key.push_back(cv[d.faces[f][k]]);
            std::sort(key.begin(), key.end());
            ++face_uses[key];
        }
    }
    std::vector<bool> exterior(nv, false);
    for (const auto& [key, uses] : face_uses)
        if (uses == 1)
            for (Index v : key) exterior[v] = true;
    auto bucket = [&](double x) {
        std::size_t n = 0;
        for (double b : boundaries) n += b <= x;
        return n;
    };
    std::vector<bool> kept(nv, false);
    Counts out;
    for (std::size_t v = 0; v < nv; ++v) {
        bool keep = exterior[v];
        for (Index u : nbr[v]) keep = keep || bucket(values[u]) != bucket(values[v]);
        kept[v] = keep;
        out.vertices_kept += keep;
    }
    for (const auto& [key, uses] : face_uses) {
        bool keep = true;
        for (Index v : key) keep = keep && kept[v];
        out.faces_kept += keep;
        ++out.faces;
    }
    return out;
}

inline std::vector<double> field_of(const Grid& g, const std::function<double(const glm::dvec3&)>& f) {
    std::vector<double> v;
    for (const auto& p : g.positions) v.push_back(f(p));
    return v;
}

}  // namespace polyvol::test
