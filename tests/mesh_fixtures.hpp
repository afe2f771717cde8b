// SPDX-License-Identifier: MIT
#pragma once
/// Small hand-built meshes with known answers, shared by the mesh tests.
#include <glm/geometric.hpp>

#include "polyvol/mesh.hpp"

namespace polyvol::fixtures {

/// One tetrahedron of positive volume.
inline Grid single_tet() {
    CellArrays cells;
    cells.add(CellType::tetrahedron, {0, 1, 2, 3});
    return Grid("tet", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, std::move(cells));
}

/// Two tetrahedra sharing the face (0, 1, 2); apexes 3 above and 4 below.
inline Grid two_tets() {
    CellArrays cells;
    cells.add(CellType::tetrahedron, {0, 1, 2, 3});
    cells.add(CellType::tetrahedron, {0, 2, 1, 4});
    return Grid("two", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}}, std::move(cells));
}

/// The unit cube (vertices 0-7, VTK order), a wedge on its x = 1 face and a pyramid under
/// the wedge's bottom quad, apex at (1.5, 0.5, -1).
inline Grid hex_wedge_pyramid() {
    std::vector<glm::dvec3> p = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1},
                                 {1, 1, 1}, {0, 1, 1}, {2, 0, 0}, {2, 1, 0}, {1.5, 0.5, -1}};
    CellArrays cells;
    cells.add(CellType::hexahedron, {0, 1, 2, 3, 4, 5, 6, 7});
    cells.add(CellType::wedge, {1, 8, 5, 2, 9, 6});
    cells.add(CellType::pyramid, {1, 2, 9, 8, 10});
    return Grid("mixed", std::move(p), std::move(cells));
}

/// Two pentagonal prisms as polyhedra, stacked and sharing the pentagon at z = 1.
inline Grid two_pentagonal_prisms() {
    std::vector<glm::dvec3> p;
    for (int layer = 0; layer < 3; ++layer)
        for (int k = 0; k < 5; ++k) {
            const double a = 2.0 * 3.141592653589793 * k / 5;
            p.push_back({std::cos(a), std::sin(a), double(layer)});
        }
    CellArrays cells;
    for (Index layer = 0; layer < 2; ++layer) {
        const Index b = 5 * layer, t = 5 * (layer + 1);
        std::vector<std::vector<Index>> faces;
        faces.push_back({b + 4, b + 3, b + 2, b + 1, b + 0});  // bottom, seen from below
        faces.push_back({t + 0, t + 1, t + 2, t + 3, t + 4});  // top, seen from above
        for (Index k = 0; k < 5; ++k) faces.push_back({b + k, b + (k + 1) % 5, t + (k + 1) % 5, t + k});
        cells.add_polyhedron(faces);
    }
    return Grid("prisms", std::move(p), std::move(cells));
}

/// A curvilinear block of ni x nj x nk points with cells of 1 x 0.5 x 2.
inline Grid stretched_block(Index ni, Index nj, Index nk) {
    std::vector<glm::dvec3> p;
    for (Index k = 0; k < nk; ++k)
        for (Index j = 0; j < nj; ++j)
            for (Index i = 0; i < ni; ++i) p.push_back({double(i), double(j) * 0.5, double(k) * 2.0});
    return make_curvilinear_grid("block", {ni, nj, nk}, std::move(p));
}

/// The unit cube as one hexahedron (VTK order).
inline Grid unit_hex() {
    CellArrays cells;
    cells.add(CellType::hexahedron, {0, 1, 2, 3, 4, 5, 6, 7});
    return Grid("hex", {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
                std::move(cells));
}

/// A hexahedron [0, 1]^3 beside two of half its height ([1, 2] x [0, 1] x [0, 0.5] and
/// [1, 2] x [0, 1] x [0.5, 1]): the big cell's x = 1 face meets two small faces and the
/// hanging vertices 10 and 11 (non-conforming). 16 vertices, 17 faces, 16 on the boundary.
inline Grid non_conforming_hexes() {
    std::vector<glm::dvec3> p = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1},
                                 {0, 1, 1}, {2, 0, 0}, {2, 1, 0}, {1, 0, 0.5}, {1, 1, 0.5}, {2, 0, 0.5},
                                 {2, 1, 0.5}, {2, 0, 1}, {2, 1, 1}};
    CellArrays cells;
    cells.add(CellType::hexahedron, {0, 1, 2, 3, 4, 5, 6, 7});
    cells.add(CellType::hexahedron, {1, 8, 9, 2, 10, 12, 13, 11});
    cells.add(CellType::hexahedron, {10, 12, 13, 11, 5, 14, 15, 6});
    return Grid("non-conforming", std::move(p), std::move(cells));
}

/// Every position mirrored x -> -x: each cell keeps its vertex order, so every one is
/// turned inside out, consistently (the topology accepts it; the volumes are negative).
inline Grid mirrored(const Grid& g) {
    Grid m(g.name + "-mirrored", g.positions, g.topology.cells());
    for (auto& p : m.positions) p.x = -p.x;
    for (const auto& [name, array] : g.vertex_properties.all())
        if (const auto* d = std::get_if<std::vector<double>>(&array)) m.vertex_properties.add(name, *d);
    return m;
}

/// Newell normal of a polygon.
inline glm::dvec3 newell_normal(const std::vector<glm::dvec3>& q) {
    glm::dvec3 n(0.0);
    for (std::size_t i = 0; i < q.size(); ++i) {
        const glm::dvec3& a = q[i];
        const glm::dvec3& b = q[(i + 1) % q.size()];
        n += glm::dvec3((a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y));
    }
    return n;
}

}  // namespace polyvol::fixtures
