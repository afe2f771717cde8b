// SPDX-License-Identifier: MIT
// Issue #7, meshes: degenerate, inverted and repeated cells, empty and one-cell meshes,
// non-conforming neighbours. Each case has an exact expected outcome: counts, volumes,
// or the error message that names the cells.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "error_of.hpp"
#include "mesh_fixtures.hpp"

using namespace polyvol;

namespace {

Grid tets(std::vector<glm::dvec3> p, std::vector<std::array<Index, 4>> cells) {
    CellArrays c;
    for (const auto& t : cells) c.add(CellType::tetrahedron, {t[0], t[1], t[2], t[3]});
    return Grid("tets", std::move(p), std::move(c));
}

std::string build_error(Index n_vertices, const CellArrays& cells) {
    return error_of([&] { (void)Topology::from_cells(n_vertices, cells); });
}

}  // namespace

// --- empty and one-cell meshes ---------------------------------------------------------

TEST(StressMeshEmpty, NoVerticesNoCells) {
    const Grid g("empty", {}, CellArrays{});
    EXPECT_EQ(g.n_vertices(), 0u);
    EXPECT_EQ(g.topology.n_cells(), 0u);
    EXPECT_EQ(g.topology.n_faces(), 0u);
    EXPECT_EQ(g.topology.n_boundary_faces(), 0u);
    Grid h = g;
    h.topology.build_vertex_neighbours();
    EXPECT_TRUE(h.topology.has_vertex_neighbours());
    EXPECT_EQ(check_cell_volumes(g).positive + check_cell_volumes(g).flat + check_cell_volumes(g).inverted, 0u);
    EXPECT_EQ(g.bounds().min, glm::dvec3(0.0));  // documented: an empty grid has the zero box
}

TEST(StressMeshEmpty, VerticesWithoutCells) {
    Grid g("points", {{0, 0, 0}, {1, 2, 3}}, CellArrays{});
    EXPECT_EQ(g.topology.n_faces(), 0u);
    EXPECT_FALSE(g.topology.is_exterior(VertexHandle(0)));
    g.topology.build_vertex_neighbours();
    EXPECT_TRUE(g.topology.vertex_neighbours(VertexHandle(1)).empty());
    EXPECT_EQ(g.bounds().max, glm::dvec3(1, 2, 3));
}

TEST(StressMeshOneCell, EachFixedTypeAlone) {
    const Grid t = fixtures::single_tet();
    EXPECT_EQ(t.topology.n_faces(), 4u);
    EXPECT_EQ(t.topology.n_boundary_faces(), 4u);
    EXPECT_DOUBLE_EQ(cell_volume(t, CellHandle(0)), 1.0 / 6.0);
    const Grid h = fixtures::unit_hex();
    EXPECT_EQ(h.topology.n_faces(), 6u);
    EXPECT_EQ(h.topology.n_boundary_faces(), 6u);
    EXPECT_DOUBLE_EQ(cell_volume(h, CellHandle(0)), 1.0);
    for (Index v = 0; v < 8; ++v) EXPECT_TRUE(h.topology.is_exterior(VertexHandle(v)));
}

TEST(StressMeshVolumes, MixedCellTypesHaveTheirAnalyticVolumes) {
    // hex 1, wedge 1/2 (a right triangle of legs 1 extruded by 1), pyramid 1/3 (unit base,
    // height 1).
    const Grid g = fixtures::hex_wedge_pyramid();
    EXPECT_NEAR(cell_volume(g, CellHandle(0)), 1.0, 1e-15);
    EXPECT_NEAR(cell_volume(g, CellHandle(1)), 0.5, 1e-15);
    EXPECT_NEAR(cell_volume(g, CellHandle(2)), 1.0 / 3.0, 1e-15);
    const CellVolumeCheck c = check_cell_volumes(g);
    EXPECT_EQ(c.positive, 3u);
    EXPECT_EQ(c.flat + c.inverted, 0u);
    EXPECT_NEAR(c.total, 11.0 / 6.0, 1e-14);
    // Polyhedra: a regular pentagon of circumradius 1 (area 5/2 sin 72 deg) extruded by 1, twice.
    const Grid p = fixtures::two_pentagonal_prisms();
    const double prism = 2.5 * std::sin(2.0 * 3.141592653589793 / 5.0);
    EXPECT_NEAR(cell_volume(p, CellHandle(0)), prism, 1e-14);
    EXPECT_NEAR(cell_volume(p, CellHandle(1)), prism, 1e-14);
}

// --- degenerate cells ------------------------------------------------------------------
// Geometric degeneracy is not a topology error (CFD grids have singular axes and flat
// cells); check_cell_volumes reports it, and the renderer draws such cells without NaN
// (test_stress_render.cpp).

