// SPDX-License-Identifier: MIT
// Segment integration against closed forms, and whole renders where the answer is known
// analytically: a slab of constant value, a single tetrahedron, pixels that miss everything.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "polyvol/convert/tetrahedralize.hpp"
#include "polyvol/render.hpp"
#include "render_reference.hpp"

using namespace polyvol;

namespace {

/// integral_0^L sigma(t) c(t) exp(-tau(t)) dt for linear sigma and c, by erf (b > 0) in long
/// double: the closed form the renderer's quadrature is held to.
long double emission_erf(long double s0, long double s1, long double c0, long double c1, long double L) {
    const long double a = s0, b = (s1 - s0) / L;  // sigma = a + b t, tau = a t + b t^2 / 2
    // E = integral_0^L exp(-(a t + b t^2 / 2)) dt
    const long double k = std::sqrt(b / 2.0L);
    const long double E = std::exp(a * a / (2.0L * b)) * std::sqrt(std::numbers::pi_v<long double> / (2.0L * b)) *
                          (std::erf(k * (L + a / b)) - std::erf(k * a / b));
    const long double tauL = a * L + b * L * L / 2.0L;
    // integral sigma c e^-tau = c0 - c1 e^-tau(L) + c' E
    return c0 - c1 * std::exp(-tauL) + (c1 - c0) / L * E;
}

/// The same by composite Simpson with a million intervals (for b < 0, where erf does not apply).
long double emission_simpson(double s0, double s1, double c0, double c1, double L) {
    const int n = 1'000'000;
    const long double h = L / static_cast<long double>(n);
    long double sum = 0;
    for (int i = 0; i <= n; ++i) {
        const long double t = i * h;
        const long double sig = s0 + (s1 - s0) * t / L;
        const long double tau = s0 * t + (s1 - s0) * t * t / (2 * L);
        const long double c = c0 + (c1 - c0) * t / L;
        const long double f = sig * c * std::exp(-tau);
        sum += f * ((i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2));
    }
    return sum * h / 3;
}

RayAccumulator piece(double s0, double s1, double c0, double c1, double L) {
    RayAccumulator acc;
    integrate_linear_piece(s0, s1, glm::dvec3(c0), glm::dvec3(c1), L, acc);
    return acc;
}

}  // namespace

TEST(SegmentIntegration, ConstantMediumClosedForm) {
    for (double sigma : {1e-6, 0.01, 0.7, 5.0, 80.0})
        for (double L : {0.01, 1.0, 3.0}) {
            const auto acc = piece(sigma, sigma, 0.6, 0.6, L);
            EXPECT_NEAR(acc.transmittance, std::exp(-sigma * L), 1e-14);
            EXPECT_NEAR(acc.color.x, 0.6 * -std::expm1(-sigma * L), 1e-12 * (1 + 0.6 * sigma * L));
        }
}

TEST(SegmentIntegration, LinearExtinctionTransmittanceIsExact) {
    const auto acc = piece(0.2, 3.0, 0.5, 0.5, 2.0);
    EXPECT_NEAR(acc.transmittance, std::exp(-(0.2 + 3.0) / 2 * 2.0), 1e-14);
    EXPECT_NEAR(acc.color.x, 0.5 * (1 - std::exp(-3.2)), 1e-12);
}

TEST(SegmentIntegration, LinearColourAndExtinctionMatchErfClosedForm) {
    // sigma increasing (erf closed form): relative error < 1e-7 over optical depths 1e-5..60.
    const double cases[][5] = {{0.001, 0.003, 0.2, 0.9, 1.0}, {0.1, 0.5, 0.9, 0.1, 1.0},
                               {0.5, 2.0, 0.0, 1.0, 1.5},     {1.0, 9.0, 1.0, 0.2, 2.0},
                               {0.0, 4.0, 0.3, 0.8, 1.0},     {2.0, 30.0, 0.9, 0.0, 3.5}};
    for (const auto& c : cases) {
        const auto acc = piece(c[0], c[1], c[2], c[3], c[4]);
        const long double want = emission_erf(c[0], c[1], c[2], c[3], c[4]);
        EXPECT_NEAR(acc.color.x, static_cast<double>(want), 1e-7 * std::abs(static_cast<double>(want)) + 1e-15)
            << c[0] << " " << c[1] << " " << c[2] << " " << c[3] << " " << c[4];
    }
}

TEST(SegmentIntegration, DecreasingExtinctionMatchesFineSimpson) {
    const double cases[][5] = {{3.0, 0.5, 0.2, 0.9, 1.0}, {40.0, 0.0, 0.9, 0.1, 1.0}, {0.02, 0.001, 0.1, 1.0, 2.0}};
    for (const auto& c : cases) {
        const auto acc = piece(c[0], c[1], c[2], c[3], c[4]);
        const long double want = emission_simpson(c[0], c[1], c[2], c[3], c[4]);
        EXPECT_NEAR(acc.color.x, static_cast<double>(want), 1e-7 * std::abs(static_cast<double>(want)) + 1e-12);
    }
}

