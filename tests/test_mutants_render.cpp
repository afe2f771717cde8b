// SPDX-License-Identifier: MIT
// Issue 20: tests for what mutation testing of render/ (scripts/mutants.py --module render)
// found the render tests did not notice. Expected values are worked out by hand in the
// comments or counted independently of the code under test.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "error_of.hpp"
#include "polyvol/render.hpp"
#include "render_reference.hpp"

using namespace polyvol;

namespace {

/// One tetrahedron, field "density" = x + 1 at its four corners (1, 2, 1, 1).
Scene one_tetrahedron() {
    CellArrays cells;
    cells.add(CellType::tetrahedron, {0, 1, 2, 3});
    Grid g("tet", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, cells);
    g.vertex_properties.add("density", std::vector<double>{1, 2, 1, 1});
    Scene s;
    s.add(std::move(g));
    return s;
}

Camera front_camera(int size) {
    Camera c;
    c.eye = {0.3, 0.3, 4};
    c.centre = {0.3, 0.3, 0.3};
    c.ortho_height = 1.4;
    c.width = c.height = size;
    return c;
}

// --- renderer.cpp, composite.cpp, segment_integration.cpp: the frame's counts ---------------

TEST(MutantsRender, EveryCoveredPixelOfOneTetrahedronIntegratesOneSegment) {
    // A convex cell seen from outside: each pixel centre inside its silhouette gets one
    // fragment from a front face and one from a back face, and one span between them. So
    // segments = fragments / 2, and with an opacity above zero everywhere none of them is
    // transparent.
    const Scene scene = one_tetrahedron();
    Renderer r(scene, {});
    const TransferFunction tf("density", {{1.0, {1, 0, 0}}, {2.0, {0, 0, 1}}}, {{1.0, 2.0}, {2.0, 3.0}});
    RenderOptions o;
    o.skip_empty = false;
    Image img;
    const FrameStats st = r.render(front_camera(48), tf, o, img);
    ASSERT_GT(st.fragments, 100u);
    EXPECT_EQ(st.fragments % 2, 0u);
    EXPECT_EQ(st.segments, st.fragments / 2);
    EXPECT_EQ(st.segments_transparent, 0u);
    std::size_t lit = 0;
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 48; ++x) lit += img.pixel(x, y)[3] > 0.0f;
    EXPECT_EQ(lit, st.segments);
}

TEST(MutantsRender, AZeroOpacitySegmentCountsAsTransparent) {
    // Opacity 0 over the whole range: every span has zero extinction at both ends, so each
    // is counted transparent (integrating it would add nothing) and the image stays clear.
    const Scene scene = one_tetrahedron();
    Renderer r(scene, {});
    const TransferFunction tf("density", {{1.0, {1, 0, 0}}, {2.0, {0, 0, 1}}}, {{1.0, 0.0}, {2.0, 0.0}});
    RenderOptions o;
    o.skip_empty = false;  // otherwise the faces between empty cells are not even drawn
    Image img;
    const FrameStats st = r.render(front_camera(32), tf, o, img);
    ASSERT_GT(st.segments, 0u);
    EXPECT_EQ(st.segments_transparent, st.segments);
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) EXPECT_EQ(img.pixel(x, y)[3], 0.0f);
}

TEST(MutantsRender, OverlappingGridsCountTheirTransparentSpansToo) {
    // Two grids holding the same tetrahedron: the spans inside both go through the
    // compositor of overlapping media. With zero opacity each is transparent; with opacity
    // above zero none is.
    Scene scene = one_tetrahedron();
    scene.add(one_tetrahedron().grids()[0]);
    ASSERT_EQ(scene.size(), 2u);
    Renderer r(scene, {});
    RenderOptions o;
    o.skip_empty = false;
    Image img;
    const TransferFunction clear("density", {{1.0, {1, 0, 0}}, {2.0, {0, 0, 1}}}, {{1.0, 0.0}, {2.0, 0.0}});
    const FrameStats a = r.render(front_camera(32), clear, o, img);
    ASSERT_GT(a.segments, 0u);
    EXPECT_EQ(a.segments_transparent, a.segments);
    const TransferFunction dense("density", {{1.0, {1, 0, 0}}, {2.0, {0, 0, 1}}}, {{1.0, 2.0}, {2.0, 3.0}});
    const FrameStats b = r.render(front_camera(32), dense, o, img);
    EXPECT_EQ(b.segments, a.segments);
    EXPECT_EQ(b.segments_transparent, 0u);
}

