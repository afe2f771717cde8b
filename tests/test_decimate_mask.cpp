// SPDX-License-Identifier: MIT
// The decimation rule on each cell type: constant and one-step fields, regions, scenes.
#include <cmath>
#include <limits>
#include <random>
#include <set>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "test_decimate_grids.hpp"

namespace polyvol {
namespace {

using test::Counts;
using test::counts;
using V = std::vector<double>;

const V one_boundary{0.5};  // buckets: value 0 -> 0, value 1 -> 1

V constant(const Grid& g) { return V(g.positions.size(), 2.0); }
// The step lies between x = 1 and x = 2 of a block with unit spacing.
V step_x(const Grid& g) { return test::field_of(g, [](const glm::dvec3& p) { return p.x >= 2.0 ? 1.0 : 0.0; }); }

Mask run(const Grid& g, const V& values, const V& boundaries = one_boundary) {
    DecimateOptions o;
    if (g.kind == GridKind::curvilinear) o.block_dims = g.dims;
    return decimate(g.topology, values, boundaries, o);
}

// 5 x 5 x 5 points, 4 x 4 x 4 hexahedra: 125 vertices, 27 inside, 98 exterior;
// 3 * 5 * 4 * 4 = 240 quads, 6 * 16 = 96 on the boundary. With n >= 3 no inside quad has
// all four corners exterior, so a constant field keeps exactly the 96 boundary quads.
// Step between x = 1 and 2: the 18 inside vertices at x = 1 and x = 2 stay, the 9 at x = 3
// go. Quads kept: 96 boundary; the 16 + 16 inside quads in the planes x = 1 and x = 2;
// those perpendicular to y or z between x = 0..1 and x = 1..2: 2 * (12 + 12).
// 96 + 32 + 48 = 176.
const Counts hex_constant{98, 240, 96};
const Counts hex_step{116, 240, 176};

TEST(DecimateCurvilinear, ConstantFieldKeepsOnlyExteriorVertices) {
    const Grid g = test::curvilinear_block({5, 5, 5});
    const Mask m = run(g, constant(g));
    EXPECT_EQ(counts(m), hex_constant);
    for (Index v = 0; v < 125; ++v) EXPECT_EQ(m.vertex_active[v], g.topology.is_exterior(VertexHandle(v))) << v;
    for (Index f = 0; f < m.n_faces(); ++f) EXPECT_EQ(m.face_active[f], g.topology.is_boundary(FaceHandle(f))) << f;
    EXPECT_DOUBLE_EQ(m.decimation(), 1.0 - 96.0 / 240.0);
    EXPECT_DOUBLE_EQ(m.vertex_decimation(), 27.0 / 125.0);
}

TEST(DecimateCurvilinear, OneStepKeepsTheVerticesWithANeighbourAcrossIt) {
    const Grid g = test::curvilinear_block({5, 5, 5});
    const V values = step_x(g);
    const Mask m = run(g, values);
    EXPECT_EQ(counts(m), hex_step);
    for (Index v = 0; v < 125; ++v) {
        const auto p = g.positions[v];
        const bool across = p.x == 1.0 || p.x == 2.0;
        EXPECT_EQ(m.vertex_active[v], g.topology.is_exterior(VertexHandle(v)) || across) << v;
    }
    EXPECT_EQ(counts(m), test::reference_decimate(g, values, one_boundary));
}

TEST(DecimateHexahedra, UnstructuredHexahedraGiveTheSameAsTheBlock) {
    const Grid g = test::hex_block({5, 5, 5});
    EXPECT_EQ(counts(run(g, constant(g))), hex_constant);
    EXPECT_EQ(counts(run(g, step_x(g))), hex_step);
}

TEST(DecimateTetrahedra, ConstantAndStepFields) {
    const Grid g = test::tet_block({5, 5, 5});
    // 320 tetrahedra; every hexahedron edge is a tetrahedron edge, so a vertex at x = 1 has
    // its x = 2 neighbour: the same 98 and 116 vertices stay as on hexahedra.
    const Mask c = run(g, constant(g));
    const Mask s = run(g, step_x(g));
    EXPECT_EQ(c.vertices_kept, 98u);
    EXPECT_EQ(s.vertices_kept, 116u);
    EXPECT_EQ(counts(c), test::reference_decimate(g, constant(g), one_boundary));
    EXPECT_EQ(counts(s), test::reference_decimate(g, step_x(g), one_boundary));
    // 320 tetrahedra, 1280 cell faces, 192 boundary triangles: (1280 - 192) / 2 + 192 = 736
    // faces. Kept face counts found by the reference above and recorded: with the constant
    // field 272 (the 192 boundary triangles and 80 inside ones with three exterior corners).
    EXPECT_EQ(c.n_faces(), 736u);
    EXPECT_EQ(c.faces_kept, 272u);
    EXPECT_EQ(s.faces_kept, 548u);
}

TEST(DecimatePolyhedra, AHexahedronGivenAsAPolyhedronChangesNothing) {
    // The 5 x 5 x 5 block with its inside hexahedron (1, 1, 1) given as a 6-face polyhedron.
    const Grid block = test::curvilinear_block({5, 5, 5});
    const CellArrays& hexes = block.topology.cells();
    CellArrays cells;
    const Index inside = 1 + 4 * (1 + 4 * 1);
    for (Index c = 0; c < hexes.size(); ++c) {
        const auto hv = hexes.vertices[c];
        if (c != inside) {
            cells.add(CellType::hexahedron, hv);
            continue;
        }
        std::vector<std::vector<Index>> faces;
        for (int f = 0; f < 6; ++f) {
            std::vector<Index> fv;
            for (int k = 0; k < 4; ++k) fv.push_back(hv[hexahedron_descriptor.faces[f][k]]);
            faces.push_back(fv);
        }
        cells.add_polyhedron(faces);
    }
    Grid g("poly", block.positions, cells);
    g.topology.build_vertex_neighbours();
    ASSERT_EQ(g.topology.cell_type_counts()[int(CellType::polyhedron)], 1u);
    EXPECT_EQ(counts(run(g, constant(g))), hex_constant);
    EXPECT_EQ(counts(run(g, step_x(g))), hex_step);
}

TEST(DecimateMixed, ConstantFieldRemovesTheFacesThroughTheOneInsideVertex) {
    const Grid g = test::mixed_block();
    ASSERT_EQ(g.topology.n_vertices(), 28u);
    ASSERT_EQ(g.topology.n_faces(), 50u);
    ASSERT_EQ(g.topology.n_boundary_faces(), 31u);
    const Mask m = run(g, constant(g));
    EXPECT_EQ(counts(m), (Counts{27, 50, 32}));  // 50 - 18 faces through the centre
    EXPECT_EQ(m.vertex_active[13], 0);
    EXPECT_EQ(counts(m), test::reference_decimate(g, constant(g), one_boundary));
}

TEST(DecimateMixed, OneStepAcrossTheCentreKeepsEverything) {
    const Grid g = test::mixed_block();
    // The step at x = 2 is between the centre (x = 1) and its neighbours at x = 2.
    const Mask m = run(g, step_x(g));
    EXPECT_EQ(counts(m), (Counts{28, 50, 50}));
    // A step at the outside vertex 27 only (no neighbour of the centre): the centre goes.
    V far(28, 0.0);
    far[27] = 1.0;
    EXPECT_EQ(counts(run(g, far)), (Counts{27, 50, 32}));
}

TEST(DecimateRule, ImplicitBlockNeighboursEqualTheCsrOnARandomField) {
    Grid g = test::curvilinear_block({9, 7, 6});
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> pick(0, 5);
    V values(g.positions.size());
    for (double& x : values) x = pick(rng) < 5 ? 1.0 : 2.0;
    const V b{1.5};
    const Mask implicit = run(g, values, b);
    g.topology.build_vertex_neighbours();
    const Mask csr = decimate(g.topology, values, b);
    EXPECT_EQ(implicit.vertex_active, csr.vertex_active);
    EXPECT_EQ(implicit.face_active, csr.face_active);
    EXPECT_EQ(counts(csr), test::reference_decimate(g, values, b));
}

/// The rule's options on a test block (its implicit neighbourhood) or tetrahedra (the CSR,
/// built here), with one importance region.
DecimateOptions rule_options(Grid& g, bool tets, const ImportanceRegion& region) {
    DecimateOptions o;
    if (!tets) o.block_dims = g.dims;
    else g.topology.build_vertex_neighbours();
    o.keep = {region};
    o.positions = g.positions;
    return o;
}

// The ranges a search prepares once give the bucket rule's flags for any boundaries: on the
// implicit block and the CSR, with values on the boundaries themselves (ties), NaN and
// infinities, an importance region, and boundary sets of 1 to 40 values.
TEST(DecimateRule, NeighbourhoodRangesGiveTheBucketRulesFlags) {
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> level(0, 9);
    for (const bool tets : {false, true}) {
        Grid g = tets ? test::tet_block({8, 7, 6}) : test::curvilinear_block({8, 7, 6});
        // Terraces of 0.25 along x + y / 2 (ties with the boundaries below), a few vertices
        // off their terrace.
        V values = test::field_of(g, [](const glm::dvec3& p) { return 0.25 * std::floor(p.x + 0.5 * p.y); });
        for (int k = 0; k < 20; ++k) values[std::size_t(level(rng)) * 31 % values.size()] += 0.25 * level(rng);
        values[17] = std::numeric_limits<double>::quiet_NaN();
        values[101] = std::numeric_limits<double>::infinity();
        values[150] = -std::numeric_limits<double>::infinity();
        const DecimateOptions o = rule_options(g, tets, ImportanceRegion::box({1.5, 1.5, 1.5}, {3.5, 2.5, 2.5}));
        const BucketRuleRanges ranges = bucket_rule_ranges(g.topology, values, o);
        std::vector<std::uint8_t> kept;
        std::size_t differing_sets = 0;
        std::set<std::vector<std::uint8_t>> distinct;
        for (int n = 1; n <= 40; ++n) {
            V b;
            for (int k = 0; k < n; ++k) b.push_back(0.25 * std::uniform_int_distribution<int>(-1, 12)(rng));
            std::sort(b.begin(), b.end());
            b.erase(std::unique(b.begin(), b.end()), b.end());
            const std::vector<std::uint8_t> want = vertices_kept_by_buckets(g.topology, bucket_of(values, b), o);
            vertices_kept_by_ranges(ranges, b, kept);
            EXPECT_EQ(kept, want) << (tets ? "tetrahedra" : "block") << ", " << b.size() << " boundaries";
            differing_sets += kept != want;
            distinct.insert(want);
        }
        EXPECT_EQ(differing_sets, 0u);
        EXPECT_GE(distinct.size(), 5u);  // the boundary sets did give different flags
        // The exterior, the non-finite vertices' neighbourhoods and the region: kept whatever.
        EXPECT_TRUE(ranges.always_kept[17]);
        vertices_kept_by_ranges(ranges, V{}, kept);  // no boundary: one bucket
        EXPECT_EQ(kept, ranges.always_kept);
    }
}

TEST(DecimateRule, FaceRuleSearchCountsWhatTheFaceRuleCounts) {
    std::mt19937 rng(5);
    for (const bool tets : {false, true}) {
        Grid g = tets ? test::tet_block({8, 7, 6}) : test::curvilinear_block({8, 7, 6});
        // Terraces of 0.25 (neighbourhoods of one value: faces no boundary set keeps), ramps
        // between them, a NaN and an importance region (vertices kept whatever).
        V values = test::field_of(g, [](const glm::dvec3& p) { return p.x < 3.0 ? 0.25 * std::floor(p.y) : p.x + 0.3 * p.z; });
        values[40] = std::numeric_limits<double>::quiet_NaN();
        const DecimateOptions o = rule_options(g, tets, ImportanceRegion::box({4.5, 1.5, 1.5}, {6.5, 3.5, 2.5}));
        const BucketRuleRanges ranges = bucket_rule_ranges(g.topology, values, o);
        // Own bits: bit 0 everywhere (no relaxation), bit 1 where x < 4, bit 2 where z < 3,
        // none on a few vertices.
        std::vector<std::uint8_t> own(values.size());
        for (std::size_t v = 0; v < own.size(); ++v) {
            const glm::dvec3& p = g.positions[v];
            own[v] = static_cast<std::uint8_t>(v % 23 == 0 ? 0 : 1 | (p.x < 4.0 ? 2 : 0) | (p.z < 3.0 ? 4 : 0));
        }
        const FaceRuleSearch search = face_rule_search(g.topology, ranges, own);
        EXPECT_LT(search.n_faces(), g.topology.n_faces());
        EXPECT_GE(search.group_bits.size(), 3u);  // faces of several own-bit patterns  // some faces decided once
        EXPECT_GT(search.constant[0], 0u);
        std::vector<std::uint8_t> kept;
        std::vector<std::uint64_t> lanes;
        std::set<std::array<std::size_t, 8>> distinct;
        std::vector<V> sets;
        std::vector<std::array<std::size_t, 8>> one_by_one;
        for (int n = 0; n <= 70; ++n) {
            V b;
            for (int k = 0; k < n; ++k) b.push_back(std::uniform_real_distribution<double>(-0.5, 9.0)(rng));
            if (n % 4 == 1) b.push_back(0.75);  // on a terrace's value
            std::sort(b.begin(), b.end());
            b.erase(std::unique(b.begin(), b.end()), b.end());
            vertices_kept_by_ranges(ranges, b, kept);
            for (std::size_t v = 0; v < kept.size(); ++v) kept[v] = kept[v] ? own[v] : 0;
            const std::array<std::size_t, 8> want = faces_kept_by_bits(g.topology, kept);
            EXPECT_EQ(faces_kept_by_ranges(search, std::span(&b, 1), lanes), std::vector{want})
                << (tets ? "tetrahedra" : "block") << ", " << b.size() << " boundaries";
            distinct.insert(want);
            sets.push_back(b);
            one_by_one.push_back(want);
        }
        // All 71 sets at once (64 lanes, then 7): what each alone gives.
        EXPECT_EQ(faces_kept_by_ranges(search, sets, lanes), one_by_one);
        EXPECT_EQ(faces_kept_by_ranges(search, std::span(sets).subspan(60), lanes),
                  std::vector(one_by_one.begin() + 60, one_by_one.end()));
        EXPECT_TRUE(faces_kept_by_ranges(search, std::span<const V>{}, lanes).empty());
        EXPECT_GE(distinct.size(), 5u);
        EXPECT_THROW(face_rule_search(g.topology, ranges, std::span(own).first(10)), Error);
    }
}

TEST(DecimateCurvilinear, IblankHolesUseTheNeighbourLists) {
    // Blank the point (3, 3, 3) of a 7 x 7 x 7 block: its 8 hexahedra leave, their faces
    // around the hole become boundary faces, and the implicit neighbourhood no longer holds.
    const std::array<Index, 3> d{7, 7, 7};
    std::vector<std::int32_t> iblank(343, 1);
    iblank[3 + 7 * (3 + 7 * 3)] = 0;
    Grid g = make_curvilinear_grid("holed", d, test::block_positions(d), iblank);
    EXPECT_FALSE(uses_implicit_neighbours(g));
    EXPECT_TRUE(uses_implicit_neighbours(test::curvilinear_block(d)));
    const V f = step_x(g);
    g.vertex_properties.add<double>("f", f);
    EXPECT_THROW(decimate(g, "f", one_boundary), Error);  // no CSR yet
    g.topology.build_vertex_neighbours();
    const Mask m = decimate(g, "f", one_boundary);
    EXPECT_EQ(counts(m), test::reference_decimate(g, f, one_boundary));
    // By hand: 218 points on the block's outside; the 26 around the hole become exterior;
    // the blanked point is in no cell and not exterior, so it goes. Kept: 218, the 25 + 25
    // inside points at x = 1 and x = 2 (9 of those at x = 2 are hole-exterior anyway), and
    // the hole-exterior points at x = 3 (8) and x = 4 (9): 285.
    EXPECT_EQ(m.vertices_kept, 285u);
    EXPECT_EQ(m.vertex_active[3 + 7 * (3 + 7 * 3)], 0);
}

TEST(DecimateRule, SameMaskOnOneThreadAndOnMany) {
    const Grid g = test::tet_block({30, 20, 20});
    const V values = test::field_of(g, [](const glm::dvec3& p) { return std::sin(p.x * 0.3) + std::cos(p.y * 0.2) * p.z; });
    const V b = uniform_range_boundaries(-20.0, 20.0, 16);
    Mask one, many;
    {
        tbb::global_control only(tbb::global_control::max_allowed_parallelism, 1);
        one = decimate(g.topology, values, b);
    }
    many = decimate(g.topology, values, b);
    EXPECT_EQ(one.vertex_active, many.vertex_active);
    EXPECT_EQ(one.face_active, many.face_active);
    EXPECT_EQ(counts(one), counts(many));
    EXPECT_EQ(counts(many), test::reference_decimate(g, values, b));
    // the curvilinear path and the local baseline too
    const Grid block = test::curvilinear_block({40, 32, 32});
    Grid hexes = test::hex_block({40, 32, 32});
    const V f = test::field_of(block, [](const glm::dvec3& p) { return std::sin(p.x * 0.2) * std::cos(p.y * 0.3) + p.z * 0.01; });
    LocalOptions lo;
    lo.tolerance = 0.01;
    Mask block_one, local_one;
    {
        tbb::global_control only(tbb::global_control::max_allowed_parallelism, 1);
        block_one = run(block, f, b);
        local_one = decimate_local(hexes.topology, hexes.positions, f, lo);
    }
    const Mask block_many = run(block, f, b);
    const Mask local_many = decimate_local(hexes.topology, hexes.positions, f, lo);
    EXPECT_EQ(block_one.face_active, block_many.face_active);
    EXPECT_EQ(block_one.vertex_active, block_many.vertex_active);
    EXPECT_EQ(local_one.vertex_active, local_many.vertex_active);
    EXPECT_EQ(local_one.face_active, local_many.face_active);
}

TEST(DecimateRule, NonFiniteValuesAreKeptWithTheirNeighbours) {
    const Grid g = test::curvilinear_block({5, 5, 5});
    V values = constant(g);
    values[g.vertex_at(2, 2, 2)] = std::numeric_limits<double>::quiet_NaN();
    const Mask m = run(g, values);
    EXPECT_EQ(m.vertices_kept, 125u);  // the centre and its 26 neighbours: all 27 inside
    EXPECT_EQ(m.faces_kept, 240u);
}

TEST(DecimateRule, ImportanceRegionsKeepTheirVertices) {
    Grid g = test::curvilinear_block({5, 5, 5});
    g.vertex_properties.add<double>("f", constant(g));
    // A box around the centre (2, 2, 2) only: one more vertex, no more faces.
    const std::vector<ImportanceRegion> box{ImportanceRegion::box({1.5, 1.5, 1.5}, {2.5, 2.5, 2.5})};
    Mask m = decimate(g, "f", one_boundary, box);
    EXPECT_EQ(counts(m), (Counts{99, 240, 96}));
    // A sphere around everything keeps everything.
    const std::vector<ImportanceRegion> everything{ImportanceRegion::sphere({2, 2, 2}, 10.0)};
    EXPECT_EQ(counts(decimate(g, "f", one_boundary, everything)), (Counts{125, 240, 240}));
    // A region for another grid does nothing here.
    const std::vector<ImportanceRegion> other{ImportanceRegion::sphere({2, 2, 2}, 10.0, "elsewhere")};
    EXPECT_EQ(counts(decimate(g, "f", one_boundary, other)), hex_constant);
    // Closed: a box whose face passes through vertices keeps them.
    const std::vector<ImportanceRegion> plane{ImportanceRegion::box({1, 0, 0}, {1, 4, 4})};
    EXPECT_EQ(decimate(g, "f", one_boundary, plane).vertices_kept, 98u + 9u);
}

TEST(DecimateRule, ParsesRegions) {
    const auto b = parse_region("box:0,1,2,3,4,5");
    EXPECT_EQ(b.kind, ImportanceRegion::Kind::box);
    EXPECT_EQ(b.min, glm::dvec3(0, 1, 2));
    EXPECT_EQ(b.max, glm::dvec3(3, 4, 5));
    EXPECT_EQ(b.grid, "");
    const auto s = parse_region("bluntfin@sphere:1,2,3,0.5");
    EXPECT_EQ(s.kind, ImportanceRegion::Kind::sphere);
    EXPECT_EQ(s.min, glm::dvec3(1, 2, 3));
    EXPECT_EQ(s.radius, 0.5);
    EXPECT_EQ(s.grid, "bluntfin");
    EXPECT_EQ(parse_region("a@b@box:0,0,0,1,1,1").grid, "a@b");
    EXPECT_TRUE(s.contains({1.5, 2, 3}));
    EXPECT_FALSE(s.contains({1.6, 2, 3}));
    for (const char* bad : {"box:1,2,3", "sphere:0,0,0,-1", "cube:0,0,0,1", "box:1,0,0,0,1,1",
                            "box:0,0,0,1,1,x", "@box:0,0,0,1,1,1", "box:0,,0,1,1,1", "nothing"})
        EXPECT_THROW(parse_region(bad), Error) << bad;
}

TEST(DecimateScene, EveryGridWithOneSetOfBoundaries) {
    Scene scene;
    Grid a = test::curvilinear_block({5, 5, 5});
    a.vertex_properties.add<double>("f", step_x(a));
    Grid b = test::tet_block({5, 5, 5});
    b.name = "tets";
    b.vertex_properties.add<double>("f", constant(b));
    scene.add(std::move(a));
    scene.add(std::move(b));
    const std::vector<ImportanceRegion> keep{ImportanceRegion::sphere({2, 2, 2}, 0.1, "tets")};
    const auto masks = decimate(scene, "f", one_boundary, keep);
    ASSERT_EQ(masks.size(), 2u);
    EXPECT_EQ(counts(masks[0]), hex_step);
    EXPECT_EQ(masks[1].vertices_kept, 99u);
    EXPECT_DOUBLE_EQ(decimation(masks), 1.0 - double(176 + masks[1].faces_kept) / (240.0 + 736.0));
    const std::vector<ImportanceRegion> wrong{ImportanceRegion::sphere({2, 2, 2}, 1.0, "nope")};
    EXPECT_THROW(decimate(scene, "f", one_boundary, wrong), Error);
    EXPECT_THROW(decimate(scene, "g", one_boundary), Error);
}

TEST(DecimateRule, BadInputsRaiseErrors) {
    Grid g = test::hex_block({3, 3, 3});
    const V values = constant(g);
    EXPECT_THROW(decimate(g.topology, V(5, 1.0), one_boundary), Error);     // sizes
    EXPECT_THROW(decimate(g.topology, values, V{2.0, 1.0}), Error);         // unsorted
    EXPECT_THROW(decimate(g.topology, values, V{std::nan("")}), Error);     // NaN
    g.topology.drop_vertex_neighbours();
    try {
        (void)decimate(g.topology, values, one_boundary);
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("build_vertex_neighbours"), std::string::npos);
    }
    DecimateOptions o;
    o.keep.push_back(ImportanceRegion::sphere({0, 0, 0}, 1.0));
    o.block_dims = {3, 3, 3};
    EXPECT_THROW(decimate(g.topology, values, one_boundary, o), Error);  // regions need positions
}

}  // namespace
}  // namespace polyvol
