// SPDX-License-Identifier: MIT
// Issue #7, decimation: bucket strategies and the rule on constant fields, huge ranges
// (1e30, and +-1e308 whose width overflows a double), denormals, NaN and infinities, and a
// single spike. Expected outcomes are exact: boundary values, bucket numbers, histogram
// bins, and the counts of kept vertices and faces (by hand, or by the brute-force rule of
// test_decimate_grids.hpp).
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "error_of.hpp"
#include "test_decimate_grids.hpp"

namespace polyvol {
namespace {

using test::Counts;
using test::counts;
using V = std::vector<double>;

constexpr double nan_value = std::numeric_limits<double>::quiet_NaN();
constexpr double inf_value = std::numeric_limits<double>::infinity();
constexpr double dbl_max = std::numeric_limits<double>::max();
constexpr double denorm_min = std::numeric_limits<double>::denorm_min();

Mask run(const Grid& g, const V& values, const V& boundaries) {
    DecimateOptions o;
    if (g.kind == GridKind::curvilinear) o.block_dims = g.dims;
    return decimate(g.topology, values, boundaries, o);
}

V field(const Grid& g, const std::function<double(const glm::dvec3&)>& f) { return test::field_of(g, f); }

// 7 x 7 x 7 points: 343 vertices, 125 inside, 218 exterior; 3 * 7 * 6 * 6 = 756 quads,
// 6 * 36 = 216 on the boundary, and with 7 >= 3 no inside quad has four exterior corners.
constexpr Index n7 = 7;
constexpr Index centre = 3 + 7 * (3 + 7 * 3);  // (3, 3, 3)
const Counts boundary_only{218, 756, 216};
// A value of its own at the centre keeps the centre's 3 x 3 x 3 cube [2, 4]^3 (27 vertices):
// 218 + 27; the quads inside that cube (3 planes x 4 quads x 3 axes = 36) join the 216.
const Counts centre_cube{245, 756, 252};

}  // namespace

// --- constant field: zero range ------------------------------------------------------------

TEST(StressDecimateConstant, EveryStrategyGivesOneBoundaryAtTheValue) {
    // min = max = 2: every bin's width is 0, so every boundary any strategy places is 2
    // itself, merged into one; bucket_of(2) = 1 for every vertex.
    const V values(343, 2.0);
    const Histogram h = make_histogram(values);
    EXPECT_EQ(h.min, 2.0);
    EXPECT_EQ(h.max, 2.0);
    EXPECT_EQ(h.count, 343u);
    EXPECT_EQ(h.raw[0], 343.0);
    EXPECT_EQ(h.bin_width(), 0.0);
    // Features finds none: the smoothed histogram is one convex bump at the end bin (the
    // end-normalised Gaussian has no concave top there), so there is no curvature peak of
    // the opposite sign on either side. No boundary or one: every vertex in one bucket.
    for (Strategy s : {Strategy::uniform_range, Strategy::uniform_histogram, Strategy::curvature, Strategy::features})
        for (int n : {1, 4, 254}) {
            const V b = strategy_boundaries(s, h, n);
            if (s == Strategy::features) {
                EXPECT_EQ(b, V{}) << n;
            } else if (s == Strategy::curvature) {
                EXPECT_EQ(b, V{2.0}) << n;
            } else {
                EXPECT_EQ(b, n == 1 ? V{} : V{2.0}) << strategy_name(s) << " " << n;
            }
        }
    EXPECT_EQ(bucket_of(2.0, V{2.0}), 1u);
}

TEST(StressDecimateConstant, RuleKeepsTheExteriorOnlyOnEveryGridKind) {
    const Grid block = test::curvilinear_block({n7, n7, n7});
    const Grid hexes = test::hex_block({n7, n7, n7});
    const Grid tets = test::tet_block({n7, n7, n7});
    for (const V& b : {V{}, V{2.0}, V{1.0, 3.0}}) {
        EXPECT_EQ(counts(run(block, V(343, 2.0), b)), boundary_only);
        EXPECT_EQ(counts(run(hexes, V(343, 2.0), b)), boundary_only);
        const Mask m = run(tets, V(343, 2.0), b);
        EXPECT_EQ(counts(m), test::reference_decimate(tets, V(343, 2.0), b));
        EXPECT_EQ(m.vertices_kept, 218u);
        // The 432 boundary triangles and the 116 inside ones whose corners are all exterior
        // (diagonal triangles of the cells along the block's edges and corners).
        std::size_t all_exterior = 0;
        for (Index f = 0; f < tets.topology.n_faces(); ++f) {
            bool e = true;
            for (Index v : tets.topology.face_vertices(FaceHandle(f))) e = e && tets.topology.is_exterior(VertexHandle(v));
            all_exterior += e;
        }
        EXPECT_EQ(tets.topology.n_boundary_faces(), 432u);
        EXPECT_EQ(all_exterior, 548u);
        EXPECT_EQ(m.faces_kept, 548u);
    }
}

TEST(StressDecimateConstant, LocalMethodRemovesEveryInsideVertex) {
    // A constant field is exactly linear: every residual is zero (up to rounding), so the
    // local method removes all 125 inside vertices even at tolerance 0.
    const Grid hexes = test::hex_block({n7, n7, n7});
    for (double tol : {0.0, 0.01}) {
        LocalOptions o;
        o.tolerance = tol;
        const Mask m = decimate_local(hexes.topology, hexes.positions, V(343, 2.0), o);
        EXPECT_EQ(counts(m), boundary_only) << tol;
    }
    // Also at 1e30 and at 1e-310 (a denormal constant).
    for (double c : {1e30, 1e-310}) {
        const Mask m = decimate_local(hexes.topology, hexes.positions, V(343, c), {});
        EXPECT_EQ(counts(m), boundary_only) << c;
    }
}

// --- huge ranges -------------------------------------------------------------------------------

TEST(StressDecimateHugeRange, ScaledFieldGivesTheSameBoundariesAndMask) {
    // x + 0.5 over x = 0..6, times 1e30: uniform-range boundaries at k 1e30 (no value on one)
    // and the mask of the unscaled field, vertex for vertex.
    const Grid block = test::curvilinear_block({n7, n7, n7});
    const V unit = field(block, [](const glm::dvec3& p) { return p.x + 0.5; });
    V huge = unit;
    for (double& v : huge) v *= 1e30;
    const Histogram hu = make_histogram(unit), hh = make_histogram(huge);
    EXPECT_EQ(hh.min, 0.5e30);
    EXPECT_EQ(hh.max, 6.5e30);
    EXPECT_EQ(hu.raw, hh.raw);
    const V bu = uniform_range_boundaries(hu.min, hu.max, 6);
    const V bh = uniform_range_boundaries(hh.min, hh.max, 6);
    ASSERT_EQ(bh.size(), 5u);
    for (int k = 0; k < 5; ++k) EXPECT_DOUBLE_EQ(bh[k], (k + 1.5) * 1e30);
    const Mask mu = run(block, unit, bu), mh = run(block, huge, bh);
    EXPECT_EQ(mu.vertex_active, mh.vertex_active);
    EXPECT_EQ(mu.face_active, mh.face_active);
    // Every x-layer is its own bucket: the inside vertices all have neighbours across.
    EXPECT_EQ(mh.vertices_kept, 343u);
}

TEST(StressDecimateHugeRange, RangeWiderThanTheLargestDouble) {
    // -1e308 .. 1e308: max - min overflows to infinity. Expected: finite boundaries and bins
    // all the same (computed on halves): uniform range in 4 at -5e307, 0, 5e307; the three
    // values in bins 0, 128 and 255; no error.
    const V values{-1e308, 0.0, 1e308};
    const V b = uniform_range_boundaries(-1e308, 1e308, 4);
    ASSERT_EQ(b.size(), 3u);
    EXPECT_DOUBLE_EQ(b[0], -5e307);
    EXPECT_EQ(b[1], 0.0);
    EXPECT_DOUBLE_EQ(b[2], 5e307);
    const Histogram h = make_histogram(values);
    EXPECT_DOUBLE_EQ(h.bin_width(), 1e308 / 128.0);
    EXPECT_TRUE(std::isfinite(h.bin_width()));
    EXPECT_EQ(h.raw[0], 1.0);
    EXPECT_EQ(h.raw[128], 1.0);
    EXPECT_EQ(h.raw[255], 1.0);
    EXPECT_DOUBLE_EQ(h.bin_centre(255), 1e308 - 0.5 * h.bin_width());
    for (Strategy s : {Strategy::uniform_histogram, Strategy::curvature, Strategy::features}) {
        const V sb = strategy_boundaries(s, h, 4);
        EXPECT_NO_THROW(check_boundaries(sb)) << strategy_name(s);
        for (double x : sb) EXPECT_TRUE(x > -1e308 && x < 1e308) << strategy_name(s);
    }
    EXPECT_EQ(bucket_of(values, b), (std::vector<Bucket>{0, 2, 3}));
}

TEST(StressDecimateHugeRange, BucketsAtTheEndsOfTheDoubles) {
    const V b{-1e30, 1e30};
    EXPECT_EQ(bucket_of(-dbl_max, b), 0u);
    EXPECT_EQ(bucket_of(std::nextafter(-1e30, -inf_value), b), 0u);
    EXPECT_EQ(bucket_of(-1e30, b), 1u);  // on a boundary: the bucket above
    EXPECT_EQ(bucket_of(std::nextafter(1e30, 0.0), b), 1u);
    EXPECT_EQ(bucket_of(1e30, b), 2u);
    EXPECT_EQ(bucket_of(dbl_max, b), 2u);
    EXPECT_EQ(bucket_of(-inf_value, b), nonfinite_bucket);
}

// --- denormals -----------------------------------------------------------------------------------

TEST(StressDecimateDenormal, DenormalRampHasTheBinsOfTheUnitRamp) {
    // x 1e-312 is exact in the denormal range, so the bins are those of x itself.
    const Grid block = test::curvilinear_block({n7, n7, n7});
    const V unit = field(block, [](const glm::dvec3& p) { return p.x; });
    V tiny = unit;
    for (double& v : tiny) v *= 1e-312;
    ASSERT_LT(tiny[1], std::numeric_limits<double>::min());  // denormal indeed
    const Histogram hu = make_histogram(unit), ht = make_histogram(tiny);
    EXPECT_EQ(hu.raw, ht.raw);
    EXPECT_EQ(ht.raw[0], 49.0);
    EXPECT_EQ(ht.raw[42], 49.0);   // 1/6 of 256 = 42.7
    EXPECT_EQ(ht.raw[128], 49.0);  // 3/6
    EXPECT_EQ(ht.raw[255], 49.0);  // the maximum, in the last bin
    const Mask mu = run(block, unit, V{2.5}), mt = run(block, tiny, V{2.5e-312});
    EXPECT_EQ(mu.vertex_active, mt.vertex_active);
    EXPECT_EQ(mu.face_active, mt.face_active);
}

TEST(StressDecimateDenormal, SmallestDenormalsAsBoundariesAndValues) {
    // A step between 0 and the smallest denormal (4.9e-324) is a step like any other.
    const Grid block = test::curvilinear_block({n7, n7, n7});
    const V step = field(block, [](const glm::dvec3& p) { return p.x >= 3.0 ? denorm_min : 0.0; });
    const V unit = field(block, [](const glm::dvec3& p) { return p.x >= 3.0 ? 1.0 : 0.0; });
    EXPECT_EQ(bucket_of(0.0, V{denorm_min}), 0u);
    EXPECT_EQ(bucket_of(denorm_min, V{denorm_min}), 1u);
    EXPECT_EQ(bucket_of(-denorm_min, V{0.0}), 0u);
    EXPECT_EQ(run(block, step, V{denorm_min}).vertex_active, run(block, unit, V{0.5}).vertex_active);
    // Uniform range over [0, 4 denorm_min] in 4: 1, 2 and 3 denorm_min exactly.
    EXPECT_EQ(uniform_range_boundaries(0.0, 4 * denorm_min, 4), (V{denorm_min, 2 * denorm_min, 3 * denorm_min}));
    // ... and in 8, half-steps round to the nearest (even) denormal and merge: strictly
    // increasing, finite, within the range.
    const V b8 = uniform_range_boundaries(0.0, 4 * denorm_min, 8);
    EXPECT_NO_THROW(check_boundaries(b8));
    EXPECT_LE(b8.size(), 7u);
    for (double x : b8) EXPECT_TRUE(x >= 0.0 && x <= 4 * denorm_min);
}

// --- NaN and infinities: documented in buckets.hpp and the README -------------------------------
// A non-finite value is missing data: the histogram skips it, bucket_of gives it
// nonfinite_bucket, and the rule keeps it and its neighbours (their bucket differs), so the
// faces around the hole stay and the renderer (which makes the spans on them transparent)
// draws the same hole decimated or not.

TEST(StressDecimateNonFinite, CentreValueKeepsItsCubeOnEveryPath) {
    for (double bad : {nan_value, inf_value, -inf_value}) {
        V values(343, 2.0);
        values[centre] = bad;
        const Histogram h = make_histogram(values);
        EXPECT_EQ(h.count, 342u);
        EXPECT_EQ(h.min, 2.0);
        EXPECT_EQ(h.max, 2.0);
        EXPECT_EQ(bucket_of(values, V{0.5})[centre], nonfinite_bucket);
        const Grid block = test::curvilinear_block({n7, n7, n7});
        const Grid hexes = test::hex_block({n7, n7, n7});
        EXPECT_EQ(counts(run(block, values, V{0.5})), centre_cube) << bad;
        EXPECT_EQ(counts(run(hexes, values, V{0.5})), centre_cube) << bad;
        EXPECT_EQ(counts(run(hexes, values, V{})), centre_cube) << bad;  // even without boundaries
        // Tetrahedra: as if the centre had a finite value of a bucket of its own.
        const Grid tets = test::tet_block({n7, n7, n7});
        V stand_in = values;
        stand_in[centre] = -1.0;
        EXPECT_EQ(counts(run(tets, values, V{0.5})), test::reference_decimate(tets, stand_in, V{0.5})) << bad;
        // The local method keeps the centre and every vertex whose neighbourhood holds it.
        LocalOptions o;
        o.tolerance = 0.5;
        EXPECT_EQ(counts(decimate_local(hexes.topology, hexes.positions, values, o)), centre_cube) << bad;
    }
}

TEST(StressDecimateNonFinite, NoFiniteValueIsAnErrorNamingTheGridAndField) {
    Grid g = test::curvilinear_block({3, 3, 3});
    g.vertex_properties.add("density", V(27, nan_value));
    EXPECT_EQ(error_of([&] { (void)make_histogram(g, "density"); }),
              "grid 'block': field 'density' has no finite value");
    Scene scene;
    scene.add(g);
    EXPECT_EQ(error_of([&] { (void)make_histogram(scene, "density"); }),
              "field 'density' has no finite value in any grid of the scene");
    EXPECT_EQ(error_of([&] { (void)uniform_range_boundaries(nan_value, 1.0, 4); }),
              "uniform by range: the range [nan, 1.000000] is not a finite interval");
}

// --- a single spike ------------------------------------------------------------------------------

TEST(StressDecimateSpike, InsideSpikeKeepsItsCube) {
    V values(343, 0.0);
    values[centre] = 1.0;
    const Grid block = test::curvilinear_block({n7, n7, n7});
    EXPECT_EQ(counts(run(block, values, V{0.5})), centre_cube);
    // Uniform range over [0, 1] in 2 buckets gives the boundary 0.5 itself.
    const Histogram h = make_histogram(values);
    EXPECT_EQ(uniform_range_boundaries(h.min, h.max, 2), V{0.5});
    EXPECT_EQ(h.raw[0], 342.0);
    EXPECT_EQ(h.raw[255], 1.0);
    // Curvature puts its two boundaries on the flank of the bump at 0 (bins 3 and 4 of the
    // smoothed histogram, where |c| is largest), so 0 and 1 fall in different buckets and
    // the spike's cube stays. Features finds no boundary at all: both bumps sit on end bins
    // and are convex throughout (see the constant case), so the spike is decimated away
    // with everything else: a documented limit of the strategy, not of the rule.
    const V curv = curvature_boundaries(h, 2);
    ASSERT_EQ(curv.size(), 2u);
    EXPECT_DOUBLE_EQ(curv[0], 3.5 / 256.0);
    EXPECT_DOUBLE_EQ(curv[1], 4.5 / 256.0);
    EXPECT_EQ(counts(run(block, values, curv)), centre_cube);
    EXPECT_EQ(feature_boundaries(h, 2), V{});
    EXPECT_EQ(counts(run(block, values, feature_boundaries(h, 2))), boundary_only);
}

TEST(StressDecimateSpike, SpikeOnTheBoundaryKeepsItsInsideNeighbours) {
    // At (0, 3, 3), exterior: the spike stays anyway, and the 9 inside vertices (1, 2..4, 2..4)
    // next to it stay. Quads kept beyond the 216: 4 in the plane x = 1 over j, k in 2..4,
    // and 6 + 6 across x = 0..1 in the planes y = 2, 3, 4 and z = 2, 3, 4: 232.
    V values(343, 0.0);
    values[0 + 7 * (3 + 7 * 3)] = 1.0;
    const Grid block = test::curvilinear_block({n7, n7, n7});
    EXPECT_EQ(counts(run(block, values, V{0.5})), (Counts{227, 756, 232}));
    const Grid hexes = test::hex_block({n7, n7, n7});
    EXPECT_EQ(counts(run(hexes, values, V{0.5})), (Counts{227, 756, 232}));
}

}  // namespace polyvol
