// SPDX-License-Identifier: MIT
// 6-per-hexahedron splits: Kuhn on blocks, the smallest-vertex rule on unstructured hexahedra,
// wedges and pyramids (every vertex numbering of a cell checked), conforming and positive.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <set>

#include <glm/geometric.hpp>

#include "mesh_fixtures.hpp"
#include "polyvol/convert/scene_io.hpp"
#include "polyvol/convert/tetrahedralize.hpp"
#include "polyvol/mesh/cell_volume.hpp"

using namespace polyvol;

namespace {

double tet_volume(const Grid& g, Index c) {
    const auto v = g.topology.cell_vertices(CellHandle(c));
    const auto& p = g.positions;
    return glm::dot(glm::cross(p[v[1]] - p[v[0]], p[v[2]] - p[v[0]]), p[v[3]] - p[v[0]]) / 6.0;
}

struct VolumeCheck {
    double sum = 0;
    int non_positive = 0;
};
VolumeCheck volumes(const Grid& g) {
    VolumeCheck r;
    for (Index c = 0; c < g.topology.n_cells(); ++c) {
        const double v = tet_volume(g, c);
        r.sum += v;
        r.non_positive += v <= 0.0;
    }
    return r;
}

/// Boundary triangles a grid's boundary faces become when every quad is cut in two.
std::size_t boundary_triangles(const Grid& g) {
    std::size_t n = 0;
    for (Index f = 0; f < g.topology.n_faces(); ++f)
        if (g.topology.is_boundary(FaceHandle(f))) n += g.topology.face_vertices(FaceHandle(f)).size() - 2;
    return n;
}

/// Conforming: every boundary quad became two boundary triangles, every inner triangle is
/// shared by two tetrahedra.
void expect_conforming(const Grid& original, const Grid& tets) {
    const Topology& t = tets.topology;
    EXPECT_EQ(t.n_boundary_faces(), boundary_triangles(original));
    EXPECT_EQ(2 * t.n_faces() - t.n_boundary_faces(), 4 * t.n_cells());
}

/// Edges of the tetrahedra, as (low, high).
std::set<std::pair<Index, Index>> tet_edges(const Grid& g) {
    std::set<std::pair<Index, Index>> e;
    for (Index c = 0; c < g.topology.n_cells(); ++c) {
        const auto v = g.topology.cell_vertices(CellHandle(c));
        for (int i = 0; i < 4; ++i)
            for (int j = i + 1; j < 4; ++j) e.insert({std::min(v[i], v[j]), std::max(v[i], v[j])});
    }
    return e;
}

/// Every quad face of `cell` (type t, global vertices v) is cut along its smallest vertex.
void expect_smallest_vertex_diagonals(CellType t, std::span<const Index> v, const Grid& tets) {
    const auto edges = tet_edges(tets);
    const CellDescriptor& d = descriptor(t);
    for (int f = 0; f < d.n_faces; ++f) {
        if (d.face_size[std::size_t(f)] != 4) continue;
        Index q[4];
        for (int i = 0; i < 4; ++i) q[i] = v[std::size_t(d.faces[std::size_t(f)][std::size_t(i)])];
        const int m = int(std::min_element(q, q + 4) - q);
        const Index a = q[m], b = q[(m + 2) % 4], c = q[(m + 1) % 4], e = q[(m + 3) % 4];
        EXPECT_TRUE(edges.count({std::min(a, b), std::max(a, b)})) << "face " << f;
        EXPECT_FALSE(edges.count({std::min(c, e), std::max(c, e)})) << "face " << f;
    }
}

/// One cell of type t over reference corners, its vertices numbered by `order`: local corner
/// c is global vertex order[c].
Grid numbered_cell(CellType t, const std::vector<glm::dvec3>& corners, const std::vector<Index>& order) {
    std::vector<glm::dvec3> p(corners.size());
    for (std::size_t c = 0; c < corners.size(); ++c) p[order[c]] = corners[c];
    CellArrays cells;
    cells.add(t, std::span<const Index>(order));
    return Grid("cell", std::move(p), std::move(cells));
}

const std::vector<glm::dvec3> hex_corners = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                             {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};

}  // namespace

