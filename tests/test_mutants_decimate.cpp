// SPDX-License-Identifier: MIT
// Issue 20: tests for what mutation testing of decimate/ (scripts/mutants.py) found the
// suite did not notice. Every expected value is worked out by hand in the comments (or by a
// brute force written here), not by calling the code under test twice.
#include <cmath>
#include <limits>
#include <set>

#include <gtest/gtest.h>

#include "test_decimate_grids.hpp"

namespace polyvol {
namespace {

using V = std::vector<double>;

// --- target.cpp -----------------------------------------------------------------------

TEST(MutantsTarget, TheTargetIsAFractionOfTheClosedUnitInterval) {
    // 0 and 1 themselves are fractions; anything past them, however close, is not.
    EXPECT_NO_THROW(check_target(0.0));
    EXPECT_NO_THROW(check_target(1.0));
    EXPECT_NO_THROW(check_target(0.5));
    EXPECT_THROW(check_target(1.001), Error);
    EXPECT_THROW(check_target(std::nextafter(1.0, 2.0)), Error);
    EXPECT_THROW(check_target(-std::numeric_limits<double>::denorm_min()), Error);
    EXPECT_THROW(check_target(std::numeric_limits<double>::infinity()), Error);
}

TEST(MutantsTarget, TheLadderAndItsRefinementTryExactlyTheDocumentedCounts) {
    // From 1 to 20 the ladder is 1, 2, 3, 4, 5, 7, 9, 12, 15, 19, 20 (each rung
    // max(n + 1, ceil(1.25 n)), the last cut to 20): 11 evaluations. rate(N) = N / 100.
    std::set<int> asked;
    auto boundaries = [&](int n) {
        asked.insert(n);
        return V{double(n)};
    };
    auto rate = [](std::span<const double> b) { return b[0] / 100.0; };
    // 0.2 is reached at the last rung exactly: nothing after it to refine towards.
    auto r = find_target(0.2, 1, 20, boundaries, rate);
    EXPECT_EQ(r.n, 20);
    EXPECT_EQ(r.evaluations, 11);
    EXPECT_EQ(asked, (std::set<int>{1, 2, 3, 4, 5, 7, 9, 12, 15, 19, 20}));
    // 0.11: the best rung is 12 (error 0.01; 9 is 0.02 off), its neighbours are 9 and 15, so
    // 10, 11, 13 and 14 are tried too: 15 evaluations, and 11 hits the target exactly.
    asked.clear();
    r = find_target(0.11, 1, 20, boundaries, rate);
    EXPECT_EQ(r.n, 11);
    EXPECT_EQ(r.reached, 0.11);
    EXPECT_EQ(r.evaluations, 15);
    EXPECT_EQ(asked, (std::set<int>{1, 2, 3, 4, 5, 7, 9, 10, 11, 12, 13, 14, 15, 19, 20}));
    // 0.0: the best is the first rung; its refinement interval (1, 2) is empty.
    asked.clear();
    r = find_target(0.0, 1, 20, boundaries, rate);
    EXPECT_EQ(r.n, 1);
    EXPECT_EQ(r.evaluations, 11);
}

TEST(MutantsTarget, DefaultSearchRanges) {
    EXPECT_EQ(target_range(Strategy::uniform_range), (std::pair<int, int>{1, 256}));
    EXPECT_EQ(target_range(Strategy::uniform_histogram), (std::pair<int, int>{1, 256}));
    EXPECT_EQ(target_range(Strategy::curvature), (std::pair<int, int>{1, 254}));
    EXPECT_THROW(target_range(Strategy::transfer_function), Error);
}

// --- mask.cpp: the fractions removed --------------------------------------------------

TEST(MutantsMask, FractionsRemovedByHand) {
    Mask m;
    m.face_active = {1, 0, 0, 0};
    m.faces_kept = 1;
    m.vertex_active = {1, 1, 0, 0, 0};
    m.vertices_kept = 2;
    EXPECT_DOUBLE_EQ(m.decimation(), 0.75);        // 3 of 4 faces gone
    EXPECT_DOUBLE_EQ(m.vertex_decimation(), 0.6);  // 3 of 5 vertices gone
    const Mask empty;
    EXPECT_EQ(empty.decimation(), 0.0);
    EXPECT_EQ(empty.vertex_decimation(), 0.0);

    Mask m2;
    m2.face_active = {1, 1, 1, 1, 0, 0};
    m2.faces_kept = 4;
    const std::vector<Mask> two{m, m2};
    EXPECT_DOUBLE_EQ(decimation(two), 0.5);  // (1 + 4) of (4 + 6) faces kept
    EXPECT_EQ(decimation(std::vector<Mask>{}), 0.0);
    EXPECT_EQ(decimation(std::vector<Mask>{empty, empty}), 0.0);  // no faces: nothing removed
}

// --- buckets.cpp ----------------------------------------------------------------------

TEST(MutantsBuckets, ANonFiniteBoundaryIsRejectedInAnyPositionAndAlone) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    for (const V& b : {V{nan}, V{inf}, V{-inf}, V{nan, 1.0}, V{-inf, 0.0}, V{0.0, inf}})
        EXPECT_THROW(check_boundaries(b), Error) << b.size();
    // The first boundary is named as the one that is not a number (not as out of order).
    try {
        check_boundaries(V{nan, 1.0}, "--boundaries");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("boundary 0 is not a finite number"), std::string::npos) << e.what();
    }
    EXPECT_NO_THROW(check_boundaries(V{-1e308, 1e308}));
}

