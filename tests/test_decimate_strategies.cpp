// SPDX-License-Identifier: MIT
// Bucket semantics and the six strategies, on small hand-made histograms.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "polyvol/decimate.hpp"

namespace polyvol {
namespace {

using V = std::vector<double>;

/// Range [0, 256] so bin i is [i, i + 1) and its centre is i + 0.5; smoothed set by hand.
Histogram hand_histogram(std::initializer_list<std::pair<int, double>> bins) {
    Histogram h;
    h.min = 0.0;
    h.max = 256.0;
    for (auto [i, x] : bins) h.smoothed[i] = x;
    return h;
}

TEST(Buckets, BucketIsTheNumberOfBoundariesAtOrBelowTheValue) {
    const V b{1.0, 2.0, 3.0};
    EXPECT_EQ(bucket_of(0.5, b), 0);
    EXPECT_EQ(bucket_of(1.0, b), 1);  // on a boundary: the bucket above
    EXPECT_EQ(bucket_of(1.5, b), 1);
    EXPECT_EQ(bucket_of(2.999, b), 2);
    EXPECT_EQ(bucket_of(3.0, b), 3);
    EXPECT_EQ(bucket_of(1e300, b), 3);
    EXPECT_EQ(bucket_of(std::numeric_limits<double>::quiet_NaN(), b), nonfinite_bucket);
    EXPECT_EQ(bucket_of(std::numeric_limits<double>::infinity(), b), nonfinite_bucket);
    EXPECT_EQ(bucket_of(5.0, V{}), 0);
    const V values{0.5, 1.0, 2.5, 3.0};
    EXPECT_EQ(bucket_of(values, b), (std::vector<Bucket>{0, 1, 2, 3}));
}

TEST(Buckets, BadBoundariesAreRejectedWithTheReason) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const V values{1.0};
    EXPECT_THROW(bucket_of(values, V{2.0, 1.0}), Error);
    EXPECT_THROW(bucket_of(values, V{1.0, 1.0}), Error);
    EXPECT_THROW(bucket_of(values, V{1.0, nan}), Error);
    EXPECT_THROW(user_boundaries(V{3.0, 2.0}), Error);
    try {
        check_boundaries(V{0.0, 2.0, 1.0}, "--boundaries");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("--boundaries: boundaries must be strictly increasing"),
                  std::string::npos) << e.what();
    }
}

TEST(Strategies, UniformByRangeDividesTheRangeIntoNEqualBuckets) {
    EXPECT_EQ(uniform_range_boundaries(0.0, 10.0, 4), (V{2.5, 5.0, 7.5}));
    EXPECT_EQ(uniform_range_boundaries(-1.0, 1.0, 2), (V{0.0}));
    EXPECT_EQ(uniform_range_boundaries(0.0, 10.0, 1), V{});
    EXPECT_THROW(uniform_range_boundaries(0.0, 10.0, 0), Error);
    EXPECT_THROW(uniform_range_boundaries(0.0, 10.0, -3), Error);
}

TEST(Strategies, UniformByHistogramSplitsTheSmoothedMassEvenly) {
    // Mass 100 in bin 10 and 300 in bin 20: quarters at 100, 200, 300.
    const Histogram h = hand_histogram({{10, 100.0}, {20, 300.0}});
    // 100 is reached at the end of bin 10 (x = 11); 200 and 300 a third and two thirds into bin 20.
    const V b = uniform_histogram_boundaries(h, 4);
    ASSERT_EQ(b.size(), 3u);
    EXPECT_DOUBLE_EQ(b[0], 11.0);
    EXPECT_DOUBLE_EQ(b[1], 20.0 + 1.0 / 3.0);
    EXPECT_DOUBLE_EQ(b[2], 20.0 + 2.0 / 3.0);
    Histogram flat = hand_histogram({});
    flat.smoothed.fill(1.0);
    EXPECT_EQ(uniform_histogram_boundaries(flat, 4), (V{64.0, 128.0, 192.0}));
    EXPECT_THROW(uniform_histogram_boundaries(flat, 0), Error);
}