// ---- curvilinear blocks: Kuhn ----

TEST(KuhnSplit, BlockIsConformingAndPositive) {
    const Grid block = fixtures::stretched_block(4, 3, 3);  // 3 x 2 x 2 hexahedra
    const Grid tets = split_to_tetrahedra(block, HexSplit::six);
    EXPECT_EQ(tets.topology.n_cells(), 72u);
    expect_conforming(block, tets);
    EXPECT_EQ(tets.topology.n_boundary_faces(), 2 * block.topology.n_boundary_faces());
    const auto v = volumes(tets);
    EXPECT_EQ(v.non_positive, 0);
    EXPECT_NEAR(v.sum, 3.0 * 1.0 * 4.0, 1e-12);
    for (Index c = 0; c < tets.topology.n_cells(); ++c) EXPECT_NEAR(tet_volume(tets, c), 1.0 / 6.0, 1e-15);
    EXPECT_EQ(tets.kind, GridKind::unstructured);
    EXPECT_EQ(tets.n_vertices(), block.n_vertices());
}

TEST(KuhnSplit, CellArraysMatchTheGridSplitAndTheSmallestVertexRule) {
    const Grid block = fixtures::stretched_block(3, 4, 2);
    const CellArrays kuhn = block_tetrahedra_kuhn({3, 4, 2});
    EXPECT_EQ(kuhn.size(), 6u * 2 * 3 * 1);
    EXPECT_EQ(kuhn.vertices.values(), split_to_tetrahedra(block, HexSplit::six).topology.cells().vertices.values());
    // On an (i fastest) block, the smallest-vertex rule cuts every quad the way Kuhn does.
    const Grid by_rule("rule", block.positions, tetrahedra_by_smallest_vertex(block.topology.cells()));
    EXPECT_EQ(by_rule.topology.n_cells(), kuhn.size());
    expect_conforming(block, by_rule);
    for (const auto& hex : {CellHandle(0), CellHandle(5)})
        expect_smallest_vertex_diagonals(CellType::hexahedron, block.topology.cell_vertices(hex), by_rule);
}

TEST(KuhnSplit, FiveSplitIsUnchangedAndCarriesCellFields) {
    Grid block = fixtures::stretched_block(3, 3, 3);
    block.cell_properties.add("id", std::vector<std::int32_t>{0, 1, 2, 3, 4, 5, 6, 7});
    const Grid five = split_to_tetrahedra(block, HexSplit::five);
    EXPECT_EQ(five.topology.cells().vertices.values(), block_tetrahedra({3, 3, 3}).vertices.values());
    const auto& id = five.cell_properties.get<std::int32_t>("id");
    ASSERT_EQ(id.size(), 40u);
    EXPECT_EQ(id[4], 0);
    EXPECT_EQ(id[5], 1);
    EXPECT_EQ(id[39], 7);
    const Grid six = split_to_tetrahedra(block, HexSplit::six);
    EXPECT_EQ(six.cell_properties.get<std::int32_t>("id")[6 * 5 + 3], 5);
}

TEST(KuhnSplit, BluntFinGives224874Tetrahedra) {
    const std::string spec = std::string(POLYVOL_DATA_DIR) + "/bluntfinxyz.bin+" + POLYVOL_DATA_DIR + "/bluntfinq.bin";
    const Scene scene = load_scene(std::vector<std::string>{spec});
    const Grid& fin = scene.grids()[0];
    const Grid tets = split_to_tetrahedra(fin, HexSplit::six);
    EXPECT_EQ(tets.topology.n_cells(), 6u * 37479u);
    EXPECT_EQ(tets.topology.n_cells(), 224874u);
    EXPECT_EQ(tets.topology.n_boundary_faces(), 2 * fin.topology.n_boundary_faces());
    EXPECT_EQ(tets.vertex_properties.get<double>("density").size(), 40960u);
    int negative = 0;
    for (Index c = 0; c < tets.topology.n_cells(); ++c) negative += tet_volume(tets, c) < 0;
    EXPECT_EQ(negative, 0);
}

