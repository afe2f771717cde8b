// SPDX-License-Identifier: MIT
// The half-face kernel on hand-built meshes: counts, incidences, orientation, neighbours,
// and every malformed input raising polyvol::Error.
#include <gtest/gtest.h>

#include <algorithm>

#include "mesh_fixtures.hpp"

using namespace polyvol;
using polyvol::fixtures::newell_normal;

namespace {

std::vector<Index> neighbours(const Topology& t, Index v) {
    const auto n = t.vertex_neighbours(VertexHandle(v));
    return {n.begin(), n.end()};
}

glm::dvec3 centroid(const Grid& g, std::span<const Index> verts) {
    glm::dvec3 c(0.0);
    for (Index v : verts) c += g.positions[v];
    return c / double(verts.size());
}

/// Every half-face of every cell points out of it: its vertex order (reversed on side 1)
/// has a normal facing away from the cell's centroid.
void expect_halffaces_outward(const Grid& g) {
    const Topology& t = g.topology;
    for (Index c = 0; c < t.n_cells(); ++c) {
        const glm::dvec3 cc = centroid(g, t.cell_vertices(CellHandle(c)));
        for (Index h : t.cell_halffaces(CellHandle(c))) {
            EXPECT_EQ(t.incident_cell(HalfFaceHandle(h)), CellHandle(c));
            const auto fv = t.face_vertices(face(HalfFaceHandle(h)));
            std::vector<glm::dvec3> q;
            for (Index v : fv) q.push_back(g.positions[v]);
            if (h & 1) std::reverse(q.begin(), q.end());
            const double d = glm::dot(newell_normal(q), centroid(g, fv) - cc);
            EXPECT_GT(d, 0.0) << "cell " << c << " half-face " << h;
        }
    }
}

}  // namespace

TEST(Handles, HalfFacesAreImplicit) {
    const FaceHandle f(7);
    EXPECT_EQ(halfface(f, 0).idx(), 14u);
    EXPECT_EQ(halfface(f, 1).idx(), 15u);
    EXPECT_EQ(opposite(halfface(f, 0)), halfface(f, 1));
    EXPECT_EQ(face(halfface(f, 1)), f);
    EXPECT_FALSE(VertexHandle().is_valid());
    EXPECT_TRUE(VertexHandle(0).is_valid());
}

TEST(Tetrahedron, SingleCell) {
    Grid g = fixtures::single_tet();
    const Topology& t = g.topology;
    EXPECT_EQ(t.n_vertices(), 4u);
    EXPECT_EQ(t.n_cells(), 1u);
    EXPECT_EQ(t.n_faces(), 4u);
    EXPECT_EQ(t.n_halffaces(), 8u);
    EXPECT_EQ(t.n_boundary_faces(), 4u);
    for (Index f = 0; f < 4; ++f) {
        EXPECT_TRUE(t.is_boundary(FaceHandle(f)));
        EXPECT_EQ(t.incident_cell(halfface(FaceHandle(f), 0)), CellHandle(0));
        EXPECT_FALSE(t.incident_cell(halfface(FaceHandle(f), 1)).is_valid());
    }
    for (Index v = 0; v < 4; ++v) EXPECT_TRUE(t.is_exterior(VertexHandle(v)));
    expect_halffaces_outward(g);
    g.topology.build_vertex_neighbours();
    EXPECT_EQ(neighbours(g.topology, 0), (std::vector<Index>{1, 2, 3}));
    EXPECT_EQ(neighbours(g.topology, 3), (std::vector<Index>{0, 1, 2}));
    EXPECT_EQ(t.cell_type_counts()[int(CellType::tetrahedron)], 1u);
}

TEST(Tetrahedron, TwoSharingAFace) {
    Grid g = fixtures::two_tets();
    const Topology& t = g.topology;
    EXPECT_EQ(t.n_faces(), 7u);
    EXPECT_EQ(t.n_boundary_faces(), 6u);
    // Exactly one face has a cell on both sides, and it is (0, 1, 2).
    int interior = 0;
    for (Index f = 0; f < t.n_faces(); ++f) {
        if (t.is_boundary(FaceHandle(f))) continue;
        ++interior;
        auto fv = t.face_vertices(FaceHandle(f));
        std::vector<Index> s(fv.begin(), fv.end());
        std::sort(s.begin(), s.end());
        EXPECT_EQ(s, (std::vector<Index>{0, 1, 2}));
        EXPECT_EQ(t.incident_cell(halfface(FaceHandle(f), 0)), CellHandle(0));
        EXPECT_EQ(t.incident_cell(halfface(FaceHandle(f), 1)), CellHandle(1));
    }
    EXPECT_EQ(interior, 1);
    expect_halffaces_outward(g);
    g.topology.build_vertex_neighbours();
    EXPECT_EQ(neighbours(g.topology, 0), (std::vector<Index>{1, 2, 3, 4}));
    EXPECT_EQ(neighbours(g.topology, 1), (std::vector<Index>{0, 2, 3, 4}));
    EXPECT_EQ(neighbours(g.topology, 2), (std::vector<Index>{0, 1, 3, 4}));
    EXPECT_EQ(neighbours(g.topology, 3), (std::vector<Index>{0, 1, 2}));
    EXPECT_EQ(neighbours(g.topology, 4), (std::vector<Index>{0, 1, 2}));
}