TEST(MutantsStrategies, TheNamesAreTheDocumentedOnes) {
    // The names --strategy takes (README); a round trip alone passes with any distinct names.
    const std::pair<Strategy, const char*> names[] = {
        {Strategy::uniform_range, "uniform-range"}, {Strategy::uniform_histogram, "uniform-histogram"},
        {Strategy::curvature, "curvature"},         {Strategy::features, "features"},
        {Strategy::transfer_function, "tf"},        {Strategy::user, "user"}};
    for (const auto& [s, name] : names) {
        EXPECT_EQ(strategy_name(s), name);
        EXPECT_EQ(parse_strategy(name), s) << name;
    }
    EXPECT_THROW(parse_strategy(""), Error);
    for (Strategy s : {Strategy::uniform_range, Strategy::uniform_histogram, Strategy::curvature, Strategy::features})
        EXPECT_TRUE(strategy_takes_count(s)) << strategy_name(s);
    EXPECT_FALSE(strategy_takes_count(Strategy::transfer_function));
    EXPECT_FALSE(strategy_takes_count(Strategy::user));
}

TEST(MutantsStrategies, ASharedFeatureBoundaryCountsOnceTowardsN) {
    // As Strategies.FeaturesShareABoundaryBetweenNeighbouringSpikes: h[50] = 2, h[52] = 1,
    // c[49..53] = 2, -4, 3, -2, 1. Centre 50 places 49 and 51; centre 52's left peak is 51
    // again, which holds a boundary and gets no second one, so its right peak 53 is the third
    // boundary. (Counting 51 twice would stop at two distinct boundaries.)
    Histogram h;
    h.min = 0.0;
    h.max = 256.0;  // bin i is [i, i + 1), its centre i + 0.5
    h.smoothed[50] = 2.0;
    h.smoothed[52] = 1.0;
    EXPECT_EQ(feature_boundaries(h, 3), (V{49.5, 51.5, 53.5}));
    EXPECT_EQ(feature_boundaries(h, 2), (V{49.5, 51.5}));
}

TEST(MutantsStrategies, AnEmptyHistogramHasNoUniformHistogramBoundaries) {
    // No mass at all (a hand-made histogram; make_histogram always counts something): there
    // is no fraction of the mass to split at, so no boundary, whatever N.
    Histogram h;
    h.min = 0.0;
    h.max = 256.0;
    EXPECT_EQ(uniform_histogram_boundaries(h, 4), V{});
    EXPECT_EQ(uniform_histogram_boundaries(h, 1), V{});
}

// --- mask.cpp: importance regions -----------------------------------------------------