TEST(SegmentIntegration, OpaqueLimitShowsTheEntryColour) {
    const auto acc = piece(1e4, 1e4, 0.25, 0.75, 1.0);
    EXPECT_NEAR(acc.transmittance, 0.0, 1e-300);
    EXPECT_NEAR(acc.color.x, 0.25, 1e-4);  // the first 1e-4 of the segment shows
}

TEST(SegmentIntegration, SplitsAtControlPointsExactly) {
    // A segment crossing several control points equals the sum of its pieces integrated
    // separately, and a fine numerical integration of the transfer function.
    const TransferFunction tf("f", {{0.0, {0.0, 0.5, 1.0}}, {0.4, {1.0, 0.2, 0.0}}, {1.0, {0.3, 1.0, 0.3}}},
                              {{0.0, 0.0}, {0.2, 2.0}, {0.5, 0.1}, {0.8, 4.0}});
    const double s0 = 0.05, s1 = 0.95, L = 1.3;
    RayAccumulator acc;
    EXPECT_EQ(integrate_segment(tf, s0, s1, L, acc), 5);  // pieces at 0.2, 0.4, 0.5, 0.8
    // Fine midpoint reference.
    const int n = 400000;
    glm::dvec3 c(0.0);
    double T = 1.0;
    for (int i = 0; i < n; ++i) {
        const double s = s0 + (s1 - s0) * (i + 0.5) / n;
        const double sig = tf.extinction_at(s), h = L / n;
        const double a = -std::expm1(-sig * h);
        c += T * a * tf.rgb_at(s);
        T *= 1 - a;
    }
    EXPECT_NEAR(acc.transmittance, T, 1e-9);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(acc.color[k], c[k], 1e-8);
    // Backwards along the same values: same transmittance.
    RayAccumulator back;
    integrate_segment(tf, s1, s0, L, back);
    EXPECT_NEAR(back.transmittance, T, 1e-9);
}

TEST(SegmentIntegration, TransparentSegmentsCostNothing) {
    const TransferFunction tf("f", {{0.0, {1, 1, 1}}}, {{0.3, 0.0}, {0.6, 0.0}, {0.7, 1.0}});
    RayAccumulator acc;
    EXPECT_EQ(integrate_segment(tf, 0.1, 0.55, 2.0, acc), 0);
    EXPECT_EQ(acc.transmittance, 1.0);
    EXPECT_EQ(integrate_segment(tf, 0.1, 0.65, 2.0, acc), 1);
    EXPECT_LT(acc.transmittance, 1.0);
}

TEST(SegmentIntegration, XrayRampIsExact) {
    const XrayRamp ramp{0.2, 0.6};
    // s from 0 to 1 over length 2: ramp 0 until s = 0.2, linear to 1 at 0.6, then 1.
    // Integral over s (length per unit s is 2): 2 * (0.4 * 0.5 + 0.4 * 1) = 1.2.
    EXPECT_NEAR(xray_segment(ramp, 0.0, 1.0, 2.0), 1.2, 1e-14);
    EXPECT_NEAR(xray_segment(ramp, 1.0, 0.0, 2.0), 1.2, 1e-14);
    EXPECT_NEAR(xray_segment(ramp, 0.3, 0.5, 1.0), 0.5, 1e-14);
    EXPECT_EQ(xray_segment(ramp, 0.0, 0.1, 5.0), 0.0);
    EXPECT_EQ(xray_segment(ramp, 0.7, 3.0, 2.0), 2.0);  // above the ramp: 1 all along
    // Across both kinds of kink in each direction, against a fine midpoint sum.
    auto numeric = [&](double a, double b, double L) {
        const int n = 200000;
        double sum = 0.0;
        for (int i = 0; i < n; ++i) sum += ramp.at(a + (b - a) * (i + 0.5) / n);
        return sum * L / n;
    };
    for (auto [a, b] : {std::pair{0.1, 0.4}, std::pair{0.4, 0.1}, std::pair{0.5, 0.9}, std::pair{0.9, 0.3},
                        std::pair{0.6, 0.6}, std::pair{-1e3, 1e3}})
        EXPECT_NEAR(xray_segment(ramp, a, b, 1.5), numeric(a, b, 1.5), 1e-9) << a << " -> " << b;
    // A hair across a kink, where the antiderivative's difference quotient would lose every
    // digit: the trapezoid instead, off by less than the hair.
    EXPECT_NEAR(xray_segment(ramp, 0.6 - 1e-12, 0.6 + 1e-12, 1.0), 1.0, 1e-11);
    EXPECT_NEAR(xray_segment(ramp, 0.2 - 1e-12, 0.2 + 1e-12, 1.0), 0.0, 1e-11);
    // Far above the ramp with a small difference: still 1 per unit length.
    EXPECT_EQ(xray_segment(ramp, 1e6, 1e6 + 1e-9, 3.0), 3.0);
}

