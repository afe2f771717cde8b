// SPDX-License-Identifier: MIT
// Target rate: the bucket count whose decimation comes closest to a wanted one.
#include <cmath>

#include <gtest/gtest.h>

#include "test_decimate_grids.hpp"

namespace polyvol {
namespace {

using V = std::vector<double>;

// Boundaries whose only content is N, so evaluate() can be any function of N.
V tag(int n) { return V{double(n)}; }

TEST(Target, FindsTheExactNOfAMonotoneRate) {
    // decimation(N) = 1 - N / 100: N = 63 gives 0.37 exactly
    const auto r = find_target(0.37, 1, 100, tag, [](std::span<const double> b) { return 1.0 - b[0] / 100.0; });
    EXPECT_EQ(r.n, 63);
    EXPECT_NEAR(r.reached, 0.37, 1e-12);
    EXPECT_EQ(r.boundaries, V{63.0});
}

TEST(Target, TiesGoToTheSmallerN) {
    // 0.25 for N <= 10, 0.75 above: 0.5 is as far from both; the smaller N wins.
    const auto r = find_target(0.5, 2, 50, tag, [](std::span<const double> b) { return b[0] <= 10 ? 0.25 : 0.75; });
    EXPECT_EQ(r.n, 2);
    EXPECT_DOUBLE_EQ(r.reached, 0.25);
}

TEST(Target, DoesNotAssumeMonotoneRates) {
    // From 2 the ladder is 2, 3, 4, 5, 7, 9, 12, 15, 19, 24, 30, 38, 48, ... The rate falls
    // towards 38 (0.1) and rises after it, but dips to 0.05 at N = 37, between rungs: the
    // refinement between the best rung's neighbours (31..47) finds it.
    auto rate = [](std::span<const double> b) { return b[0] == 37 ? 0.05 : 0.1 + std::abs(b[0] - 38) / 100.0; };
    const auto r = find_target(0.0, 2, 256, tag, rate);
    EXPECT_EQ(r.n, 37);
    EXPECT_DOUBLE_EQ(r.reached, 0.05);
}

TEST(Target, EqualBoundariesAreEvaluatedOnce) {
    int calls = 0;
    const auto r = find_target(0.5, 1, 64, [](int) { return V{1.0}; }, [&](std::span<const double>) {
        ++calls;
        return 0.3;
    });
    EXPECT_EQ(calls, 1);
    EXPECT_EQ(r.evaluations, 1);
    EXPECT_EQ(r.n, 1);
}

TEST(Target, RejectsTargetsOutsideZeroToOneAndEmptyRanges) {
    auto rate = [](std::span<const double>) { return 0.5; };
    EXPECT_THROW(find_target(-0.1, 1, 10, tag, rate), Error);
    EXPECT_THROW(find_target(1.5, 1, 10, tag, rate), Error);
    EXPECT_THROW(find_target(std::nan(""), 1, 10, tag, rate), Error);
    EXPECT_THROW(find_target(0.5, 0, 10, tag, rate), Error);
    EXPECT_THROW(find_target(0.5, 10, 9, tag, rate), Error);
    EXPECT_THROW(target_range(Strategy::user), Error);
    EXPECT_EQ(target_range(Strategy::features), (std::pair<int, int>{1, 254}));
}

TEST(Target, OnAGridTheResultIsTheBestOfEveryBucketCountTried) {
    Grid g = test::curvilinear_block({20, 16, 12});
    const V values = test::field_of(g, [](const glm::dvec3& p) { return std::sin(p.x * 0.4) * std::cos(p.y * 0.3) + 0.1 * p.z; });
    const Histogram h = make_histogram(values);
    DecimateOptions o;
    o.block_dims = g.dims;
    auto rate = [&](std::span<const double> b) { return decimate(g.topology, values, b, o).decimation(); };
    for (Strategy s : {Strategy::uniform_range, Strategy::uniform_histogram, Strategy::curvature, Strategy::features}) {
        const auto [lo, hi] = target_range(s);
        const auto r = find_target(0.4, lo, hi, [&](int n) { return strategy_boundaries(s, h, n); }, rate);
        EXPECT_DOUBLE_EQ(r.reached, rate(r.boundaries)) << strategy_name(s);
        EXPECT_EQ(r.boundaries, strategy_boundaries(s, h, r.n)) << strategy_name(s);
        // Brute force over every N: on this smooth field the search finds the best one.
        double best = 2.0;
        for (int n = lo; n <= hi; ++n) best = std::min(best, std::abs(rate(strategy_boundaries(s, h, n)) - 0.4));
        EXPECT_DOUBLE_EQ(std::abs(r.reached - 0.4), best) << strategy_name(s);
    }
}

TEST(Target, AllTheWayTriesOneBucket) {
    // One bucket removes every vertex that is not exterior: the most the rule removes, so a
    // target of 1 ends there (issue 19: the search began at two buckets).
    Grid g = test::curvilinear_block({10, 9, 8});
    const V values = test::field_of(g, [](const glm::dvec3& p) { return p.x + 0.5 * p.y * p.y; });
    const Histogram h = make_histogram(values);
    DecimateOptions o;
    o.block_dims = g.dims;
    auto rate = [&](std::span<const double> b) { return decimate(g.topology, values, b, o).decimation(); };
    for (Strategy s : {Strategy::uniform_range, Strategy::uniform_histogram}) {
        const auto [lo, hi] = target_range(s);
        const auto r = find_target(1.0, lo, hi, [&](int n) { return strategy_boundaries(s, h, n); }, rate);
        EXPECT_EQ(r.n, 1) << strategy_name(s);
        EXPECT_TRUE(r.boundaries.empty());
        EXPECT_DOUBLE_EQ(r.reached, rate({}));
        EXPECT_GT(r.reached, rate(strategy_boundaries(s, h, 2)));
    }
}

}  // namespace
}  // namespace polyvol
