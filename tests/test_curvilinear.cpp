// SPDX-License-Identifier: MIT
// Curvilinear blocks in the face form: counts, the 26-neighbourhood, IBLANK.
#include <gtest/gtest.h>

#include "polyvol/mesh.hpp"

using namespace polyvol;

namespace {

Grid unit_block(Index ni, Index nj, Index nk, std::vector<std::int32_t> iblank = {}) {
    std::vector<glm::dvec3> p;
    for (Index k = 0; k < nk; ++k)
        for (Index j = 0; j < nj; ++j)
            for (Index i = 0; i < ni; ++i) p.push_back({double(i), double(j), double(k)});
    return make_curvilinear_grid("block", {ni, nj, nk}, std::move(p), std::move(iblank));
}

}  // namespace

TEST(Curvilinear, TwoByTwoByTwoBlock) {
    Grid g = unit_block(3, 3, 3);
    const Topology& t = g.topology;
    EXPECT_EQ(g.kind, GridKind::curvilinear);
    EXPECT_EQ(t.n_vertices(), 27u);
    EXPECT_EQ(t.n_cells(), 8u);
    EXPECT_EQ(t.n_faces(), 36u);  // 3 directions x 3 planes x 4 quads
    EXPECT_EQ(t.n_boundary_faces(), 24u);
    EXPECT_TRUE(t.face_vertex_array().is_uniform());
    int exterior = 0;
    for (Index v = 0; v < 27; ++v) exterior += t.is_exterior(VertexHandle(v));
    EXPECT_EQ(exterior, 26);
    EXPECT_FALSE(t.is_exterior(VertexHandle(g.vertex_at(1, 1, 1))));

    g.topology.build_vertex_neighbours();
    // Centre: the full 26-neighbourhood, element by element.
    const auto centre = g.topology.vertex_neighbours(VertexHandle(g.vertex_at(1, 1, 1)));
    std::vector<Index> expected;
    for (Index v = 0; v < 27; ++v)
        if (v != 13) expected.push_back(v);
    EXPECT_EQ(std::vector<Index>(centre.begin(), centre.end()), expected);
    EXPECT_EQ(g.topology.vertex_neighbours(VertexHandle(g.vertex_at(0, 0, 0))).size(), 7u);
    EXPECT_EQ(g.topology.vertex_neighbours(VertexHandle(g.vertex_at(1, 0, 0))).size(), 11u);
    EXPECT_EQ(g.topology.vertex_neighbours(VertexHandle(g.vertex_at(1, 1, 0))).size(), 17u);
    const auto corner = g.topology.vertex_neighbours(VertexHandle(g.vertex_at(0, 0, 0)));
    EXPECT_EQ(std::vector<Index>(corner.begin(), corner.end()),
              (std::vector<Index>{1, 3, 4, 9, 10, 12, 13}));
}

TEST(Curvilinear, InteriorVerticesHave26Neighbours) {
    Grid g = unit_block(6, 5, 4);
    g.topology.build_vertex_neighbours();
    int interior = 0;
    for (Index k = 0; k < 4; ++k)
        for (Index j = 0; j < 5; ++j)
            for (Index i = 0; i < 6; ++i) {
                const bool inside = i > 0 && i < 5 && j > 0 && j < 4 && k > 0 && k < 3;
                const auto n = g.topology.vertex_neighbours(VertexHandle(g.vertex_at(i, j, k))).size();
                if (inside) {
                    EXPECT_EQ(n, 26u);
                    ++interior;
                }
                EXPECT_EQ(g.topology.is_exterior(VertexHandle(g.vertex_at(i, j, k))), !inside);
            }
    EXPECT_EQ(interior, 4 * 3 * 2);
    EXPECT_EQ(g.topology.n_faces(), 6u * 4 * 3 + 5 * 5 * 3 + 5 * 4 * 4);
}

TEST(Curvilinear, IblankRemovesCellsTouchingBlankedPoints) {
    // 4 x 3 x 3 points, 3 x 2 x 2 = 12 hexahedra; blanking corner (0,0,0) removes one.
    std::vector<std::int32_t> iblank(36, 1);
    iblank[0] = 0;
    Grid g = unit_block(4, 3, 3, iblank);
    EXPECT_EQ(g.topology.n_cells(), 11u);
    ASSERT_NE(g.vertex_properties.find<std::int32_t>("iblank"), nullptr);
    // the blanked point belongs to no cell: no neighbours, not exterior
    g.topology.build_vertex_neighbours();
    EXPECT_EQ(g.topology.vertex_neighbours(VertexHandle(0)).size(), 0u);
    EXPECT_FALSE(g.topology.is_exterior(VertexHandle(0)));

    // Blanking the point (1,1,1) removes the 8 hexahedra around it; fringe values (-1, 2)
    // keep their points.
    std::vector<std::int32_t> hole(36, 1);
    hole[g.vertex_at(1, 1, 1)] = 0;
    hole[g.vertex_at(3, 2, 2)] = -1;
    hole[g.vertex_at(3, 0, 0)] = 2;
    Grid h = unit_block(4, 3, 3, hole);
    EXPECT_EQ(h.topology.n_cells(), 4u);
    // the slab of 1 x 2 x 2 hexahedra left (i = 2) is all boundary: 8 i-faces, 4 j-, 4 k-faces
    EXPECT_EQ(h.topology.n_boundary_faces(), 16u);
    EXPECT_EQ(h.topology.n_faces(), 16u + 4u);
}

TEST(Curvilinear, BadDimensionsAreErrors) {
    EXPECT_THROW(unit_block(1, 3, 3), Error);
    std::vector<glm::dvec3> p(7);
    EXPECT_THROW(make_curvilinear_grid("b", {2, 2, 2}, p), Error);
    EXPECT_THROW(make_curvilinear_grid("b", {2, 2, 2}, std::vector<glm::dvec3>(8), std::vector<std::int32_t>(3)), Error);
}
