// SPDX-License-Identifier: MIT
// Topology::from_cells builds faces in parallel (chunks of cells, parts of the vertex range).
// On a mesh large enough for several chunks and parts, with tetrahedra, hexahedra,
// polyhedra with quadrilateral and pentagonal faces and non-conforming contacts, the result
// must be the one an independent serial matcher gives, face by face and half-face by
// half-face, in 1, 2 and 4 threads; and a malformed mesh must name the error a serial walk
// meets first, whatever the thread count.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "error_of.hpp"
#include "polyvol/mesh/error.hpp"
#include "polyvol/mesh/topology.hpp"

using namespace polyvol;

namespace {

struct TestMesh {
    std::vector<glm::dvec3> points;
    CellArrays cells;
};

/// A block of n^3 hexahedra: most split into the six Kuhn tetrahedra (conforming among
/// themselves), every seventh left a hexahedron and every eleventh written as a
/// six-faced polyhedron (their contacts with split neighbours stay boundary faces); then two
/// pentagonal prisms sharing a pentagon, as polyhedra, on points of their own.
TestMesh mixed_block(Index n) {
    TestMesh m;
    const Index np = n + 1;
    for (Index k = 0; k < np; ++k)
        for (Index j = 0; j < np; ++j)
            for (Index i = 0; i < np; ++i) m.points.emplace_back(i, j, k);
    auto id = [&](Index i, Index j, Index k) { return i + np * (j + np * k); };
    auto positive = [&](std::array<Index, 4> t) {
        const glm::dvec3 a = m.points[t[1]] - m.points[t[0]], b = m.points[t[2]] - m.points[t[0]],
                         c = m.points[t[3]] - m.points[t[0]];
        if (glm::dot(glm::cross(a, b), c) < 0) std::swap(t[1], t[2]);
        return t;
    };
    for (Index k = 0; k < n; ++k)
        for (Index j = 0; j < n; ++j)
            for (Index i = 0; i < n; ++i) {
                const std::array<Index, 8> h = {id(i, j, k),         id(i + 1, j, k),     id(i + 1, j + 1, k),
                                                id(i, j + 1, k),     id(i, j, k + 1),     id(i + 1, j, k + 1),
                                                id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)};
                const Index cell = i + n * (j + n * k);
                if (cell % 7 == 0) {
                    m.cells.add(CellType::hexahedron, std::span<const Index>(h.data(), 8));
                } else if (cell % 11 == 0) {
                    std::vector<std::vector<Index>> faces;
                    for (const auto& f : hexahedron_descriptor.faces) faces.push_back({h[f[0]], h[f[1]], h[f[2]], h[f[3]]});
                    m.cells.add_polyhedron(faces);
                } else {
                    // Kuhn: the paths from corner 0 to corner 6 along the three axes in every order.
                    const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
                    for (const auto& p : perms) {
                        Index d[3] = {0, 0, 0};
                        std::array<Index, 4> t{};
                        t[0] = id(i, j, k);
                        for (int s = 0; s < 3; ++s) {
                            d[p[s]] = 1;
                            t[s + 1] = id(i + d[0], j + d[1], k + d[2]);
                        }
                        const auto o = positive(t);
                        m.cells.add(CellType::tetrahedron, std::span<const Index>(o.data(), 4));
                    }
                }
            }
    // Two pentagonal prisms on their own points: bottom ring b, middle ring c, top ring d.
    const Index base = static_cast<Index>(m.points.size());
    for (int layer = 0; layer < 3; ++layer)
        for (int q = 0; q < 5; ++q)
            m.points.emplace_back(n + 2 + std::cos(q * 1.2566370614359172), std::sin(q * 1.2566370614359172), layer);
    auto ring = [&](int layer, int q) { return base + Index(5 * layer + (q % 5)); };
    for (int layer = 0; layer < 2; ++layer) {
        std::vector<std::vector<Index>> faces;
        faces.push_back({ring(layer, 0), ring(layer, 4), ring(layer, 3), ring(layer, 2), ring(layer, 1)});  // down
        faces.push_back({ring(layer + 1, 0), ring(layer + 1, 1), ring(layer + 1, 2), ring(layer + 1, 3),
                         ring(layer + 1, 4)});  // up
        for (int q = 0; q < 5; ++q)
            faces.push_back({ring(layer, q), ring(layer, q + 1), ring(layer + 1, q + 1), ring(layer + 1, q)});
        m.cells.add_polyhedron(faces);
    }
    return m;
}

/// The faces an independent serial matcher finds: every cell face keyed by its sorted
/// vertices (faces of up to four first, padded, then larger ones), side 0 the first
/// cell face met.
struct Expected {
    std::vector<std::vector<Index>> face_vertices;
    std::vector<Index> halfface_cell;
    std::vector<std::vector<Index>> cell_halffaces;
    Index n_boundary = 0;
    std::vector<std::uint8_t> exterior;
};