TEST(Strategies, CurvatureTakesTheBinsOfLargestMagnitudeLowerBinFirstOnTies) {
    // h[50] = 2: c = 2, -4, 2 at bins 49, 50, 51; h[200] = 1: c = 1, -2, 1 at 199, 200, 201.
    const Histogram h = hand_histogram({{50, 2.0}, {200, 1.0}});
    const auto c = histogram_curvature(h);
    EXPECT_EQ(c[49], 2.0);
    EXPECT_EQ(c[50], -4.0);
    EXPECT_EQ(c[200], -2.0);
    EXPECT_EQ(c[0], 0.0);
    EXPECT_EQ(curvature_boundaries(h, 1), (V{50.5}));
    EXPECT_EQ(curvature_boundaries(h, 3), (V{49.5, 50.5, 51.5}));
    // |c| = 2 at 49, 51 and 200: the lower bins win the tie
    EXPECT_EQ(curvature_boundaries(h, 4), (V{49.5, 50.5, 51.5, 200.5}));
    // only six bins have curvature
    EXPECT_EQ(curvature_boundaries(h, 100), (V{49.5, 50.5, 51.5, 199.5, 200.5, 201.5}));
    EXPECT_THROW(curvature_boundaries(h, 0), Error);
}

TEST(Strategies, FeaturesPutBoundariesAtTheOppositePeaksOnEitherSide) {
    // Spikes h[50] = 3 (c = 3, -6, 3) and h[150] = 1 (c = 1, -2, 1).
    const Histogram h = hand_histogram({{50, 3.0}, {150, 1.0}});
    // First feature: centre 50, positive peaks at 49 and 51. Second: centre 150, peaks 149, 151.
    EXPECT_EQ(feature_boundaries(h, 4), (V{49.5, 51.5, 149.5, 151.5}));
    EXPECT_EQ(feature_boundaries(h, 3), (V{49.5, 51.5, 149.5}));  // the right side is dropped
    EXPECT_EQ(feature_boundaries(h, 2), (V{49.5, 51.5}));
    EXPECT_EQ(feature_boundaries(h, 1), (V{49.5}));
    EXPECT_EQ(feature_boundaries(h, 10), (V{49.5, 51.5, 149.5, 151.5}));  // no candidate left
    EXPECT_THROW(feature_boundaries(h, -1), Error);
}

TEST(Strategies, FeaturesShareABoundaryBetweenNeighbouringSpikes) {
    // h[50] = 2, h[52] = 1: c[49..53] = 2, -4, 3, -2, 1.
    const Histogram h = hand_histogram({{50, 2.0}, {52, 1.0}});
    // Centre 50: peaks 49 and 51. Centre 52: left peak 51 already has a boundary; right 53.
    EXPECT_EQ(feature_boundaries(h, 4), (V{49.5, 51.5, 53.5}));
}

TEST(Strategies, FeaturesOnAValleyLookForNegativePeaks) {
    // A flat histogram of 4 with a dip to 1 at bin 100: c[99..101] = -3, 6, -3.
    Histogram h = hand_histogram({});
    h.smoothed.fill(4.0);
    h.smoothed[100] = 1.0;
    EXPECT_EQ(feature_boundaries(h, 2), (V{99.5, 101.5}));
}

TEST(Strategies, TransferFunctionAndUserBoundaries) {
    EXPECT_EQ(transfer_function_boundaries(V{3.0, 1.0, 2.0, 2.0}), (V{1.0, 2.0, 3.0}));
    EXPECT_THROW(transfer_function_boundaries(V{1.0, std::nan("")}), Error);
    EXPECT_EQ(user_boundaries(V{0.5, 1.5}), (V{0.5, 1.5}));
    EXPECT_THROW(user_boundaries(V{0.5, std::nan("")}), Error);
}

TEST(Strategies, ThinningKeepsTheChosenSubsetInOrder) {
    const V b{1.0, 2.0, 3.0, 4.0};
    const std::vector<int> keep{3, 0};
    EXPECT_EQ(thin_boundaries(b, keep), (V{1.0, 4.0}));
    EXPECT_THROW(thin_boundaries(b, std::vector<int>{4}), Error);
    EXPECT_THROW(thin_boundaries(b, std::vector<int>{-1}), Error);
    EXPECT_THROW(thin_boundaries(b, std::vector<int>{1, 1}), Error);
}

TEST(Strategies, NamesAndCountedStrategies) {
    for (Strategy s : {Strategy::uniform_range, Strategy::uniform_histogram, Strategy::curvature,
                       Strategy::features, Strategy::transfer_function, Strategy::user})
        EXPECT_EQ(parse_strategy(strategy_name(s)), s);
    EXPECT_THROW(parse_strategy("histogram"), Error);
    const Histogram h = hand_histogram({{50, 2.0}});
    EXPECT_EQ(strategy_boundaries(Strategy::curvature, h, 1), (V{50.5}));
    EXPECT_EQ(strategy_boundaries(Strategy::uniform_range, h, 2), (V{128.0}));
    EXPECT_THROW(strategy_boundaries(Strategy::transfer_function, h, 4), Error);
    EXPECT_THROW(strategy_boundaries(Strategy::features, h, 0), Error);
}

}  // namespace
}  // namespace polyvol
