// SPDX-License-Identifier: MIT
// Transfer functions: polyvol's JSON, ParaView's colour map JSON, evaluation, errors.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "polyvol/mesh/error.hpp"
#include "polyvol/render/transfer_function.hpp"

using namespace polyvol;

TEST(TransferFunction, ParsesPolyvolJson) {
    const auto tf = parse_transfer_function(R"({
        "field": "density", "opacity_unit_length": 2.0,
        "color": [{"value": 0.0, "rgb": [0, 0, 1]}, {"value": 1.0, "rgb": [1, 0, 0]}],
        "opacity": [{"value": 0.25, "alpha": 0.5}, {"value": 0.75, "extinction": 3.0}]})", "mem");
    EXPECT_EQ(tf.field(), "density");
    ASSERT_EQ(tf.color_points().size(), 2u);
    ASSERT_EQ(tf.opacity_points().size(), 2u);
    // alpha 0.5 over 2 units: sigma = ln 2 / 2.
    EXPECT_NEAR(tf.opacity_points()[0].extinction, std::log(2.0) / 2.0, 1e-15);
    EXPECT_EQ(tf.opacity_points()[1].extinction, 3.0);
    // Linear between points, constant beyond the ends, colour and opacity independent.
    EXPECT_NEAR(tf.rgb_at(0.25).x, 0.25, 1e-15);
    EXPECT_NEAR(tf.rgb_at(0.25).z, 0.75, 1e-15);
    EXPECT_EQ(tf.rgb_at(-5.0), glm::dvec3(0, 0, 1));
    EXPECT_EQ(tf.rgb_at(7.0), glm::dvec3(1, 0, 0));
    EXPECT_NEAR(tf.extinction_at(0.5), 0.5 * (std::log(2.0) / 2.0 + 3.0), 1e-15);
    EXPECT_EQ(tf.extinction_at(0.0), tf.opacity_points()[0].extinction);
    EXPECT_EQ(tf.extinction_at(1.0), 3.0);
    EXPECT_TRUE(tf.notes().empty());
}

TEST(TransferFunction, ControlPointValuesAreTheSortedUnion) {
    const TransferFunction tf("f", {{0.0, {0, 0, 0}}, {0.5, {1, 1, 1}}, {2.0, {1, 0, 0}}},
                              {{0.5, 0.0}, {1.0, 1.0}, {3.0, 0.0}});
    EXPECT_EQ(control_point_values(tf), (std::vector<double>{0.0, 0.5, 1.0, 2.0, 3.0}));
    // The merged knots evaluate to the curves.
    const auto& k = tf.knots();
    for (std::size_t i = 0; i < k.size(); ++i) {
        EXPECT_EQ(tf.knot_extinction()[i], tf.extinction_at(k[i]));
        EXPECT_EQ(tf.knot_rgb()[i], tf.rgb_at(k[i]));
    }
}

TEST(TransferFunction, ParsesParaViewColourMapWithOpacity) {
    const char* pv = R"([{
        "ColorSpace": "Diverging", "Name": "Cool to Warm", "NanColor": [1, 1, 0],
        "RGBPoints": [0.2, 0.23, 0.299, 0.754, 2.0, 0.865, 0.865, 0.865, 5.0, 0.706, 0.016, 0.15],
        "Points": [0.2, 0.0, 0.5, 0.0, 5.0, 0.75, 0.5, 0.0]}])";
    TransferFunctionReadOptions o;
    o.field = "density";
    o.opacity_unit_length = 0.5;
    const auto tf = parse_transfer_function(pv, "pv.json", o);
    EXPECT_EQ(tf.field(), "density");
    EXPECT_EQ(tf.color_points().size(), 3u);
    EXPECT_NEAR(tf.rgb_at(2.0).y, 0.865, 1e-15);
    EXPECT_NEAR(tf.opacity_points()[1].extinction, -std::log(0.25) / 0.5, 1e-12);
    EXPECT_TRUE(tf.notes().empty());
    EXPECT_EQ(control_point_values(tf), (std::vector<double>{0.2, 2.0, 5.0}));
}