Expected match_serially(const TestMesh& m) {
    struct Use {
        Index cell, local;
        std::vector<Index> vertices;
    };
    std::map<std::array<Index, 4>, std::vector<Use>> small;
    std::map<std::vector<Index>, std::vector<Use>> large;
    std::size_t poly = 0, row = 0;
    Expected e;
    for (Index c = 0; c < m.cells.size(); ++c) {
        std::vector<std::vector<Index>> faces;
        if (m.cells.type[c] == CellType::polyhedron) {
            for (Index f = 0; f < m.cells.polyhedron_face_count[poly]; ++f, ++row) {
                const auto fv = m.cells.polyhedron_faces[row];
                faces.emplace_back(fv.begin(), fv.end());
            }
            ++poly;
        } else {
            const CellDescriptor& d = descriptor(m.cells.type[c]);
            const auto cv = m.cells.vertices[c];
            for (int f = 0; f < d.n_faces; ++f) {
                std::vector<Index> fv;
                for (int q = 0; q < d.face_size[f]; ++q) fv.push_back(cv[d.faces[f][q]]);
                faces.push_back(fv);
            }
        }
        e.cell_halffaces.emplace_back(faces.size());
        for (Index f = 0; f < faces.size(); ++f) {
            std::vector<Index> key = faces[f];
            std::sort(key.begin(), key.end());
            if (key.size() <= 4) {
                std::array<Index, 4> padded = {invalid_index, invalid_index, invalid_index, invalid_index};
                std::copy(key.begin(), key.end(), padded.begin());
                small[padded].push_back({c, f, faces[f]});
            } else {
                large[key].push_back({c, f, faces[f]});
            }
        }
    }
    e.exterior.assign(m.points.size(), 0);
    auto add = [&](const std::vector<Use>& uses) {
        const Index f = static_cast<Index>(e.face_vertices.size());
        e.face_vertices.push_back(uses[0].vertices);
        e.halfface_cell.push_back(uses[0].cell);
        e.cell_halffaces[uses[0].cell][uses[0].local] = 2 * f;
        if (uses.size() == 2) {
            e.halfface_cell.push_back(uses[1].cell);
            e.cell_halffaces[uses[1].cell][uses[1].local] = 2 * f + 1;
        } else {
            e.halfface_cell.push_back(invalid_index);
            ++e.n_boundary;
            for (Index v : uses[0].vertices) e.exterior[v] = 1;
        }
    };
    for (const auto& [key, uses] : small) add(uses);
    for (const auto& [key, uses] : large) add(uses);
    return e;
}

Topology build_in_threads(int threads, const TestMesh& m) {
    tbb::task_arena arena(threads);
    Topology t;
    arena.execute([&] { t = Topology::from_cells(static_cast<Index>(m.points.size()), m.cells); });
    return t;
}

std::string error_in_threads(int threads, const TestMesh& m) {
    return error_of([&] { build_in_threads(threads, m); });
}

TEST(TopologyParallel, EqualsASerialMatcherInEveryThreadCount) {
    const TestMesh m = mixed_block(22);  // 10,648 hexahedra: 50,724 cells, 12,182 points
    ASSERT_GT(m.cells.size(), 3u * 16384u);  // several chunks of cells
    ASSERT_GT(m.points.size(), 8u * 1024u);  // several parts of the vertex range
    const Expected e = match_serially(m);
    // The block's own faces: each split hexahedron's 18 inner and outer triangles, the
    // hexahedra's and polyhedra's quads; the prisms' 11 faces, one pentagon shared.
    ASSERT_EQ(e.face_vertices.size() * 2, e.halfface_cell.size());
    for (int threads : {1, 2, 4}) {
        SCOPED_TRACE("threads " + std::to_string(threads));
        const Topology t = build_in_threads(threads, m);
        ASSERT_EQ(t.n_faces(), e.face_vertices.size());
        EXPECT_EQ(t.n_boundary_faces(), e.n_boundary);
        EXPECT_EQ(t.halfface_cells(), e.halfface_cell);
        EXPECT_EQ(t.vertex_exterior(), e.exterior);
        for (Index f = 0; f < t.n_faces(); ++f) {
            const auto fv = t.face_vertices(FaceHandle(f));
            ASSERT_EQ(std::vector<Index>(fv.begin(), fv.end()), e.face_vertices[f]) << "face " << f;
        }
        for (Index c = 0; c < t.n_cells(); ++c) {
            const auto h = t.cell_halffaces(CellHandle(c));
            ASSERT_EQ(std::vector<Index>(h.begin(), h.end()), e.cell_halffaces[c]) << "cell " << c;
        }
    }
}