TEST(CellTables, EveryFixedTypeFacesOutward) {
    // One positive cell of each type on its own: all faces on the boundary and outward.
    struct Case { CellType type; std::vector<glm::dvec3> p; };
    const std::vector<Case> cases = {
        {CellType::tetrahedron, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}},
        {CellType::hexahedron, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}},
        // VTK wedge: triangle (0, 1, 2) faces away from (3, 4, 5)
        {CellType::wedge, {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}, {0, 1, 1}, {1, 0, 1}}},
        {CellType::pyramid, {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 1}}},
    };
    for (const auto& c : cases) {
        const CellDescriptor& d = descriptor(c.type);
        std::vector<Index> verts(d.n_vertices);
        for (int i = 0; i < d.n_vertices; ++i) verts[i] = Index(i);
        CellArrays cells;
        cells.add(c.type, verts);
        Grid g("one", c.p, std::move(cells));
        EXPECT_EQ(g.topology.n_faces(), Index(d.n_faces)) << d.name;
        EXPECT_EQ(g.topology.n_boundary_faces(), Index(d.n_faces)) << d.name;
        expect_halffaces_outward(g);
        // every edge of the table is an edge of some face
        for (int e = 0; e < d.n_edges; ++e) {
            bool found = false;
            for (int f = 0; f < d.n_faces && !found; ++f)
                for (int k = 0; k < d.face_size[f]; ++k) {
                    const int a = d.faces[f][k], b = d.faces[f][(k + 1) % d.face_size[f]];
                    if ((a == d.edges[e][0] && b == d.edges[e][1]) || (a == d.edges[e][1] && b == d.edges[e][0]))
                        found = true;
                }
            EXPECT_TRUE(found) << d.name << " edge " << e;
        }
    }
}

TEST(Mixed, HexNextToWedgeNextToPyramid) {
    Grid g = fixtures::hex_wedge_pyramid();
    const Topology& t = g.topology;
    EXPECT_EQ(t.n_vertices(), 11u);
    EXPECT_EQ(t.n_cells(), 3u);
    EXPECT_EQ(t.n_faces(), 14u);           // 6 + 5 + 5 local faces, two shared
    EXPECT_EQ(t.n_boundary_faces(), 12u);
    const auto counts = t.cell_type_counts();
    EXPECT_EQ(counts[int(CellType::hexahedron)], 1u);
    EXPECT_EQ(counts[int(CellType::wedge)], 1u);
    EXPECT_EQ(counts[int(CellType::pyramid)], 1u);
    EXPECT_EQ(counts[int(CellType::tetrahedron)], 0u);
    EXPECT_FALSE(t.face_vertex_array().is_uniform());  // triangles and quadrilaterals
    expect_halffaces_outward(g);
    for (Index v = 0; v < 11; ++v) EXPECT_TRUE(t.is_exterior(VertexHandle(v)));
    g.topology.build_vertex_neighbours();
    EXPECT_EQ(neighbours(g.topology, 0), (std::vector<Index>{1, 2, 3, 4, 5, 6, 7}));
    EXPECT_EQ(neighbours(g.topology, 1), (std::vector<Index>{0, 2, 3, 4, 5, 6, 7, 8, 9, 10}));
    EXPECT_EQ(neighbours(g.topology, 8), (std::vector<Index>{1, 2, 5, 6, 9, 10}));
    EXPECT_EQ(neighbours(g.topology, 10), (std::vector<Index>{1, 2, 8, 9}));
}

TEST(Polyhedron, PentagonalPrismsShareAPentagon) {
    Grid g = fixtures::two_pentagonal_prisms();
    const Topology& t = g.topology;
    EXPECT_EQ(t.n_cells(), 2u);
    EXPECT_EQ(t.n_faces(), 13u);
    EXPECT_EQ(t.n_boundary_faces(), 12u);
    EXPECT_EQ(t.cell_type_counts()[int(CellType::polyhedron)], 2u);
    EXPECT_EQ(t.cell_vertices(CellHandle(0)).size(), 10u);
    expect_halffaces_outward(g);
    g.topology.build_vertex_neighbours();
    // a vertex of the middle pentagon shares a cell with all 14 others
    EXPECT_EQ(g.topology.vertex_neighbours(VertexHandle(5)).size(), 14u);
    EXPECT_EQ(g.topology.vertex_neighbours(VertexHandle(0)).size(), 9u);
}