TEST(MutantsRender, TerminationOpacityOneNeverStopsARay) {
    // Extinction 1e6 over a unit-deep slab: transmittance underflows to exactly 0 within the
    // slab. termination_opacity 1 means "never stop early" (a transmittance bound of -1),
    // so no ray counts as terminated; 0.5 stops every covered ray.
    Scene scene;
    scene.add(test::make_block({3, 3, 3}, {0, 0, 0}, {1, 1, 1}, 0.0, [](const glm::dvec3&) { return 1.0; }));
    const TransferFunction tf("density", {{0.0, {1, 1, 1}}, {2.0, {1, 1, 1}}}, {{0.0, 1e6}, {2.0, 1e6}});
    Camera cam;
    cam.eye = {0.5, 0.5, 3};
    cam.centre = {0.5, 0.5, 0.5};
    cam.ortho_height = 0.8;  // the slab covers every pixel
    cam.width = cam.height = 16;
    Renderer r(scene, {});
    RenderOptions never;
    never.termination_opacity = 1.0;
    Image a, b;
    const FrameStats s1 = r.render(cam, tf, never, a);
    EXPECT_EQ(s1.rays_terminated, 0u);
    EXPECT_EQ(a.pixel(8, 8)[3], 1.0f);
    RenderOptions half;
    half.termination_opacity = 0.5;
    const FrameStats s2 = r.render(cam, tf, half, b);
    EXPECT_EQ(s2.rays_terminated, 256u);
}

TEST(MutantsRender, ASegmentWithoutExtinctionIsNotIntegrated) {
    // Opacity 0 up to 0.5, then rising to 1 at 1: a segment from 0.1 to 0.4 lies in one
    // interval with zero extinction at both ends, so no piece is integrated (0) and the
    // accumulator is untouched; 0.6 to 0.9 is one piece.
    const TransferFunction tf("d", {{0.0, {1, 1, 1}}, {1.0, {1, 1, 1}}}, {{0.0, 0.0}, {0.5, 0.0}, {1.0, 1.0}});
    RayAccumulator acc;
    EXPECT_EQ(integrate_segment(tf, 0.1, 0.4, 1.0, acc), 0);
    EXPECT_EQ(acc.transmittance, 1.0);
    EXPECT_EQ(acc.color, glm::dvec3(0.0));
    EXPECT_EQ(integrate_segment(tf, 0.6, 0.9, 1.0, acc), 1);
    EXPECT_LT(acc.transmittance, 1.0);
}

TEST(MutantsRender, ASegmentOfNoLengthAddsNothingWhateverItsScalars) {
    const XrayRamp ramp{0.0, 1.0};
    EXPECT_EQ(xray_segment(ramp, 0.2, 0.8, 0.0), 0.0);
    EXPECT_EQ(xray_segment(ramp, std::nan(""), std::nan(""), 0.0), 0.0);
    EXPECT_EQ(xray_segment(ramp, 0.2, 0.8, -1.0), 0.0);
    EXPECT_DOUBLE_EQ(xray_segment(ramp, 0.5, 0.5, 2.0), 1.0);  // ramp 0.5 over length 2
}

// --- projection.cpp: sub-pixel geometry --------------------------------------------------

/// Renders a flat tetrahedron whose projection (along -z) spans x in [x0, x1] and y in
/// [y0, y1] on a 10 x 10 image of [-0.5, 0.5]^2: pixel centres at -0.45, -0.35, ..., 0.45.
FrameStats render_sliver(double x0, double x1, double y0, double y1) {
    CellArrays cells;
    cells.add(CellType::tetrahedron, {0, 1, 2, 3});
    const double xm = 0.5 * (x0 + x1), ym = 0.5 * (y0 + y1);
    Grid g("sliver", {{x0, y0, 0}, {x1, y0, 0}, {xm, y1, 0}, {xm, ym, -0.1}}, cells);
    g.vertex_properties.add("density", std::vector<double>{1, 1, 1, 1});
    Scene scene;
    scene.add(std::move(g));
    Renderer r(scene, {});
    Camera c;
    c.eye = {0, 0, 3};
    c.centre = {0, 0, 0};
    c.ortho_height = 1.0;
    c.width = c.height = 10;
    const TransferFunction tf("density", {{0.0, {1, 1, 1}}, {2.0, {1, 1, 1}}}, {{0.0, 1.0}, {2.0, 1.0}});
    RenderOptions o;
    o.skip_empty = false;
    Image img;
    return r.render(c, tf, o, img);
}

TEST(MutantsRender, FacesBetweenPixelCentresAreCulledAsSubPixel) {
    // Wide but between two rows of centres (y in [-0.03, 0.03], centres at -0.05 and 0.05),
    // tall but between two columns, and both: no face holds a pixel centre, so every one is
    // culled before rasterisation and nothing is drawn.
    for (auto [x0, x1, y0, y1] : {std::array{-0.3, 0.3, -0.03, 0.03}, std::array{-0.03, 0.03, -0.3, 0.3},
                                  std::array{-0.03, 0.03, -0.03, 0.03}}) {
        const FrameStats st = render_sliver(x0, x1, y0, y1);
        SCOPED_TRACE(std::to_string(x0) + " " + std::to_string(y0));
        EXPECT_EQ(st.fragments, 0u);
        EXPECT_EQ(st.triangles_drawn, 0u);
        EXPECT_EQ(st.culled_no_pixel, 4u);
    }
    // Shifted by half a pixel the wide one covers the row of centres at y = 0.05: drawn.
    const FrameStats on = render_sliver(-0.3, 0.3, 0.02, 0.08);
    EXPECT_GT(on.fragments, 0u);
    EXPECT_GT(on.triangles_drawn, 0u);
}