TEST(StressMeshDegenerate, ZeroVolumeTetrahedronIsFlat) {
    const Grid g = tets({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.3, 0.3, 0}}, {{0, 1, 2, 3}});
    EXPECT_EQ(g.topology.n_faces(), 4u);
    EXPECT_EQ(cell_volume(g, CellHandle(0)), 0.0);
    const CellVolumeCheck c = check_cell_volumes(g);
    EXPECT_EQ(c.flat, 1u);
    EXPECT_EQ(c.first_flat, 0u);
    EXPECT_EQ(c.positive + c.inverted, 0u);
}

TEST(StressMeshDegenerate, SliverTetrahedronIsPositiveNotFlat) {
    // Four nearly coplanar points: height 1e-6 over a unit triangle, volume 1e-6 / 6.
    const Grid g = tets({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.3, 0.3, 1e-6}}, {{0, 1, 2, 3}});
    EXPECT_NEAR(cell_volume(g, CellHandle(0)), 1e-6 / 6.0, 1e-20);
    const CellVolumeCheck c = check_cell_volumes(g);
    EXPECT_EQ(c.positive, 1u);
    EXPECT_EQ(c.flat, 0u);
    // With a looser tolerance (volume <= 1e-6 d^3, d = sqrt(2)) it counts as flat.
    EXPECT_EQ(check_cell_volumes(g, 1e-6).flat, 1u);
}

TEST(StressMeshDegenerate, CollapsedHexahedronOfCoincidentPoints) {
    // A singular axis as PLOT3D grids have it: distinct vertices at one position. The top
    // face collapsed onto the edge x = 0..1, y = 0 at z = 1: a wedge of volume 1/2.
    std::vector<glm::dvec3> p = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                 {0, 0, 1}, {1, 0, 1}, {1, 0, 1}, {0, 0, 1}};
    CellArrays cells;
    cells.add(CellType::hexahedron, {0, 1, 2, 3, 4, 5, 6, 7});
    const Grid wedge_like("collapsed", p, cells);
    EXPECT_EQ(wedge_like.topology.n_faces(), 6u);
    EXPECT_NEAR(cell_volume(wedge_like, CellHandle(0)), 0.5, 1e-15);
    EXPECT_EQ(check_cell_volumes(wedge_like).positive, 1u);
    // The whole top face on the bottom one: no volume at all.
    for (int k = 4; k < 8; ++k) p[k] = p[k - 4];
    const Grid flat("flat", p, cells);
    EXPECT_EQ(cell_volume(flat, CellHandle(0)), 0.0);
    EXPECT_EQ(check_cell_volumes(flat).flat, 1u);
}

TEST(StressMeshDegenerate, CollapsedHexahedronByRepeatedIndexIsRejected) {
    // A hexahedron that repeats a vertex index (a wedge written as a hex) is an error naming
    // the cell and its vertices, not a silently degenerate cell.
    CellArrays cells;
    cells.add(CellType::hexahedron, {0, 1, 2, 3, 4, 5, 5, 4});
    EXPECT_EQ(build_error(6, cells), "cell 0 (hex) repeats vertex 4 (0 1 2 3 4 5 5 4)");
}

TEST(StressMeshDegenerate, TetrahedronWithDuplicateVertexIsRejected) {
    CellArrays cells;
    cells.add(CellType::tetrahedron, {0, 1, 2, 3});
    cells.add(CellType::tetrahedron, {1, 2, 2, 3});
    EXPECT_EQ(build_error(4, cells), "cell 1 (tet) repeats vertex 2 (1 2 2 3)");
}

TEST(StressMeshDegenerate, DuplicateVerticesAtOnePositionDoNotConnect) {
    // Two tetrahedra meeting at the triangle z = 0 but through copies of its vertices (3..5
    // repeat 0..2): the topology is indices, so they are two separate cells with 8 boundary
    // faces; both have positive volume.
    const Grid g = tets({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}},
                        {{0, 1, 2, 6}, {3, 5, 4, 7}});
    EXPECT_EQ(g.topology.n_faces(), 8u);
    EXPECT_EQ(g.topology.n_boundary_faces(), 8u);
    EXPECT_EQ(check_cell_volumes(g).positive, 2u);
}

// --- inverted and repeated cells -------------------------------------------------------

TEST(StressMeshInverted, LoneInvertedCellIsAcceptedAndReported) {
    // Nothing shares a face with it, so the topology cannot tell; the volume check does.
    const Grid g = tets({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1, 3}});
    EXPECT_DOUBLE_EQ(cell_volume(g, CellHandle(0)), -1.0 / 6.0);
    const CellVolumeCheck c = check_cell_volumes(g);
    EXPECT_EQ(c.inverted, 1u);
    EXPECT_EQ(c.first_inverted, 0u);
    EXPECT_TRUE(is_inverted(g, CellHandle(0)));
}