TEST(TopologyParallel, VertexNeighboursAreThoseOfASetPerVertex) {
    const TestMesh m = mixed_block(22);
    std::vector<std::set<Index>> expected(m.points.size());
    for (std::size_t c = 0; c < m.cells.size(); ++c) {
        const auto cv = m.cells.vertices[c];
        for (Index a : cv)
            for (Index b : cv)
                if (a != b) expected[a].insert(b);
    }
    for (int threads : {1, 2, 4}) {
        SCOPED_TRACE("threads " + std::to_string(threads));
        Topology t = build_in_threads(threads, m);
        tbb::task_arena arena(threads);
        arena.execute([&] { t.build_vertex_neighbours(); });
        ASSERT_TRUE(t.has_vertex_neighbours());
        for (Index v = 0; v < m.points.size(); ++v) {
            const auto n = t.vertex_neighbours(VertexHandle(v));
            ASSERT_EQ(std::vector<Index>(n.begin(), n.end()), std::vector<Index>(expected[v].begin(), expected[v].end()))
                << "vertex " << v;
        }
    }
    // A vertex of no cell has no neighbours; no vertices, no lists.
    TestMesh lone;
    lone.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {9, 9, 9}};
    lone.cells.add(CellType::tetrahedron, {0, 1, 2, 3});
    Topology t = Topology::from_cells(5, lone.cells);
    t.build_vertex_neighbours();
    EXPECT_EQ(t.vertex_neighbours(VertexHandle(4)).size(), 0u);
    EXPECT_EQ(t.vertex_neighbours(VertexHandle(0)).size(), 3u);
    Topology none = Topology::from_cells(0, CellArrays{});
    none.build_vertex_neighbours();
    EXPECT_TRUE(none.has_vertex_neighbours());
}

TEST(TopologyParallel, TheFirstErrorInVertexOrderIsNamed) {
    // Two faults, far apart in the vertex range: a tetrahedron listed again near the end
    // (its faces shared three ways) and, near the start, one listed again too. Both
    // are faces shared by three cells; the one on the lowest vertices is named.
    TestMesh m = mixed_block(22);
    std::size_t last_tet = m.cells.size() - 1;
    while (m.cells.type[last_tet] != CellType::tetrahedron) --last_tet;
    const auto late = m.cells.vertices[last_tet];
    const std::vector<Index> late_cell(late.begin(), late.end());
    const auto early = m.cells.vertices[1];  // cell 0 is a hexahedron, 1 a tetrahedron
    ASSERT_EQ(m.cells.type[1], CellType::tetrahedron);
    const std::vector<Index> early_cell(early.begin(), early.end());
    m.cells.add(CellType::tetrahedron, late_cell);
    m.cells.add(CellType::tetrahedron, early_cell);
    const std::string serial = error_in_threads(1, m);
    EXPECT_NE(serial.find("is shared by 3 cells (1, "), std::string::npos) << serial;
    EXPECT_EQ(error_in_threads(2, m), serial);
    EXPECT_EQ(error_in_threads(4, m), serial);

    // Orientation faults: the boundary triangles with the lowest and with the highest
    // smallest vertex, each met by a new tetrahedron that uses it the same way round as
    // the cell it bounds (an inverted neighbour). The lower one is named.
    TestMesh o = mixed_block(22);
    const Topology clean = Topology::from_cells(static_cast<Index>(o.points.size()), o.cells);
    std::vector<Index> low, high;
    for (Index f = 0; f < clean.n_faces(); ++f) {
        const auto fv = clean.face_vertices(FaceHandle(f));
        if (!clean.is_boundary(FaceHandle(f)) || fv.size() != 3) continue;
        if (low.empty()) low.assign(fv.begin(), fv.end());
        high.assign(fv.begin(), fv.end());
    }
    ASSERT_LT(*std::min_element(low.begin(), low.end()) + 4096, *std::min_element(high.begin(), high.end()));
    for (const auto& fv : {high, low}) {
        const Index apex = static_cast<Index>(o.points.size());
        o.points.emplace_back(-5, -5, double(apex));
        // A tetrahedron (a, b, c, d) has the face (a, c, b): this one's is fv as it is.
        o.cells.add(CellType::tetrahedron, {fv[0], fv[2], fv[1], apex});
    }
    const std::string serial_o = error_in_threads(1, o);
    EXPECT_NE(serial_o.find("use it with the same orientation"), std::string::npos) << serial_o;
    EXPECT_NE(serial_o.find("face (" + std::to_string(low[0]) + " " + std::to_string(low[1]) + " " +
                            std::to_string(low[2]) + ")"),
              std::string::npos)
        << serial_o;
    EXPECT_EQ(error_in_threads(2, o), serial_o);
    EXPECT_EQ(error_in_threads(4, o), serial_o);
}

TEST(TopologyParallel, SmallMeshesAndNoCells) {
    TestMesh one;
    one.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    one.cells.add(CellType::tetrahedron, {0, 1, 2, 3});
    for (int threads : {1, 4}) {
        const Topology t = build_in_threads(threads, one);
        EXPECT_EQ(t.n_faces(), 4u);
        EXPECT_EQ(t.n_boundary_faces(), 4u);
        const Topology none = Topology::from_cells(7, CellArrays{});
        EXPECT_EQ(none.n_faces(), 0u);
        EXPECT_EQ(none.vertex_exterior(), std::vector<std::uint8_t>(7, 0));
    }
}

}  // namespace
