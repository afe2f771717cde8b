// SPDX-License-Identifier: MIT
// Blocks split 5 tetrahedra per hexahedron: conforming, positive, and the blunt fin's count.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "mesh_fixtures.hpp"
#include "polyvol/convert/scene_io.hpp"
#include "polyvol/convert/tetrahedralize.hpp"

using namespace polyvol;

namespace {

double tet_volume(const Grid& g, CellHandle c) {
    const auto v = g.topology.cell_vertices(c);
    const glm::dvec3 a = g.positions[v[0]], b = g.positions[v[1]], cc = g.positions[v[2]], d = g.positions[v[3]];
    return glm::dot(glm::cross(b - a, cc - a), d - a) / 6.0;
}

}  // namespace

TEST(BlockTetrahedra, ConformingAndPositive) {
    const Grid block = fixtures::stretched_block(4, 3, 3);  // 3 x 2 x 2 hexahedra
    const Grid tets = split_to_tetrahedra(block);
    const Topology& t = tets.topology;
    EXPECT_EQ(t.n_cells(), 60u);
    // Conforming: every boundary quad becomes exactly two boundary triangles.
    EXPECT_EQ(t.n_boundary_faces(), 2 * block.topology.n_boundary_faces());
    EXPECT_EQ(t.n_faces(), (4 * 60 + t.n_boundary_faces()) / 2);
    double volume = 0.0;
    for (Index c = 0; c < t.n_cells(); ++c) {
        const double v = tet_volume(tets, CellHandle(c));
        EXPECT_GT(v, 0.0) << "tet " << c;
        volume += v;
    }
    EXPECT_NEAR(volume, 3.0 * 1.0 * 4.0, 1e-12);  // 3 x (2 * 0.5) x (2 * 2)
    // Fields and vertices are shared with the block.
    EXPECT_EQ(t.n_vertices(), block.topology.n_vertices());
    EXPECT_EQ(tets.kind, GridKind::unstructured);
}

TEST(BlockTetrahedra, CellArraysMatchTheGridSplit) {
    const CellArrays cells = block_tetrahedra({3, 3, 3});
    EXPECT_EQ(cells.size(), 40u);
    const Grid split = split_to_tetrahedra(fixtures::stretched_block(3, 3, 3));
    EXPECT_EQ(cells.vertices.values(), split.topology.cells().vertices.values());
}

TEST(BlockTetrahedra, OnlyCurvilinearGridsSplit) {
    CellArrays cells;
    cells.add(CellType::tetrahedron, {0, 1, 2, 3});
    const Grid g("tet", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, std::move(cells));
    EXPECT_THROW(split_to_tetrahedra(g), Error);
}

TEST(BlockTetrahedra, BluntFinGives187395Tetrahedra) {
    const std::string spec = std::string(POLYVOL_DATA_DIR) + "/bluntfinxyz.bin+" + POLYVOL_DATA_DIR + "/bluntfinq.bin";
    const Scene scene = load_scene(std::vector<std::string>{spec});
    ASSERT_EQ(scene.size(), 1u);
    const Grid tets = split_to_tetrahedra(scene.grids()[0]);
    EXPECT_EQ(tets.topology.n_cells(), 187395u);
    EXPECT_EQ(tets.topology.n_vertices(), 40960u);
    EXPECT_EQ(tets.topology.n_boundary_faces(), 2 * scene.grids()[0].topology.n_boundary_faces());
    EXPECT_EQ(tets.vertex_properties.get<double>("density").size(), 40960u);
    // The grid is right-handed: no tetrahedron is inverted; 77 are flat where the grid
    // collapses points along the fin's wall (a fact of the data, kept in the test).
    int negative = 0, flat = 0;
    for (Index c = 0; c < tets.topology.n_cells(); ++c) {
        const double v = tet_volume(tets, CellHandle(c));
        negative += v < 0;
        flat += v == 0;
    }
    EXPECT_EQ(negative, 0);
    EXPECT_EQ(flat, 77);
}
