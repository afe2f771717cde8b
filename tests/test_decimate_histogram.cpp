// SPDX-License-Identifier: MIT
// Histograms: 256 equal-width bins over the range, Gaussian smoothing (sigma 2.82 bins).
#include <cmath>
#include <limits>
#include <numeric>

#include <gtest/gtest.h>

#include "test_decimate_grids.hpp"

namespace polyvol {
namespace {

// The kernel the way the header states it: g(k) = exp(-k^2 / (2 * 2.82^2)), |k| <= 12.
double g(int k) { return std::exp(-double(k * k) / (2.0 * 2.82 * 2.82)); }

TEST(Histogram, BinsAreEqualWidthOverTheRangeWithTheMaximumInTheLastBin) {
    // Values 0, 1, ..., 256: range [0, 256], width 1, value i in bin i, and 255, 256 in bin 255.
    std::vector<double> v(257);
    std::iota(v.begin(), v.end(), 0.0);
    const Histogram h = make_histogram(v);
    EXPECT_EQ(h.min, 0.0);
    EXPECT_EQ(h.max, 256.0);
    EXPECT_EQ(h.count, 257u);
    EXPECT_EQ(h.bin_width(), 1.0);
    for (int i = 0; i < 255; ++i) EXPECT_EQ(h.raw[i], 1.0) << i;
    EXPECT_EQ(h.raw[255], 2.0);
    EXPECT_EQ(h.bin_of(0.999), 0);
    EXPECT_EQ(h.bin_of(1.0), 1);
    EXPECT_EQ(h.bin_of(-5.0), 0);
    EXPECT_EQ(h.bin_of(1e9), 255);
    EXPECT_DOUBLE_EQ(h.bin_centre(10), 10.5);
}

TEST(Histogram, SkipsNonFiniteValuesAndRejectsAFieldWithoutFiniteValues) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    const std::vector<double> v{2.0, nan, 4.0, inf, 3.0};
    const Histogram h = make_histogram(v);
    EXPECT_EQ(h.count, 3u);
    EXPECT_EQ(h.min, 2.0);
    EXPECT_EQ(h.max, 4.0);
    EXPECT_EQ(h.raw[0], 1.0);    // 2.0
    EXPECT_EQ(h.raw[128], 1.0);  // 3.0: (3 - 2) / 2 * 256 = 128
    EXPECT_EQ(h.raw[255], 1.0);  // 4.0
    const std::vector<double> none{nan, inf};
    EXPECT_THROW(make_histogram(none), Error);
    EXPECT_THROW(make_histogram(std::vector<double>{}), Error);
}

TEST(Histogram, ConstantFieldPutsEverythingInBinZero) {
    const std::vector<double> v(10, 7.0);
    const Histogram h = make_histogram(v);
    EXPECT_EQ(h.raw[0], 10.0);
    EXPECT_EQ(h.min, 7.0);
    EXPECT_EQ(h.max, 7.0);
}

TEST(Histogram, SmoothingAnInteriorSpikeIsTheNormalisedGaussian) {
    std::array<double, 256> raw{};
    raw[128] = 1000.0;
    const auto s = smooth_histogram(raw);
    double z = 0.0;
    for (int k = -12; k <= 12; ++k) z += g(k);
    for (int k = -12; k <= 12; ++k) EXPECT_NEAR(s[128 + k], 1000.0 * g(k) / z, 1e-9) << k;
    EXPECT_EQ(s[128 + 13], 0.0);
    EXPECT_EQ(s[128 - 13], 0.0);
    EXPECT_NEAR(std::accumulate(s.begin(), s.end(), 0.0), 1000.0, 1e-9);
    // sigma 2.82: one bin away the weight is exp(-1 / 15.9048) of the centre's
    EXPECT_NEAR(s[129] / s[128], std::exp(-1.0 / 15.9048), 1e-9);
}

TEST(Histogram, SmoothingAtTheEndsAveragesOnlyBinsThatExist) {
    std::array<double, 256> raw{};
    raw[0] = 100.0;
    const auto s = smooth_histogram(raw);
    double z0 = 0.0, z5 = 0.0;
    for (int i = 0; i <= 12; ++i) z0 += g(i);           // bins 0..12 around bin 0
    for (int i = 0; i <= 17; ++i) z5 += g(std::abs(5 - i));  // bins 0..17 around bin 5
    EXPECT_NEAR(s[0], 100.0 / z0, 1e-12);
    EXPECT_NEAR(s[5], 100.0 * g(5) / z5, 1e-12);
    std::array<double, 256> flat;
    flat.fill(3.0);
    for (double x : smooth_histogram(flat)) EXPECT_NEAR(x, 3.0, 1e-12);
}

TEST(Histogram, GridAndSceneHistogramsShareOneRange) {
    Grid a = test::curvilinear_block({2, 2, 2});
    Grid b = test::curvilinear_block({2, 2, 2});
    a.vertex_properties.add<double>("density", std::vector<double>(8, 1.0));
    b.vertex_properties.add<double>("density", {3, 3, 3, 3, 3, 3, 3, 5});
    Scene scene;
    scene.add(std::move(a));
    scene.add(std::move(b));
    const Histogram h = make_histogram(scene, "density");
    EXPECT_EQ(h.min, 1.0);
    EXPECT_EQ(h.max, 5.0);
    EXPECT_EQ(h.count, 16u);
    EXPECT_EQ(h.raw[0], 8.0);
    EXPECT_EQ(h.raw[128], 7.0);
    EXPECT_EQ(h.raw[255], 1.0);
    const Histogram one = make_histogram(scene.grids()[1], "density");
    EXPECT_EQ(one.min, 3.0);
    EXPECT_EQ(one.raw[0], 7.0);
}

TEST(Histogram, VectorFieldsAreTheirMagnitudeAndMissingFieldsNameWhatThereIs) {
    Grid grid = test::curvilinear_block({2, 2, 2});
    grid.vertex_properties.add<glm::dvec3>("momentum", std::vector<glm::dvec3>(8, glm::dvec3(3, 4, 0)));
    grid.vertex_properties.add<double>("density", std::vector<double>(8, 1.0));
    const auto m = field_values(grid, "momentum");
    EXPECT_EQ(m, std::vector<double>(8, 5.0));
    try {
        (void)field_values(grid, "pressure");
        FAIL() << "no error for a missing field";
    } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("'pressure'"), std::string::npos) << what;
        EXPECT_NE(what.find("density, momentum"), std::string::npos) << what;
    }
}

}  // namespace
}  // namespace polyvol
