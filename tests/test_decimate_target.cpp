// SPDX-License-Identifier: MIT
// Target rate: the bucket count whose decimation comes closest to a wanted one.
#include <algorithm>
#include <cmath>
#include <functional>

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

TEST(Target, VariantsSearchedTogetherFindWhatEachFindsAlone) {
    // Three rates of N, one dipping between rungs (found only by its own refinement), one
    // flat (ties to the smallest N), one monotone: each variant's result and evaluation count
    // is the one-variant search's, and a boundary set is evaluated once for all three.
    auto dip = [](double n) { return n == 37 ? 0.05 : 0.1 + std::abs(n - 38) / 100.0; };
    auto flat = [](double) { return 0.3; };
    auto falling = [](double n) { return 1.0 - n / 100.0; };
    int calls = 0, batches = 0;
    const auto all = find_targets(0.0, 2, 256, 3, tag, [&](std::span<const V> sets) {
        ++batches;
        std::vector<V> out;
        for (const V& b : sets) {
            ++calls;
            out.push_back(V{dip(b[0]), flat(b[0]), falling(b[0])});
        }
        return out;
    });
    ASSERT_EQ(all.size(), 3u);
    const std::function<double(double)> rates[3] = {dip, flat, falling};
    int distinct = 0;
    for (int v = 0; v < 3; ++v) {
        const auto alone = find_target(0.0, 2, 256, tag, [&](std::span<const double> b) { return rates[v](b[0]); });
        EXPECT_EQ(all[v].n, alone.n) << v;
        EXPECT_EQ(all[v].reached, alone.reached) << v;
        EXPECT_EQ(all[v].boundaries, alone.boundaries) << v;
        EXPECT_EQ(all[v].evaluations, alone.evaluations) << v;
        distinct = std::max(distinct, alone.evaluations);
    }
    EXPECT_EQ(all[0].n, 37);
    EXPECT_EQ(all[1].n, 2);
    EXPECT_EQ(all[2].n, 100);
    // The ladder from 2 to 256 has 21 rungs (2 3 4 5 7 9 12 15 19 24 30 38 48 60 75 94 118
    // 148 185 232 256); the dip's refinement adds 31..47 but 38 (16), the flat rate's none (2
    // is the first rung, 3 the next), the falling rate's 76..117 but 94 (41): 78 sets.
    EXPECT_EQ(calls, 78);
    EXPECT_EQ(batches, 2);  // the rungs, then the refinements
    EXPECT_LT(calls, all[0].evaluations + all[1].evaluations + all[2].evaluations);
    auto each = [](V r) { return [r](std::span<const V> sets) { return std::vector<V>(sets.size(), r); }; };
    EXPECT_THROW(find_targets(0.5, 1, 10, 0, tag, each(V{})), Error);
    EXPECT_THROW(find_targets(0.5, 1, 10, 2, tag, each(V{0.5})), Error);
    EXPECT_THROW(find_targets(0.5, 1, 10, 1, tag, [](std::span<const V>) { return std::vector<V>{}; }), Error);
}

void face_rule_of_eight_masks_counts_as_each_alone(const Grid& g);

TEST(Target, TheFaceRuleOfEightMasksInOnePassCountsAsEachAlone) {
    // Triangles only, quadrilaterals only, and both (the three paths of the face pass).
    for (const Grid& g : {test::tet_block({6, 5, 4}), test::hex_block({6, 5, 4}), test::mixed_block()})
        face_rule_of_eight_masks_counts_as_each_alone(g);
}

void face_rule_of_eight_masks_counts_as_each_alone(const Grid& g) {
    SCOPED_TRACE(g.name);
    const std::size_t nv = g.n_vertices();
    std::vector<std::uint8_t> bits(nv);
    std::vector<Mask> masks(8);
    for (std::size_t v = 0; v < nv; ++v) bits[v] = static_cast<std::uint8_t>((v * 2654435761u) >> 7);
    for (int j = 0; j < 8; ++j) {
        masks[j].vertex_active.resize(nv);
        for (std::size_t v = 0; v < nv; ++v) masks[j].vertex_active[v] = bits[v] >> j & 1;
        apply_face_rule(g.topology, masks[j]);
    }
    const auto counts = faces_kept_by_bits(g.topology, bits);
    for (int j = 0; j < 8; ++j) EXPECT_EQ(counts[j], masks[j].faces_kept) << j;
    EXPECT_GT(masks[0].faces_kept, 0u);
    EXPECT_LT(masks[0].faces_kept, g.topology.n_faces());
    bits.pop_back();
    EXPECT_THROW(faces_kept_by_bits(g.topology, bits), Error);
}

TEST(Target, BucketOfCountsTheBoundariesAtOrBelowTheValue) {
    // The select-based search against std::upper_bound, for 0 to 9 boundaries and values on,
    // between and beyond them.
    for (std::size_t n = 0; n < 10; ++n) {
        V b;
        for (std::size_t i = 0; i < n; ++i) b.push_back(double(2 * i));
        for (double x = -1.5; x <= double(2 * n) + 1.0; x += 0.5)
            EXPECT_EQ(bucket_of(x, b), static_cast<Bucket>(std::upper_bound(b.begin(), b.end(), x) - b.begin()))
                << n << " " << x;
    }
    EXPECT_EQ(bucket_of(std::nan(""), V{1.0}), nonfinite_bucket);
}

}  // namespace
}  // namespace polyvol