TEST(MutantsRegions, FlatBoxesAndPointSpheresAreRegions) {
    // "must not exceed": equal corners in one axis make a flat box, which is allowed.
    for (const char* text : {"box:1,0,0,1,1,1", "box:0,2,0,1,2,1", "box:0,0,3,1,1,3"}) {
        ImportanceRegion r;
        ASSERT_NO_THROW(r = parse_region(text)) << text;
        EXPECT_EQ(r.kind, ImportanceRegion::Kind::box);
    }
    const auto flat = parse_region("box:1,0,0,1,1,1");
    EXPECT_TRUE(flat.contains({1.0, 0.5, 0.5}));
    EXPECT_FALSE(flat.contains({1.0 + 1e-12, 0.5, 0.5}));
    const auto point = parse_region("sphere:1,2,3,0");
    EXPECT_EQ(point.radius, 0.0);
    EXPECT_TRUE(point.contains({1, 2, 3}));
    EXPECT_FALSE(point.contains({1, 2, 3.001}));
}

TEST(MutantsMask, ImplicitNeighboursOnlyForCurvilinearBlocks) {
    // The same hexahedra with the block's dims written on an unstructured grid: its vertex
    // numbering is not promised to be the block's, so it uses its own neighbour lists.
    EXPECT_TRUE(uses_implicit_neighbours(test::curvilinear_block({4, 3, 5})));
    Grid g = test::hex_block({4, 3, 5});
    g.dims = {4, 3, 5};
    EXPECT_FALSE(uses_implicit_neighbours(g));
}

// --- local.cpp ------------------------------------------------------------------------

TEST(MutantsLocal, RemoveEitherCountsWhatItKeeps) {
    // 27 vertices; a removes vertex 13 (the centre), b removes 0 and 1: together 24 stay.
    const Grid g = test::tet_block({3, 3, 3});
    Mask a, b;
    a.vertex_active.assign(27, 1);
    a.vertex_active[13] = 0;
    a.vertices_kept = 26;
    b.vertex_active.assign(27, 1);
    b.vertex_active[0] = b.vertex_active[1] = 0;
    b.vertices_kept = 25;
    const Mask u = remove_either(g.topology, a, b);
    EXPECT_EQ(u.vertices_kept, 24u);
    for (Index v = 0; v < 27; ++v) EXPECT_EQ(u.vertex_active[v], v == 0 || v == 1 || v == 13 ? 0 : 1) << v;
    // Faces: the ones with none of 0, 1, 13 among their vertices, counted from the face list.
    std::size_t faces_kept = 0;
    const RaggedArray& fv = g.topology.face_vertex_array();
    for (std::size_t f = 0; f < g.topology.n_faces(); ++f) {
        bool keep = true;
        for (Index v : fv[f]) keep = keep && v != 0 && v != 1 && v != 13;
        faces_kept += keep;
        EXPECT_EQ(u.face_active[f], keep ? 1 : 0) << f;
    }
    EXPECT_EQ(u.faces_kept, faces_kept);
}

TEST(MutantsLocal, AResidualAtANeighbourKeepsTheVertex) {
    // 5 x 5 x 5 block, f = 0 but 1 at s = (3, 2, 2) (range 1, tolerance 0.5). An inside
    // vertex w next to s fits its 26 neighbours (symmetric: sum d = 0, sum dx^2 = 18, no
    // cross terms) with a = 1/26 and g = d_s / 18, predicting at most 1/26 + 3/18 = 0.21 at
    // s: the residual there, >= 0.79, keeps w, though w's own residual is only 1/26. s keeps
    // itself (its neighbours fit 0, it is 1). Kept: the 98 exterior vertices and the inside
    // ones with i in 2..3, j and k in 1..3 (s and its inside neighbours): 98 + 18 = 116.
    const Grid g = test::hex_block({5, 5, 5});
    V f(125, 0.0);
    const Index s = 3 + 5 * (2 + 5 * 2);
    f[s] = 1.0;
    LocalOptions o;
    o.tolerance = 0.5;
    const Mask m = decimate_local(g.topology, g.positions, f, o);
    EXPECT_EQ(m.vertices_kept, 116u);
    for (Index k = 1; k <= 3; ++k)
        for (Index j = 1; j <= 3; ++j)
            for (Index i = 1; i <= 3; ++i)
                EXPECT_EQ(m.vertex_active[i + 5 * (j + 5 * k)], i >= 2 ? 1 : 0) << i << " " << j << " " << k;
}

}  // namespace
}  // namespace polyvol