// --- walls.cpp -----------------------------------------------------------------------------

TEST(MutantsRender, WallsOfABlockOfThreeSidesOfDifferentLength) {
    // 3 x 4 x 5 points: an i wall holds (4-1)(5-1) = 12 quads, a j wall (3-1)(5-1) = 8, a k
    // wall (3-1)(4-1) = 6; each wall's faces lie on its plane.
    const Grid g = test::make_block({3, 4, 5}, {0, 0, 0}, {2, 3, 4}, 0.0, [](const glm::dvec3& p) { return p.x; });
    const std::pair<const char*, std::size_t> walls[] = {{"i=1", 12}, {"i=max", 12}, {"j=1", 8},
                                                         {"j=max", 8}, {"k=1", 6},   {"k=max", 6}};
    for (const auto& [spec, expected] : walls) {
        const std::vector<std::uint8_t> flags = block_wall_faces(g, spec);
        ASSERT_EQ(flags.size(), g.topology.n_faces());
        std::size_t n = 0;
        for (Index f = 0; f < g.topology.n_faces(); ++f) {
            if (!flags[f]) continue;
            ++n;
            const int axis = spec[0] - 'i';
            const double at = std::string(spec).ends_with("max") ? (axis == 0 ? 2.0 : axis == 1 ? 3.0 : 4.0) : 0.0;
            for (Index v : g.topology.face_vertices(FaceHandle(f))) EXPECT_EQ(g.positions[v][axis], at) << spec;
        }
        EXPECT_EQ(n, expected) << spec;
    }
}

// --- camera.cpp, xray_error.cpp, transfer_function.cpp: what they refuse -----------------

TEST(MutantsRender, ImageSidesOfOneTo16384Pixels) {
    Camera c = front_camera(16);
    c.width = 16384;
    c.height = 16384;
    EXPECT_NO_THROW(camera_frame(c));
    for (auto [w, h] : {std::pair{16385, 16}, std::pair{16, 16385}, std::pair{0, 16}, std::pair{16, 0}}) {
        c.width = w;
        c.height = h;
        EXPECT_NE(error_of([&] { camera_frame(c); }).find("image size must be 1 to 16384 pixels a side"),
                  std::string::npos)
            << w << " x " << h;
    }
}

TEST(MutantsRender, TheMetricTakesOneTo16Views) {
    const Scene scene = one_tetrahedron();
    Renderer r(scene, {});
    const Bounds b = scene.grid_bounds();
    auto options = [](int views) {
        XrayErrorOptions o;
        o.ramps = {XrayRamp{1.0, 2.0}};
        o.ramp_names = {"density"};
        o.size = 8;
        o.views = views;
        return o;
    };
    EXPECT_NE(error_of([&] { XrayErrorMetric(r, b, options(0)); }).find("--views must be 1 to 16, got 0"), std::string::npos);
    EXPECT_NE(error_of([&] { XrayErrorMetric(r, b, options(17)); }).find("--views must be 1 to 16, got 17"),
              std::string::npos);
    EXPECT_EQ(XrayErrorMetric(r, b, options(1)).directions().size(), 1u);
    EXPECT_EQ(XrayErrorMetric(r, b, options(16)).directions().size(), 16u);
}

TEST(MutantsRender, EveryOpacityPointIsChecked) {
    // The first point too: a negative or infinite extinction, or a NaN value, at point 0.
    using P = std::vector<OpacityPoint>;
    const std::vector<ColorPoint> colour = {{0.0, {1, 0, 0}}, {1.0, {0, 0, 1}}};
    const std::string neg = error_of([&] { TransferFunction("d", colour, P{{0.0, -1.0}, {1.0, 1.0}}); });
    EXPECT_NE(neg.find("opacity point 0: extinction must be finite and >= 0"), std::string::npos) << neg;
    const std::string nan = error_of([&] { TransferFunction("d", colour, P{{std::nan(""), 1.0}, {1.0, 1.0}}); });
    EXPECT_NE(nan.find("opacity point 0: value not finite"), std::string::npos) << nan;
    const std::string later = error_of([&] { TransferFunction("d", colour, P{{0.0, 1.0}, {1.0, -2.0}}); });
    EXPECT_NE(later.find("opacity point 1: extinction must be finite and >= 0"), std::string::npos) << later;
}

}  // namespace