TEST(Neighbours, CanBeDroppedAndRebuilt) {
    Grid g = fixtures::two_tets();
    EXPECT_FALSE(g.topology.has_vertex_neighbours());
    g.topology.build_vertex_neighbours();
    EXPECT_TRUE(g.topology.has_vertex_neighbours());
    const std::size_t with = g.topology.bytes();
    g.topology.drop_vertex_neighbours();
    EXPECT_FALSE(g.topology.has_vertex_neighbours());
    EXPECT_LT(g.topology.bytes(), with);
}

namespace {

std::string build_error(Index n_vertices, const CellArrays& cells) {
    try {
        Topology::from_cells(n_vertices, cells);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST(Malformed, FaceSharedByThreeCells) {
    CellArrays cells;
    cells.add(CellType::tetrahedron, {0, 1, 2, 3});
    cells.add(CellType::tetrahedron, {0, 2, 1, 4});
    cells.add(CellType::tetrahedron, {0, 2, 1, 5});
    const std::string what = build_error(6, cells);
    EXPECT_NE(what.find("face (0 2 1) is shared by 3 cells (0, 1, 2)"), std::string::npos) << what;
}

TEST(Malformed, RepeatedVertex) {
    CellArrays cells;
    cells.add(CellType::tetrahedron, {0, 1, 1, 3});
    EXPECT_NE(build_error(4, cells).find("cell 0 (tet) repeats vertex 1"), std::string::npos);
}

TEST(Malformed, VertexOutOfRange) {
    CellArrays cells;
    cells.add(CellType::tetrahedron, {0, 1, 2, 3});
    cells.add(CellType::tetrahedron, {0, 2, 1, 9});
    EXPECT_NE(build_error(5, cells).find("cell 1 (tet) uses vertex 9 of only 5"), std::string::npos);
}

TEST(Malformed, WrongVertexCount) {
    CellArrays cells;
    cells.add(CellType::hexahedron, {0, 1, 2, 3, 4, 5, 6});
    EXPECT_NE(build_error(8, cells).find("cell 0 (hex) has 7 vertices; a hex has 8"), std::string::npos);
    CellArrays wedge;
    wedge.add(CellType::wedge, {0, 1, 2, 3, 4});
    EXPECT_NE(build_error(8, wedge).find("has 5 vertices; a wedge has 6"), std::string::npos);
}

TEST(Malformed, CellListedTwice) {
    CellArrays cells;
    cells.add(CellType::tetrahedron, {0, 1, 2, 3});
    cells.add(CellType::tetrahedron, {0, 1, 2, 3});
    EXPECT_NE(build_error(4, cells).find("same orientation"), std::string::npos);
}

TEST(Malformed, InvertedNeighbour) {
    CellArrays cells;
    cells.add(CellType::tetrahedron, {0, 1, 2, 3});
    cells.add(CellType::tetrahedron, {0, 1, 2, 4});  // shares (0 1 2) the same way round
    const std::string what = build_error(5, cells);
    EXPECT_NE(what.find("cells 0 and 1 use it with the same orientation"), std::string::npos) << what;
}

TEST(Malformed, PolyhedronWithTooFewFaces) {
    CellArrays cells;
    cells.add_polyhedron({{0, 1, 2}, {0, 2, 3}, {0, 3, 1}});
    EXPECT_NE(build_error(4, cells).find("has 3 faces; at least 4 needed"), std::string::npos);
}

TEST(Malformed, ErrorsAreTheProjectType) {
    CellArrays cells;
    cells.add(CellType::pyramid, {0, 1, 2, 3, 3});
    EXPECT_THROW(Topology::from_cells(5, cells), polyvol::Error);
}

TEST(Empty, NoCells) {
    const Topology t = Topology::from_cells(3, CellArrays{});
    EXPECT_EQ(t.n_faces(), 0u);
    EXPECT_EQ(t.n_cells(), 0u);
    EXPECT_FALSE(t.is_exterior(VertexHandle(2)));
}

TEST(RaggedArray, UniformUntilARowDiffers) {
    RaggedArray a;
    const Index r0[] = {1, 2, 3}, r1[] = {4, 5, 6}, r2[] = {7, 8, 9, 10};
    a.push_back(r0);
    a.push_back(r1);
    EXPECT_TRUE(a.is_uniform());
    a.push_back(r2);
    EXPECT_FALSE(a.is_uniform());
    ASSERT_EQ(a.size(), 3u);
    EXPECT_EQ(std::vector<Index>(a[1].begin(), a[1].end()), (std::vector<Index>{4, 5, 6}));
    EXPECT_EQ(std::vector<Index>(a[2].begin(), a[2].end()), (std::vector<Index>{7, 8, 9, 10}));
    EXPECT_EQ(a.row_begin(2), 6u);
}