namespace {

Scene slab_scene(double thickness, double value, bool tets) {
    Grid g = test::make_block({3, 3, 2}, {0, 0, 0}, {1, 1, thickness}, 0.0, [=](const glm::dvec3&) { return value; });
    Scene s;
    s.add(tets ? split_to_tetrahedra(g) : std::move(g));
    return s;
}

/// Orthographic camera looking down -z at [0, 1]^2 from above, n x n pixels over [-0.25, 1.25].
Camera top_view(int n) {
    Camera c;
    c.eye = {0.5, 0.5, 5.0};
    c.centre = {0.5, 0.5, 0.0};
    c.up = {0, 1, 0};
    c.ortho_height = 1.5;
    c.width = c.height = n;
    return c;
}

}  // namespace

TEST(RenderAnalytic, SlabOfConstantValueGivesClosedFormTransmittance) {
    const double d = 0.4, sigma = 1.7;
    const TransferFunction tf("density", {{0.0, {0.2, 0.4, 0.8}}}, {{0.0, sigma}});
    for (bool tets : {false, true}) {
        const Scene scene = slab_scene(d, 0.5, tets);
        Renderer r(scene, {});
        RenderOptions o;
        o.background = {0.1, 0.2, 0.3};
        o.termination_opacity = 1.0;
        Image im;
        r.render(top_view(30), tf, o, im);
        const double T = std::exp(-sigma * d);
        int inside = 0;
        for (int y = 0; y < 30; ++y)
            for (int x = 0; x < 30; ++x) {
                const double px = -0.25 + 1.5 * (x + 0.5) / 30, py = 1.25 - 1.5 * (y + 0.5) / 30;
                const float* p = im.pixel(x, y);
                if (px > 0 && px < 1 && py > 0 && py < 1) {
                    ++inside;
                    EXPECT_NEAR(p[3], 1 - T, 1e-6);
                    EXPECT_NEAR(p[0], 0.2 * (1 - T) + 0.1 * T, 1e-6);
                    EXPECT_NEAR(p[2], 0.8 * (1 - T) + 0.3 * T, 1e-6);
                } else {
                    // A pixel missing every face is the background, exactly.
                    EXPECT_EQ(p[0], 0.1f);
                    EXPECT_EQ(p[1], 0.2f);
                    EXPECT_EQ(p[2], 0.3f);
                    EXPECT_EQ(p[3], 0.0f);
                }
            }
        EXPECT_EQ(inside, 20 * 20);
    }
}

TEST(RenderAnalytic, SingleTetrahedronThickness) {
    // The unit corner tetrahedron seen along -z: thickness 1 - x - y, value linear in z.
    Grid g("tet", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, [] {
        CellArrays c;
        c.add(CellType::tetrahedron, {0, 1, 2, 3});
        return c;
    }());
    g.vertex_properties.add("density", std::vector<double>{0.0, 0.0, 0.0, 1.0});
    Scene scene;
    scene.add(std::move(g));
    Renderer r(scene, {});
    // Extinction linear in the value: sigma = 2 s; s = z along the ray from z = 1 - x - y
    // down to 0, so the optical depth is integral_0^h 2 z dz = h^2.
    const TransferFunction tf("density", {{0.0, {1, 1, 1}}}, {{0.0, 0.0}, {1.0, 2.0}});
    RenderOptions o;
    o.termination_opacity = 1.0;
    Image im;
    r.render(top_view(40), tf, o, im);
    int covered = 0;
    for (int y = 0; y < 40; ++y)
        for (int x = 0; x < 40; ++x) {
            const double px = -0.25 + 1.5 * (x + 0.5) / 40, py = 1.25 - 1.5 * (y + 0.5) / 40;
            const double h = 1 - px - py;
            const double want = (px > 0 && py > 0 && h > 0) ? 1 - std::exp(-h * h) : 0.0;
            covered += want > 0;
            EXPECT_NEAR(im.pixel(x, y)[3], want, 2e-6) << x << " " << y;
        }
    EXPECT_GT(covered, 300);
}

TEST(RenderAnalytic, EarlyTerminationStopsWithinThreshold) {
    const TransferFunction tf("density", {{0.0, {1, 0.5, 0.25}}}, {{0.0, 20.0}});
    const Scene scene = slab_scene(1.0, 0.5, true);
    Renderer r(scene, {});
    RenderOptions o;
    o.termination_opacity = 0.99;
    Image im;
    const FrameStats st = r.render(top_view(20), tf, o, im);
    EXPECT_GT(st.rays_terminated, 0u);
    for (int y = 8; y < 12; ++y)
        for (int x = 8; x < 12; ++x) EXPECT_GE(im.pixel(x, y)[3], 0.99f);
}