// ---- the smallest-vertex rule, every numbering of one cell ----

TEST(SmallestVertexRule, EveryNumberingOfAHexahedron) {
    std::vector<Index> order(8);
    std::iota(order.begin(), order.end(), 0u);
    std::size_t fives = 0, sixes = 0, cases = 0;
    do {
        const Grid hex = numbered_cell(CellType::hexahedron, hex_corners, order);
        const Grid tets("t", hex.positions, tetrahedra_by_smallest_vertex(hex.topology.cells()));
        const Index n = tets.topology.n_cells();
        ASSERT_TRUE(n == 5 || n == 6) << cases;
        (n == 5 ? fives : sixes) += 1;
        const auto v = volumes(tets);
        ASSERT_EQ(v.non_positive, 0) << cases;
        ASSERT_NEAR(v.sum, 1.0, 1e-14) << cases;
        ASSERT_EQ(tets.topology.n_boundary_faces(), 12u) << cases;
        expect_smallest_vertex_diagonals(CellType::hexahedron, order, tets);
        ++cases;
    } while (std::next_permutation(order.begin(), order.end()));
    EXPECT_EQ(cases, 40320u);
    // 5 exactly when none of the three faces away from the smallest vertex V is cut through
    // the corner opposite V: the smallest of the other seven must be one of the three corners
    // sharing two of those faces (3/7), and then the third face must agree (1/2): 3/14.
    EXPECT_EQ(fives, 40320u * 3 / 14);
    EXPECT_EQ(sixes, 40320u * 11 / 14);
}

TEST(SmallestVertexRule, EveryNumberingOfAWedgeAndAPyramid) {
    const std::vector<glm::dvec3> wedge = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, -1}, {1, 0, -1}, {0, 1, -1}};
    std::vector<Index> order(6);
    std::iota(order.begin(), order.end(), 0u);
    do {
        const Grid cell = numbered_cell(CellType::wedge, wedge, order);
        const Grid tets("t", cell.positions, tetrahedra_by_smallest_vertex(cell.topology.cells()));
        ASSERT_EQ(tets.topology.n_cells(), 3u);
        const auto v = volumes(tets);
        ASSERT_EQ(v.non_positive, 0);
        ASSERT_NEAR(v.sum, 0.5, 1e-15);
        ASSERT_EQ(tets.topology.n_boundary_faces(), 8u);
        expect_smallest_vertex_diagonals(CellType::wedge, order, tets);
    } while (std::next_permutation(order.begin(), order.end()));

    const std::vector<glm::dvec3> pyramid = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 1}};
    order.resize(5);
    std::iota(order.begin(), order.end(), 0u);
    do {
        const Grid cell = numbered_cell(CellType::pyramid, pyramid, order);
        const Grid tets("t", cell.positions, tetrahedra_by_smallest_vertex(cell.topology.cells()));
        ASSERT_EQ(tets.topology.n_cells(), 2u);
        const auto v = volumes(tets);
        ASSERT_EQ(v.non_positive, 0);
        ASSERT_NEAR(v.sum, 1.0 / 3.0, 1e-15);
        expect_smallest_vertex_diagonals(CellType::pyramid, order, tets);
    } while (std::next_permutation(order.begin(), order.end()));
}

// ---- unstructured meshes ----