TEST(StressMeshInverted, InvertedBesideUprightIsATopologyError) {
    CellArrays cells;
    cells.add(CellType::tetrahedron, {0, 1, 2, 3});
    cells.add(CellType::tetrahedron, {0, 1, 2, 4});  // uses (0 1 2) the same way round
    EXPECT_EQ(build_error(5, cells),
              "face (0 2 1): cells 0 and 1 use it with the same orientation: one of them is inverted or "
              "listed twice");
}

TEST(StressMeshInverted, MirroredGridIsConsistentlyInverted) {
    const Grid m = fixtures::mirrored(fixtures::hex_wedge_pyramid());
    EXPECT_EQ(m.topology.n_faces(), fixtures::hex_wedge_pyramid().topology.n_faces());
    const CellVolumeCheck c = check_cell_volumes(m);
    EXPECT_EQ(c.inverted, 3u);
    EXPECT_EQ(c.first_inverted, 0u);
    EXPECT_NEAR(c.total, -11.0 / 6.0, 1e-14);
}

TEST(StressMeshRepeated, CellListedTwiceIsRejected) {
    CellArrays cells;
    cells.add(CellType::tetrahedron, {0, 1, 2, 3});
    cells.add(CellType::tetrahedron, {0, 1, 2, 3});
    EXPECT_EQ(build_error(4, cells),
              "face (0 2 1): cells 0 and 1 use it with the same orientation: one of them is inverted or "
              "listed twice");
    CellArrays hexes;
    hexes.add(CellType::hexahedron, {0, 1, 2, 3, 4, 5, 6, 7});
    hexes.add(CellType::hexahedron, {0, 1, 2, 3, 4, 5, 6, 7});
    EXPECT_NE(build_error(8, hexes).find("cells 0 and 1 use it with the same orientation"), std::string::npos);
}

TEST(StressMeshRepeated, FaceSharedByThreeCellsIsRejected) {
    // Three tetrahedra on the triangle (0 1 2): apexes 3, 4 and 5.
    CellArrays cells;
    cells.add(CellType::tetrahedron, {0, 1, 2, 3});
    cells.add(CellType::tetrahedron, {0, 2, 1, 4});
    cells.add(CellType::tetrahedron, {0, 2, 1, 5});
    EXPECT_EQ(build_error(6, cells), "face (0 2 1) is shared by 3 cells (0, 1, 2); a face has at most two");
    // Quads too: three hexahedra on one square.
    CellArrays hexes;
    hexes.add(CellType::hexahedron, {0, 1, 2, 3, 4, 5, 6, 7});
    hexes.add(CellType::hexahedron, {4, 5, 6, 7, 8, 9, 10, 11});
    hexes.add(CellType::hexahedron, {4, 5, 6, 7, 12, 13, 14, 15});
    EXPECT_NE(build_error(16, hexes).find("is shared by 3 cells (0, 1, 2); a face has at most two"),
              std::string::npos);
}

// --- non-conforming neighbours ----------------------------------------------------------

TEST(StressMeshNonConforming, HangingVerticesLeaveBoundaryFaces) {
    const Grid g = fixtures::non_conforming_hexes();
    EXPECT_EQ(g.n_vertices(), 16u);
    EXPECT_EQ(g.topology.n_faces(), 17u);
    EXPECT_EQ(g.topology.n_boundary_faces(), 16u);
    // The big cell's x = 1 face (1 2 6 5) is a boundary face, though cells lie behind it.
    bool found = false;
    for (Index f = 0; f < g.topology.n_faces(); ++f) {
        const auto fv = g.topology.face_vertices(FaceHandle(f));
        std::vector<Index> s(fv.begin(), fv.end());
        std::sort(s.begin(), s.end());
        if (s == std::vector<Index>{1, 2, 5, 6}) {
            found = true;
            EXPECT_TRUE(g.topology.is_boundary(FaceHandle(f)));
        }
    }
    EXPECT_TRUE(found);
    // The hanging vertices are on boundary faces: exterior, so decimation keeps them.
    EXPECT_TRUE(g.topology.is_exterior(VertexHandle(10)));
    EXPECT_TRUE(g.topology.is_exterior(VertexHandle(11)));
    EXPECT_NEAR(check_cell_volumes(g).total, 2.0, 1e-15);
}