TEST(TransferFunction, ParaViewMidpointSharpnessIsNotedAndMissingOpacityIsZero) {
    const auto a = parse_transfer_function(
        R"({"RGBPoints": [0, 0, 0, 0, 1, 1, 1, 1], "Points": [0, 0, 0.3, 0.2, 1, 1, 0.5, 0]})", "a");
    EXPECT_EQ(a.notes().size(), 1u);
    const auto b = parse_transfer_function(R"({"RGBPoints": [0, 0, 0, 0, 1, 1, 1, 1]})", "b");
    EXPECT_EQ(b.extinction_at(0.5), 0.0);
    EXPECT_EQ(b.notes().size(), 1u);
}

TEST(TransferFunction, ErrorsNameTheProblem) {
    auto fails = [](const char* text, const char* needle) {
        try {
            parse_transfer_function(text, "tf.json");
            ADD_FAILURE() << "no error for " << text;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
            EXPECT_EQ(e.file(), "tf.json");
        }
    };
    fails("{", "not valid JSON");
    fails(R"({"opacity": [{"value": 0, "alpha": 0}]})", "color");
    fails(R"({"color": [{"value": 0, "rgb": [0, 0, 0]}]})", "opacity");
    fails(R"({"color": [{"value": 1, "rgb": [0, 0, 0]}, {"value": 0, "rgb": [0, 0, 0]}],
              "opacity": [{"value": 0, "alpha": 0}]})", "increase");
    fails(R"({"color": [{"value": 0, "rgb": [0, 2, 0]}], "opacity": [{"value": 0, "alpha": 0}]})", "[0, 1]");
    fails(R"({"color": [{"value": 0, "rgb": [0, 0, 0]}], "opacity": [{"value": 0, "alpha": 1.5}]})", "alpha");
    fails(R"({"color": [{"value": 0, "rgb": [0, 0]}], "opacity": [{"value": 0, "alpha": 0}]})", "rgb");
    fails(R"({"RGBPoints": [0, 0, 0]})", "RGBPoints");
    EXPECT_THROW(read_transfer_function("/nonexistent/tf.json"), Error);
}

TEST(TransferFunction, RoundTripsThroughItsOwnJson) {
    const TransferFunction tf("density", {{0.0, {0.1, 0.2, 0.3}}, {1.0, {0.4, 0.5, 0.6}}},
                              {{0.0, 0.25}, {0.5, 2.0}});
    const auto back = parse_transfer_function(transfer_function_json(tf), "mem");
    EXPECT_EQ(back.field(), "density");
    EXPECT_EQ(back.knots(), tf.knots());
    EXPECT_EQ(back.knot_extinction(), tf.knot_extinction());
}

TEST(TransferFunction, ShippedBluntFinTransferFunctionLoads) {
    const auto tf = read_transfer_function(std::string(POLYVOL_DATA_DIR) + "/bluntfin_density_tf.json");
    EXPECT_EQ(tf.field(), "density");
    EXPECT_EQ(tf.extinction_at(1.0), 0.0);  // free stream is clear
    EXPECT_GT(tf.extinction_at(4.0), 0.0);
    const auto v = control_point_values(tf);
    EXPECT_LE(v.front(), 0.2);
    EXPECT_GE(v.back(), 4.9);
}

TEST(TransferFunction, IntervalLookupMatchesBinarySearch) {
    const TransferFunction tf("f", {{-1.0, {0, 0, 0}}, {0.001, {1, 1, 1}}, {0.0011, {1, 0, 0}}, {7.5, {0, 1, 0}}},
                              {{0.3, 0.0}, {0.30001, 1.0}, {2.0, 0.5}});
    const auto& k = tf.knots();
    std::uint32_t seed = 7;
    for (int i = 0; i < 20000; ++i) {
        seed = seed * 1664525u + 1013904223u;
        double s = -2.0 + 10.0 * (seed >> 8) / double(1 << 24);
        if (i % 7 == 0) s = k[static_cast<std::size_t>(i) % k.size()];  // exactly on a knot
        const auto want = static_cast<std::size_t>(std::upper_bound(k.begin(), k.end(), s) - k.begin());
        ASSERT_EQ(tf.interval_of(s), want) << s;
    }
}