TEST(SmallestVertexRule, ShuffledHexahedralMeshIsConforming) {
    const Grid block = fixtures::stretched_block(5, 4, 4);  // 4 x 3 x 3 hexahedra
    std::mt19937 rng(11);
    for (int trial = 0; trial < 20; ++trial) {
        // The same hexahedra, vertices numbered at random: the face diagonals vary.
        std::vector<Index> renumber(block.n_vertices());
        std::iota(renumber.begin(), renumber.end(), 0u);
        std::shuffle(renumber.begin(), renumber.end(), rng);
        std::vector<glm::dvec3> p(block.n_vertices());
        for (Index v = 0; v < block.n_vertices(); ++v) p[renumber[v]] = block.positions[v];
        CellArrays cells;
        for (Index c = 0; c < block.topology.n_cells(); ++c) {
            std::array<Index, 8> hex{};
            const auto old = block.topology.cell_vertices(CellHandle(c));
            for (int i = 0; i < 8; ++i) hex[std::size_t(i)] = renumber[old[std::size_t(i)]];
            cells.add(CellType::hexahedron, hex);
        }
        Grid mesh("shuffled", std::move(p), std::move(cells));
        mesh.vertex_properties.add("x", std::vector<double>(mesh.n_vertices(), 1.5));
        const Grid tets = split_to_tetrahedra(mesh, HexSplit::six);
        expect_conforming(mesh, tets);
        EXPECT_EQ(tets.topology.n_boundary_faces(), 2 * mesh.topology.n_boundary_faces());
        const auto v = volumes(tets);
        EXPECT_EQ(v.non_positive, 0);
        EXPECT_NEAR(v.sum, 4.0 * 1.5 * 6.0, 1e-12);
        EXPECT_GE(tets.topology.n_cells(), 5u * 36);
        EXPECT_LE(tets.topology.n_cells(), 6u * 36);
        EXPECT_EQ(tets.vertex_properties.get<double>("x").size(), mesh.n_vertices());
    }
}

TEST(SmallestVertexRule, MixedHexWedgePyramidMesh) {
    const Grid mixed = fixtures::hex_wedge_pyramid();
    std::vector<Index> parent;
    const CellArrays cells = tetrahedra_by_smallest_vertex(mixed.topology.cells(), &parent);
    const Grid tets("t", mixed.positions, cells);
    expect_conforming(mixed, tets);
    const auto v = volumes(tets);
    EXPECT_EQ(v.non_positive, 0);
    EXPECT_NEAR(v.sum, 1.0 + 0.5 + 1.0 / 3.0, 1e-14);
    ASSERT_EQ(parent.size(), tets.topology.n_cells());
    EXPECT_EQ(std::count(parent.begin(), parent.end(), 1u), 3);  // the wedge
    EXPECT_EQ(std::count(parent.begin(), parent.end(), 2u), 2);  // the pyramid
    for (Index c = 0; c < 3; ++c)
        expect_smallest_vertex_diagonals(mixed.topology.cell_type(CellHandle(c)),
                                         mixed.topology.cell_vertices(CellHandle(c)), tets);
}

TEST(SmallestVertexRule, FiveOnUnstructuredIsAnError) {
    const Grid mixed = fixtures::hex_wedge_pyramid();
    EXPECT_THROW(split_to_tetrahedra(mixed, HexSplit::five), Error);
    // Without a vertex inside it, a polyhedron cannot be split.
    EXPECT_THROW(tetrahedra_by_smallest_vertex(fixtures::two_pentagonal_prisms().topology.cells()), Error);
}

TEST(SmallestVertexRule, PolyhedraSplitAroundAVertexAddedInside) {
    // Each pentagonal prism: 2 pentagons (3 triangles each) and 5 quads (2 each), coned to
    // its vertex centroid (0, 0, layer + 0.5): 16 tetrahedra, the prism's volume, conforming.
    const Grid prisms = fixtures::two_pentagonal_prisms();
    const Grid t = split_to_tetrahedra(prisms, HexSplit::six);
    ASSERT_EQ(t.positions.size(), 17u);
    EXPECT_NEAR(t.positions[15].x, 0.0, 1e-15);
    EXPECT_NEAR(t.positions[15].y, 0.0, 1e-15);
    EXPECT_EQ(t.positions[15].z, 0.5);
    EXPECT_EQ(t.positions[16].z, 1.5);
    EXPECT_EQ(t.topology.n_cells(), 32);
    const double pentagon = 2.5 * std::sin(2.0 * 3.141592653589793 / 5);
    const CellVolumeCheck v = check_cell_volumes(t);
    EXPECT_EQ(v.positive, 32u);
    EXPECT_NEAR(v.total, 2 * pentagon, 1e-12);
    // The shared pentagon is cut the same way from both sides: only the outside is boundary.
    EXPECT_EQ(t.topology.n_boundary_faces(), 2 * 3 + 2 * 5 * 2);
}