// Cells that list a vertex twice, counted without a topology (what `polyvol convert` says):
// one cell size (tetrahedra, hexahedra: the unrolled scans), mixed sizes, and polyhedra
// (never counted: their vertex list is derived).
TEST(CellChecks, RepeatedVertices) {
    CellArrays tets;
    tets.add(CellType::tetrahedron, {0, 1, 2, 3});
    tets.add(CellType::tetrahedron, {0, 1, 1, 3});
    tets.add(CellType::tetrahedron, {4, 5, 6, 7});
    tets.add(CellType::tetrahedron, {2, 2, 2, 2});
    const RepeatedVertexCheck t = check_repeated_vertices(tets);
    EXPECT_EQ(t.count, 2u);
    EXPECT_EQ(t.first, 1u);

    CellArrays hexes;
    hexes.add(CellType::hexahedron, {0, 1, 2, 3, 4, 5, 6, 7});
    hexes.add(CellType::hexahedron, {0, 1, 2, 3, 4, 5, 6, 0});
    EXPECT_EQ(check_repeated_vertices(hexes).count, 1u);
    EXPECT_EQ(check_repeated_vertices(hexes).first, 1u);

    CellArrays mixed;
    mixed.add(CellType::tetrahedron, {0, 1, 2, 3});
    mixed.add(CellType::wedge, {0, 1, 2, 3, 4, 4});
    mixed.add_polyhedron({{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}});
    mixed.add(CellType::pyramid, {0, 1, 2, 3, 0});
    const RepeatedVertexCheck m = check_repeated_vertices(mixed);
    EXPECT_EQ(m.count, 2u);
    EXPECT_EQ(m.first, 1u);

    EXPECT_EQ(check_repeated_vertices(CellArrays{}).count, 0u);
    EXPECT_EQ(check_repeated_vertices(CellArrays{}).first, invalid_index);
}

// The volume check on cells alone (what `polyvol convert` runs, with no faces built) takes
// each cell's faces from its type's table (a polyhedron's as listed); cell_volume on a Grid
// takes them through the topology's half-faces. The two agree bit for bit, cell by cell
// (so the sums, in cell order, too): fixed types, tetrahedra (their triple product),
// polyhedra, mirrored grids inverted, non-conforming neighbours; then a lone inverted
// tetrahedron and a flat one among upright ones.
TEST(CellChecks, VolumesFromCellsAloneMatchTheGrid) {
    const std::vector<Grid> grids = {fixtures::hex_wedge_pyramid(), fixtures::mirrored(fixtures::hex_wedge_pyramid()),
                                     fixtures::two_pentagonal_prisms(), fixtures::non_conforming_hexes(),
                                     fixtures::single_tet(), fixtures::mirrored(fixtures::single_tet())};
    for (const Grid& g : grids) {
        CellVolumeCheck by_topology;
        for (Index c = 0; c < g.topology.n_cells(); ++c) {
            const double v = cell_volume(g, CellHandle(c));
            by_topology.total += v;
            if (is_inverted(g, CellHandle(c))) ++by_topology.inverted;
            else if (v > 0.0) ++by_topology.positive;
        }
        const CellVolumeCheck by_cells = check_cell_volumes(g.positions, g.topology.cells());
        EXPECT_EQ(by_cells.positive, by_topology.positive) << g.name;
        EXPECT_EQ(by_cells.inverted, by_topology.inverted) << g.name;
        EXPECT_EQ(by_cells.flat, 0u) << g.name;
        EXPECT_EQ(by_cells.total, by_topology.total) << g.name;  // the same triangles in the same order
        EXPECT_EQ(check_cell_volumes(g).total, by_topology.total) << g.name;
    }
    const CellVolumeCheck m = check_cell_volumes(grids[1].positions, grids[1].topology.cells());
    EXPECT_EQ(m.inverted, 3u);
    EXPECT_NEAR(m.total, -11.0 / 6.0, 1e-14);

    // Without a topology nothing stops an inverted cell beside upright ones, nor a flat one.
    const std::vector<glm::dvec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}, {1, 1, 0}};
    CellArrays cells;
    cells.add(CellType::tetrahedron, {0, 1, 2, 3});  // +1/6
    cells.add(CellType::tetrahedron, {0, 1, 2, 4});  // the mirror below: -1/6
    cells.add(CellType::tetrahedron, {0, 1, 2, 5});  // all four in z = 0: flat
    cells.add(CellType::tetrahedron, {0, 2, 1, 4});  // +1/6
    const CellVolumeCheck c = check_cell_volumes(p, cells);
    EXPECT_EQ(c.positive, 2u);
    EXPECT_EQ(c.inverted, 1u);
    EXPECT_EQ(c.first_inverted, 1u);
    EXPECT_EQ(c.flat, 1u);
    EXPECT_EQ(c.first_flat, 2u);
    EXPECT_DOUBLE_EQ(c.total, 1.0 / 6.0);
    EXPECT_EQ(check_cell_volumes(p, CellArrays{}).positive, 0u);
}
