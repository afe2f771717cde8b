// SPDX-License-Identifier: MIT
// Issue #7, rendering: far from the origin and at tiny or huge scales, rays through
// vertices, along edges and in face planes, awkward fields (constant, 1e30, denormals,
// NaN, Inf, a single spike), awkward cameras and image sizes, awkward meshes, and very
// deep fragment lists. Every case states its expected image: the slow reference ray
// marcher (render_reference.cpp), the same scene moved, scaled or slightly rotated, or an
// analytic value, each with the tolerance written beside it; and no NaN pixel anywhere.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <glm/common.hpp>
#include <gtest/gtest.h>

#include "error_of.hpp"
#include "mesh_fixtures.hpp"
#include "polyvol/convert/tetrahedralize.hpp"
#include "polyvol/render.hpp"
#include "render_reference.hpp"

using namespace polyvol;
using namespace polyvol::test;

namespace {

constexpr double nan_value = std::numeric_limits<double>::quiet_NaN();
constexpr double inf_value = std::numeric_limits<double>::infinity();

/// The test transfer function of test_render_reference.cpp, with its extinctions divided
/// by `length` (so a scene scaled by `length` shows the same optical depths) and its values
/// mapped by v -> lo + v (hi - lo).
TransferFunction test_tf(double length = 1.0, double lo = 0.0, double hi = 1.0) {
    auto at = [&](double v) { return lo + v * (hi - lo); };
    return TransferFunction("density",
                            {{at(0.0), {0.1, 0.2, 0.9}}, {at(0.35), {0.2, 0.9, 0.4}}, {at(0.6), {1.0, 0.8, 0.1}},
                             {at(1.0), {0.9, 0.1, 0.1}}},
                            {{at(0.0), 0.2 / length}, {at(0.3), 1.5 / length}, {at(0.5), 0.0}, {at(0.7), 0.0},
                             {at(0.85), 3.0 / length}, {at(1.0), 1.0 / length}});
}

double wavy(const glm::dvec3& p) {
    return 0.5 + 0.45 * std::sin(2.1 * p.x + 0.3) * std::cos(1.7 * p.y - 0.2) * std::cos(1.3 * p.z);
}
double linear_field(const glm::dvec3& p) { return 0.1 + 0.35 * p.x + 0.25 * p.y + 0.2 * p.z; }

RenderOptions exact_options() {
    RenderOptions o;
    o.termination_opacity = 1.0;  // the reference never stops early
    return o;
}

Bounds scene_bounds(const Scene& s) {
    Bounds b = s.grids()[0].bounds();
    for (const Grid& g : s.grids()) {
        b.min = glm::min(b.min, g.bounds().min);
        b.max = glm::max(b.max, g.bounds().max);
    }
    return b;
}

Camera view(const Scene& s, double az, double el, int n = 40, Projection proj = Projection::orthographic,
            double zoom = 1.1) {
    return orbit_camera(scene_bounds(s), az, el, zoom, n, n, proj);
}

std::size_t nonfinite_pixels(const Image& im) {
    std::size_t n = 0;
    for (float v : im.rgba) n += !std::isfinite(v);
    return n;
}
std::size_t nonfinite_pixels(const XrayImage& im) {
    std::size_t n = 0;
    for (float v : im.value) n += !std::isfinite(v);
    return n;
}

double max_difference(const Image& a, const Image& b) {
    double m = 0.0;
    for (std::size_t i = 0; i < a.rgba.size(); ++i) m = std::max(m, double(std::abs(a.rgba[i] - b.rgba[i])));
    return m;
}

/// RMS of two colour images (printed with the case's name).
double compare(const Image& a, const Image& b, const std::string& name) {
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.height, b.height);
    EXPECT_EQ(nonfinite_pixels(a), 0u) << name;
    EXPECT_EQ(nonfinite_pixels(b), 0u) << name;
    const double rms = rms_difference(a, b);
    std::printf("[ rms      ] %-36s %.2e (max %.2e)\n", name.c_str(), rms, max_difference(a, b));
    return rms;
}

/// Mean alpha: a check that an image is not empty.
double mean_alpha(const Image& im) {
    double s = 0.0;
    for (std::size_t i = 3; i < im.rgba.size(); i += 4) s += im.rgba[i];
    return s / (static_cast<double>(im.rgba.size()) / 4.0);
}

Image render(const Scene& scene, const Camera& cam, const TransferFunction& tf, RenderSetup setup = {}) {
    Renderer r(scene, std::move(setup));
    Image im;
    r.render(cam, tf, exact_options(), im);
    return im;
}

Image reference(const Grid& tets, const Camera& cam, const TransferFunction& tf) {
    ReferenceScene ref;
    ref.grids.push_back({&tets, tets.vertex_properties.get<double>("density"), 0});
    return reference_render(ref, cam, tf);
}

/// A copy of g with positions p -> offset + scale p (fields kept).
Grid moved(const Grid& g, double scale, glm::dvec3 offset) {
    Grid m = g;
    for (auto& p : m.positions) p = offset + scale * p;
    return m;
}

/// The camera of `cam` for the scene moved by p -> offset + scale p.
Camera moved(Camera cam, double scale, glm::dvec3 offset) {
    cam.eye = offset + scale * cam.eye;
    cam.centre = offset + scale * cam.centre;
    cam.ortho_height *= scale;
    return cam;
}

Grid wavy_tets(std::array<Index, 3> dims = {5, 5, 5}) {
    return split_to_tetrahedra(make_block(dims, {0, 0, 0}, {1, 1, 1}, 0.3, wavy));
}

}  // namespace

// --- far from the origin, tiny and huge scales ---------------------------------------------
// The scene near the origin (unit size) against the same scene moved and scaled, with the
// camera and the transfer function's extinction moved and scaled with it. Expected: the same
// image to RMS < 1e-4 and max < 2e-3 per channel (the renderer keeps depths as float
// differences from the eye, 6e-8 relative; pixel coverage is exact).

TEST(StressRenderScale, FarFromOriginWithMillimetreCells) {
    // Offset 1e7 with cells of 1e-3 (4 cells: the grid is 4e-3 across): 1e10 cells from
    // the origin, where a double keeps 2e-9, i.e. 2e-6 of a cell.
    Scene near, far;
    near.add(wavy_tets());
    far.add(moved(near.grids()[0], 4e-3, {1e7, -1e7, 1e7}));
    for (auto [az, el] : {std::pair{30.0, 20.0}, std::pair{-100.0, -35.0}}) {
        const Camera cam = view(near, az, el);
        const Image a = render(near, cam, test_tf());
        const Image b = render(far, moved(cam, 4e-3, {1e7, -1e7, 1e7}), test_tf(4e-3));
        EXPECT_GT(mean_alpha(a), 0.05);
        EXPECT_LT(compare(a, b, "offset 1e7, cells 1e-3"), 1e-4);
        EXPECT_LT(max_difference(a, b), 2e-3);
    }
}

TEST(StressRenderScale, TinyAndHugeScalesOrthographicAndPerspective) {
    Scene unit;
    unit.add(wavy_tets());
    for (double scale : {1e-9, 1e9}) {
        Scene scaled;
        scaled.add(moved(unit.grids()[0], scale, glm::dvec3(0.0)));
        for (Projection proj : {Projection::orthographic, Projection::perspective}) {
            const std::string name = std::string(scale < 1 ? "scale 1e-9 " : "scale 1e9 ") +
                                     (proj == Projection::perspective ? "perspective" : "orthographic");
            // The orbit camera of each scene: it must frame them alike at any scale.
            const Camera a_cam = view(unit, 35, 25, 40, proj);
            const Camera b_cam = view(scaled, 35, 25, 40, proj);
            const Image a = render(unit, a_cam, test_tf());
            const Image b = render(scaled, b_cam, test_tf(scale));
            EXPECT_GT(mean_alpha(a), 0.05) << name;
            EXPECT_LT(compare(a, b, name), 1e-4) << name;
            EXPECT_LT(max_difference(a, b), 2e-3) << name;
        }
    }
}

// --- rays through vertices, along edges, in face planes; faces seen edge-on ----------------

namespace {

/// A 5 x 5 x 5 point block [0, 4]^3 with unit cells, value 1 everywhere, and an orthographic
/// camera looking down -z whose pixel centres fall on every vertex, edge and face plane:
/// 33 x 33 pixels, 4 pixels a unit, the centre pixel on the block's axis.
Grid unit_cell_block(double value = 1.0) {
    return make_block({5, 5, 5}, {0, 0, 0}, {4, 4, 4}, 0.0, [=](const glm::dvec3&) { return value; });
}
Camera axis_camera(double tilt_degrees = 0.0) {
    Camera c;
    const double t = tilt_degrees * 3.141592653589793 / 180.0;
    c.centre = {2, 2, 2};
    c.eye = c.centre + 20.0 * glm::dvec3(std::sin(t), 0.5 * std::sin(t), std::cos(t));
    c.width = c.height = 33;
    c.ortho_height = 33.0 / 4.0;
    return c;
}

}  // namespace

TEST(StressRenderRays, XrayThroughVerticesEdgesAndFacePlanesCountsEachSpanOnce) {
    // X-ray of the ramp over [0, 1] of a field that is 1: each ray's value is its length
    // inside the block. Rays inside the footprint run 4 units (pixel x = 1 .. 15 of the
    // block's 17 columns at 4 pixels a unit, x = 8 .. 24, minus the silhouette rule);
    // a crack would give less, a face counted twice more. Expected: every pixel is 0 or 4
    // (to float rounding, 1e-5), and the pixels at 4 form the block's footprint: the 15 x 15
    // centres strictly inside, plus the silhouette's owned edges (one of each opposite pair
    // of sides), 16 x 16 in all.
    for (bool tetrahedra : {false, true}) {
        Scene scene;
        const Grid block = unit_cell_block();
        scene.add(tetrahedra ? split_to_tetrahedra(block) : block);
        Renderer r(scene, {});
        XrayImage x;
        r.render_xray(axis_camera(), {0.0, 1.0}, exact_options(), x);
        std::size_t full = 0, odd = 0;
        for (float v : x.value) {
            if (std::abs(v - 4.0f) < 1e-5f) ++full;
            else if (v != 0.0f) ++odd;
        }
        EXPECT_EQ(nonfinite_pixels(x), 0u);
        EXPECT_EQ(odd, 0u) << (tetrahedra ? "tetrahedra" : "hexahedra");
        EXPECT_EQ(full, 16u * 16u) << (tetrahedra ? "tetrahedra" : "hexahedra");
    }
}

TEST(StressRenderRays, AxisAlignedViewMatchesASlightlyRotatedOne) {
    // A wavy field: along the axis inner rays run in face planes and along edges, faces
    // parallel to the view are edge-on. Rotating by 1e-3 degrees moves nothing by more than
    // 3e-4 pixel. The outer layer of points is moved out by 0.1 (0.4 pixel) so that no
    // centre lies on the silhouette, where the ownership rule may flip a whole row under the
    // slightest turn. Expected: RMS < 1e-4 between the views, and the reference ray marcher
    // agrees to RMS < 1e-3.
    for (bool tetrahedra : {false, true}) {
        Scene scene;
        Grid block = make_block({5, 5, 5}, {0, 0, 0}, {4, 4, 4}, 0.0, [](const glm::dvec3&) { return 0.0; });
        auto& density = *block.vertex_properties.find<double>("density");
        for (std::size_t i = 0; i < block.positions.size(); ++i) {
            glm::dvec3& p = block.positions[i];
            for (int a = 0; a < 2; ++a) p[a] = p[a] == 0.0 ? -0.1 : p[a] == 4.0 ? 4.1 : p[a];
            density[i] = wavy(0.25 * p);
        }
        const Grid tets = split_to_tetrahedra(block);
        scene.add(tetrahedra ? tets : block);
        const auto tf = test_tf(4.0);
        const Image straight = render(scene, axis_camera(), tf);
        const Image tilted = render(scene, axis_camera(1e-3), tf);
        const std::string name = tetrahedra ? "axis view vs tilted, tets" : "axis view vs tilted, hexes";
        EXPECT_GT(mean_alpha(straight), 0.05);
        if (tetrahedra) {  // hexahedra cut differently by the reference: compare tets only
            EXPECT_LT(compare(straight, reference(tets, axis_camera(), tf), name + " / reference"), 1e-3);
        }
        EXPECT_LT(compare(straight, tilted, name), 1e-4);
    }
}

// --- fields --------------------------------------------------------------------------------

TEST(StressRenderFields, ConstantFieldHasTheAnalyticOpacity) {
    // Zero range: value 0.5 everywhere, extinction 2 per unit: a ray through the 4 units of
    // the block keeps exp(-8). Expected: alpha = 1 - exp(-8) to 1e-6 on all 15 x 15 inner
    // pixels, 0 outside the footprint, no NaN.
    Scene scene;
    scene.add(unit_cell_block(0.5));
    const TransferFunction tf("density", {{0.0, {1, 1, 1}}}, {{0.0, 2.0}});
    const Image im = render(scene, axis_camera(), tf);
    EXPECT_EQ(nonfinite_pixels(im), 0u);
    for (int y = 9; y < 24; ++y)
        for (int x = 9; x < 24; ++x) EXPECT_NEAR(im.pixel(x, y)[3], 1.0 - std::exp(-8.0), 1e-6) << x << " " << y;
    EXPECT_EQ(im.pixel(3, 3)[3], 0.0f);
}

TEST(StressRenderFields, HugeRangeIsTheScaledImage) {
    // Values times 1e30 with the transfer function's values times 1e30: the same image to
    // RMS < 1e-5 (the scalar is a float: 6e-8 relative).
    Scene unit, huge;
    unit.add(wavy_tets());
    Grid g = unit.grids()[0];
    auto& v = *g.vertex_properties.find<double>("density");
    for (double& x : v) x *= 1e30;
    huge.add(std::move(g));
    const Camera cam = view(unit, 30, 20);
    const Image a = render(unit, cam, test_tf());
    const Image b = render(huge, cam, test_tf(1.0, 0.0, 1e30));
    EXPECT_GT(mean_alpha(a), 0.05);
    EXPECT_LT(compare(a, b, "values x 1e30"), 1e-5);
    // A range of 2e30 across zero, against the reference.
    Scene both;
    Grid h = unit.grids()[0];
    for (double& x : *h.vertex_properties.find<double>("density")) x = (x - 0.5) * 2e30;
    both.add(h);
    const auto tf = test_tf(1.0, -1e30, 1e30);
    EXPECT_LT(compare(render(both, cam, tf), reference(both.grids()[0], cam, tf), "range -1e30 .. 1e30"), 1e-3);
}

TEST(StressRenderFields, DenormalValuesRenderAsTheirValue) {
    // Values of 1e-310 (double denormals, 0 as floats) and 1e-40 (float denormals) are,
    // to a transfer function over [0, 1], zero: the image equals that of a zero field
    // (RMS < 1e-7) and has no NaN.
    Scene zero;
    zero.add(wavy_tets());
    for (double& x : *zero.grids()[0].vertex_properties.find<double>("density")) x = 0.0;
    const Camera cam = view(zero, 30, 20);
    const Image a = render(zero, cam, test_tf());
    EXPECT_GT(mean_alpha(a), 0.01);
    for (double tiny : {1e-310, 1e-40, 5e-324}) {
        Scene s;
        Grid g = zero.grids()[0];
        auto& v = *g.vertex_properties.find<double>("density");
        for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<double>(i % 3) * tiny;
        s.add(std::move(g));
        EXPECT_LT(compare(a, render(s, cam, test_tf()), "denormal " + std::to_string(tiny)), 1e-7);
    }
}

namespace {

/// The cells of `tets` without those that use vertex v.
Grid without_star(const Grid& tets, Index v) {
    CellArrays kept;
    for (Index c = 0; c < tets.topology.n_cells(); ++c) {
        const auto cv = tets.topology.cell_vertices(CellHandle(c));
        if (std::find(cv.begin(), cv.end(), v) == cv.end()) kept.add(CellType::tetrahedron, cv);
    }
    Grid g("holed", tets.positions, std::move(kept));
    g.vertex_properties.add("density", tets.vertex_properties.get<double>("density"));
    return g;
}

}  // namespace

TEST(StressRenderFields, NonFiniteValuesMakeTheirCellsTransparent) {
    // Documented (render/README.md, decimate/buckets.hpp): a non-finite value marks missing
    // data; the cells that use such a vertex are transparent, as if they were not in the
    // grid, and the renderer counts them (Renderer::nonfinite_values). Expected: the image
    // of the grid without those cells (the reference, RMS < 1e-3), no NaN pixel.
    const Grid base = wavy_tets();
    const Index v = 62;  // the centre (2, 2, 2) of the 5 x 5 x 5 block: inside
    ASSERT_FALSE(base.topology.is_exterior(VertexHandle(v)));
    const Grid holed = without_star(base, v);
    for (double bad : {nan_value, inf_value, -inf_value}) {
        Scene scene;
        Grid g = base;
        (*g.vertex_properties.find<double>("density"))[v] = bad;
        scene.add(std::move(g));
        Renderer r(scene, {});
        EXPECT_EQ(r.nonfinite_values(0), 1u);
        const Camera cam = view(scene, 30, 20);
        Image im;
        r.render(cam, test_tf(), exact_options(), im);
        EXPECT_LT(compare(im, reference(holed, cam, test_tf()), "non-finite " + std::to_string(bad)), 1e-3);
        XrayImage x;
        r.render_xray(cam, {0.2, 0.8}, exact_options(), x);
        EXPECT_EQ(nonfinite_pixels(x), 0u);
    }
}

TEST(StressRenderFields, ValueBeyondFloatRangeIsAnError) {
    // The renderer keeps scalars as floats: a finite value beyond 3.4e38 would become
    // infinite and be taken for missing data. That is an error naming grid, field and vertex.
    Scene scene;
    Grid g = wavy_tets();
    (*g.vertex_properties.find<double>("density"))[7] = 1e300;
    g.name = "big";
    scene.add(std::move(g));
    EXPECT_EQ(error_of([&] { Renderer r(scene, {}); }),
              "grid 'big': field 'density' has the value 1e+300 at vertex 7, beyond the renderer's float "
              "range (+-3.4e+38)");
}

TEST(StressRenderFields, SingleSpikeVertexMatchesTheReference) {
    // Zero everywhere but one inside vertex at 1: a small bright blob, exactly where the
    // reference puts it (RMS < 1e-3), and not nothing.
    Scene scene;
    Grid g = wavy_tets();
    auto& v = *g.vertex_properties.find<double>("density");
    std::fill(v.begin(), v.end(), 0.0);
    v[62] = 1.0;
    scene.add(g);
    const auto tf = TransferFunction("density", {{0.0, {1, 1, 1}}}, {{0.0, 0.0}, {0.5, 0.0}, {1.0, 40.0}});
    const Camera cam = view(scene, 30, 20);
    const Image fast = render(scene, cam, tf);
    EXPECT_GT(mean_alpha(fast), 1e-3);
    EXPECT_LT(compare(fast, reference(scene.grids()[0], cam, tf), "single spike"), 1e-3);
}

// --- cameras ---------------------------------------------------------------------------------

// A perspective camera in or on the jittered block against the reference ray marcher
// (which starts each ray at the eye): RMS < 1e-3 (a NaN pixel makes the RMS NaN and fails).
void expect_perspective_matches_reference(glm::dvec3 eye, glm::dvec3 centre, double fov, const char* label) {
    Scene scene;
    scene.add(wavy_tets());
    Camera cam;
    cam.projection = Projection::perspective;
    cam.eye = eye;
    cam.centre = centre;
    cam.fov_y_degrees = fov;
    cam.width = cam.height = 32;
    const Image fast = render(scene, cam, test_tf());
    const Image slow = reference(scene.grids()[0], cam, test_tf());
    EXPECT_LT(compare(fast, slow, label), 1e-3);
}

TEST(StressRenderCamera, InsideTheVolume) {
    // Eye inside the block, looking at a corner: the faces around the eye are partly
    // behind it (near-plane clipping).
    expect_perspective_matches_reference({0.45, 0.5, 0.55}, {1, 1, 1}, 60, "eye inside");
}

TEST(StressRenderCamera, OnABoundaryFace) {
    // Eye on the block's z = 1 face, looking in.
    expect_perspective_matches_reference({0.5, 0.5, 1.0}, {0.5, 0.5, 0.0}, 90, "eye on a face");
}

TEST(StressRenderCamera, ExtremeZoomInAndOut) {
    // Zoom 1e4: 40 pixels over 1/8000 of the block; zoom 1e-4: the block is 1e-3 pixel
    // wide. Expected: the reference (RMS < 1e-3) both ways, no NaN.
    Scene scene;
    scene.add(wavy_tets());
    for (double zoom : {1e4, 1e-4}) {
        const Camera cam = view(scene, 30, 20, 40, Projection::orthographic, zoom);
        const Image fast = render(scene, cam, test_tf());
        EXPECT_LT(compare(fast, reference(scene.grids()[0], cam, test_tf()), "zoom " + std::to_string(zoom)), 1e-3);
        if (zoom > 1) {
            EXPECT_GT(mean_alpha(fast), 0.01);
        }
    }
}

TEST(StressRenderCamera, OnePixelImage) {
    // 1 x 1: the one ray through the centre. Expected: the reference's pixel to 1e-3.
    Scene scene;
    scene.add(wavy_tets());
    const Camera cam = view(scene, 30, 20, 1);
    const Image fast = render(scene, cam, test_tf());
    const Image slow = reference(scene.grids()[0], cam, test_tf());
    ASSERT_EQ(fast.rgba.size(), 4u);
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(fast.rgba[c], slow.rgba[c], 1e-3) << c;
    EXPECT_GT(fast.rgba[3], 0.05f);
}

namespace {

/// A small tetrahedron (zoom 0.1: a few percent of the pixels) in an n x n image, so the
/// time is the image's, not the fragments'.
struct LargestImageScene {
    Scene scene;
    Camera cam;
    explicit LargestImageScene(int n) {
        scene.add(fixtures::single_tet());
        scene.grids()[0].vertex_properties.add("density", std::vector<double>{0.2, 0.4, 0.6, 0.8});
        cam = view(scene, 30, 20, n, Projection::orthographic, 0.1);
    }
};

#ifdef POLYVOL_TEST_SANITIZED
constexpr int largest = 2048;  // under the sanitizers
#else
constexpr int largest = 8192;
#endif

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST(StressRenderCamera, LargestImageXray) {
    // 8192 x 8192 x-ray (256 MiB of floats) in a Release build (2048 x 2048 under the
    // sanitizers): it renders, in under 5 s even on a loaded machine, and the image centre
    // equals a 1 x 1 render's to 1e-3 relative.
    const int n = largest;
    LargestImageScene s(n);
    Renderer r(s.scene, {});
    XrayImage im;
    const auto t0 = std::chrono::steady_clock::now();
    const FrameStats st = r.render_xray(s.cam, {0.0, 1.0}, exact_options(), im);
    const double seconds = seconds_since(t0);
    std::printf("[ time     ] x-ray %d x %d: %.2f s (tiles %.2f s), %zu fragments\n", n, n, seconds, st.tile_seconds,
                st.fragments);
    EXPECT_LT(seconds, 5.0);
    ASSERT_EQ(im.width, n);
    EXPECT_EQ(nonfinite_pixels(im), 0u);
    EXPECT_GT(st.fragments, std::size_t(n) * n / 2000);
    Camera one = s.cam;
    one.width = one.height = 1;
    XrayImage small;
    r.render_xray(one, {0.0, 1.0}, exact_options(), small);
    // The image centre is the corner of the four middle pixels: their mean.
    double centre = 0.0;
    for (int y = n / 2 - 1; y <= n / 2; ++y)
        for (int x = n / 2 - 1; x <= n / 2; ++x) centre += 0.25 * im.value[static_cast<std::size_t>(y) * n + x];
    EXPECT_GT(small.value[0], 0.1f);
    // In the 1 x 1 image the tetrahedron is 0.1 pixel across, so its 1/16384-pixel vertex
    // snapping moves it by 6e-4 of its size: hence 1e-3 relative.
    EXPECT_NEAR(centre, small.value[0], 1e-3 * small.value[0]);
}

TEST(StressRenderCamera, LargeImageColour) {
    // Colour at 4096 x 4096 (256 MiB of float RGBA; 2048 x 2048 under the sanitizers): the
    // same pipeline as the 8192 x 8192 x-ray above, whose colour image would be 1 GiB, and
    // zero-filling a gigabyte alone takes 1 to 5 s on the shared test machines, beyond the
    // suite's 2 s per test. It renders in under 5 s, and its centre equals a 1 x 1 render's
    // to 1e-3.
    const int n = largest / 2 < 2048 ? 2048 : largest / 2;
    LargestImageScene s(n);
    Renderer r(s.scene, {});
    Image im;
    const auto t0 = std::chrono::steady_clock::now();
    const FrameStats st = r.render(s.cam, test_tf(), exact_options(), im);
    const double seconds = seconds_since(t0);
    std::printf("[ time     ] colour %d x %d: %.2f s (tiles %.2f s)\n", n, n, seconds, st.tile_seconds);
    EXPECT_LT(seconds, 5.0);
    ASSERT_EQ(im.width, n);
    Camera one = s.cam;
    one.width = one.height = 1;
    Image small;
    r.render(one, test_tf(), exact_options(), small);
    EXPECT_GT(small.rgba[3], 0.05f);
    for (int c = 0; c < 4; ++c) {
        double centre = 0.0;  // the mean of the four middle pixels, as above
        for (int y = n / 2 - 1; y <= n / 2; ++y)
            for (int x = n / 2 - 1; x <= n / 2; ++x) centre += 0.25 * im.pixel(x, y)[c];
        EXPECT_NEAR(centre, small.rgba[c], 1e-3) << c;  // snapping of the 1 x 1 image, as above
    }
}

// --- meshes ------------------------------------------------------------------------------------

TEST(StressRenderMesh, EmptyGridAndEmptySceneShowTheBackground) {
    Scene scene;
    Grid g("empty", {}, CellArrays{});
    g.vertex_properties.add("density", std::vector<double>{});
    scene.add(std::move(g));
    Camera cam;
    cam.width = cam.height = 8;
    RenderOptions o;
    o.background = {0.25, 0.5, 0.75};
    const Scene* scenes[] = {&scene, nullptr};
    for (const Scene* s : scenes) {
        const Scene none;
        Renderer r(s ? *s : none, {});
        Image im;
        const FrameStats st = r.render(cam, test_tf(), o, im);
        EXPECT_EQ(st.faces, 0u);
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) {
                EXPECT_EQ(im.pixel(x, y)[0], 0.25f);
                EXPECT_EQ(im.pixel(x, y)[2], 0.75f);
                EXPECT_EQ(im.pixel(x, y)[3], 0.0f);
            }
    }
}

TEST(StressRenderMesh, OneTetrahedronMatchesTheReference) {
    Scene scene;
    scene.add(fixtures::single_tet());
    scene.grids()[0].vertex_properties.add("density", std::vector<double>{0.1, 0.9, 0.4, 0.7});
    for (auto [az, el] : {std::pair{20.0, 30.0}, std::pair{200.0, -40.0}}) {
        const Camera cam = view(scene, az, el);
        EXPECT_LT(compare(render(scene, cam, test_tf()), reference(scene.grids()[0], cam, test_tf()), "one tet"), 1e-3);
    }
}

TEST(StressRenderMesh, NonConformingNeighboursMatchTheReference) {
    // Hanging vertices: the big cell's face is a boundary face with cells behind it; the
    // ray leaves one cell and enters the next at the same depth. A linear field, so the
    // hexahedra and the reference's tetrahedra carry the same scalar.
    Scene scene;
    Grid g = fixtures::non_conforming_hexes();
    std::vector<double> v;
    for (const auto& p : g.positions) v.push_back(linear_field(0.5 * p));
    g.vertex_properties.add("density", v);
    const Grid tets = split_to_tetrahedra(g, HexSplit::six);
    scene.add(std::move(g));
    for (auto [az, el] : {std::pair{90.0, 10.0}, std::pair{60.0, 35.0}}) {
        const Camera cam = view(scene, az, el);
        EXPECT_LT(compare(render(scene, cam, test_tf()), reference(tets, cam, test_tf()), "non-conforming"), 1e-3);
    }
}

TEST(StressRenderMesh, FlatCellsRenderWithoutNaN) {
    // The bottom two point layers of a block at the same z: the first layer of cells has
    // zero volume (their faces are edge-on or coincide). Expected: the reference, which
    // skips flat tetrahedra, to RMS < 1e-3; no NaN.
    Grid block = make_block({5, 5, 5}, {0, 0, 0}, {1, 1, 1}, 0.0, linear_field);
    auto& density = *block.vertex_properties.find<double>("density");
    for (std::size_t i = 0; i < block.positions.size(); ++i) {
        if (block.positions[i].z < 0.3) block.positions[i].z = 0.0;
        density[i] = linear_field(block.positions[i]);  // one value per point of space
    }
    const Grid tets = split_to_tetrahedra(block);
    EXPECT_EQ(check_cell_volumes(tets).flat, 4u * 4u * 5u);
    for (bool hexahedra : {false, true}) {
        Scene scene;
        scene.add(hexahedra ? block : tets);
        for (auto [az, el] : {std::pair{30.0, 20.0}, std::pair{0.0, 90.0}}) {
            const Camera cam = view(scene, az, el);
            EXPECT_LT(compare(render(scene, cam, test_tf()), reference(tets, cam, test_tf()),
                              hexahedra ? "flat layer, hexes" : "flat layer, tets"),
                      1e-3);
        }
    }
}

TEST(StressRenderMesh, InvertedGridRendersLikeItsCells) {
    // A mirrored grid (x -> -x, vertex orders kept: every cell inside out, as a left-handed
    // PLOT3D block is): the renderer must not take its boundary for the inside out.
    // Expected: the reference (orientation-blind) to RMS < 1e-3, and a lone inverted cell too.
    const Grid m = fixtures::mirrored(wavy_tets());
    ASSERT_EQ(check_cell_volumes(m).inverted, m.topology.n_cells());
    Scene scene;
    scene.add(m);
    const Camera cam = view(scene, 30, 20);
    const Image fast = render(scene, cam, test_tf());
    EXPECT_GT(mean_alpha(fast), 0.05);
    EXPECT_LT(compare(fast, reference(m, cam, test_tf()), "mirrored grid"), 1e-3);
    // A left-handed curvilinear block (hexahedra), with a linear field.
    Grid left = make_block({5, 4, 4}, {0, 0, 0}, {1, 1, 1}, 0.0, linear_field);
    for (auto& p : left.positions) p.x = -p.x;
    ASSERT_EQ(check_cell_volumes(left).inverted, left.topology.n_cells());
    const Grid left_tets = split_to_tetrahedra(left);
    Scene block_scene;
    block_scene.add(left);
    const Camera bcam = view(block_scene, 40, 25);
    EXPECT_LT(compare(render(block_scene, bcam, test_tf()), reference(left_tets, bcam, test_tf()), "left-handed block"),
              1e-3);
    // Cell data constant per cell across the inverted faces.
    Scene one;
    CellArrays c;
    c.add(CellType::tetrahedron, {0, 2, 1, 3});
    Grid lone("lone", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, std::move(c));
    lone.vertex_properties.add("density", std::vector<double>{0.1, 0.9, 0.4, 0.7});
    one.add(lone);
    const Camera cam1 = view(one, 20, 30);
    EXPECT_LT(compare(render(one, cam1, test_tf()), reference(one.grids()[0], cam1, test_tf()), "lone inverted tet"),
              1e-3);
}

TEST(StressRenderMesh, UnmergedDuplicateVerticesMatchTheReference) {
    // Two blocks that touch along x = 1 through copies of the shared vertices, in one grid:
    // the shared plane is two boundary faces at one depth (exit one, enter the other).
    const Grid a = wavy_tets({4, 4, 4});
    Grid b = a;
    for (auto& p : b.positions) p.x += 1.0;
    std::vector<glm::dvec3> pos = a.positions;
    pos.insert(pos.end(), b.positions.begin(), b.positions.end());
    CellArrays cells;
    const Index n = a.n_vertices();
    const Grid* halves[] = {&a, &b};
    for (const Grid* g : halves)
        for (Index c = 0; c < g->topology.n_cells(); ++c) {
            const auto cv = g->topology.cell_vertices(CellHandle(c));
            const Index k = g == &a ? 0 : n;
            cells.add(CellType::tetrahedron, {cv[0] + k, cv[1] + k, cv[2] + k, cv[3] + k});
        }
    Grid both("two halves", pos, std::move(cells));
    std::vector<double> v;
    for (const auto& p : both.positions) v.push_back(wavy(p));
    both.vertex_properties.add("density", v);
    Scene scene;
    scene.add(both);
    for (auto [az, el] : {std::pair{90.0, 0.0}, std::pair{70.0, 25.0}}) {
        const Camera cam = view(scene, az, el);
        EXPECT_LT(compare(render(scene, cam, test_tf()), reference(both, cam, test_tf()), "unmerged halves"), 1e-3);
    }
}

TEST(StressRenderMesh, ThousandsOfFacesOverOnePixel) {
    // One column of 3000 hexahedra along z, 1e-3 thick, seen down the column: 3001
    // fragments on every covered pixel. A constant value 0.5 with extinction 100 over a
    // length 3: alpha = 1 - exp(-300) = 1 (to 1e-7); with extinction 0.5: 1 - exp(-1.5) to
    // 1e-6; x-ray: exactly 3 (float, 1e-4).
    const Index layers = 3000;
    std::vector<glm::dvec3> p;
    for (Index k = 0; k <= layers; ++k)
        for (Index j = 0; j < 2; ++j)
            for (Index i = 0; i < 2; ++i) p.push_back({double(i), double(j), 1e-3 * k});
    Grid column = make_curvilinear_grid("column", {2, 2, layers + 1}, std::move(p));
    column.vertex_properties.add("density", std::vector<double>(column.n_vertices(), 0.5));
    Scene scene;
    scene.add(std::move(column));
    Camera cam;
    cam.centre = {0.5, 0.5, 1.5};
    cam.eye = {0.5, 0.5, 10.0};
    cam.width = cam.height = 16;
    cam.ortho_height = 1.6;  // the column covers the central 10 x 10 pixels
    Renderer r(scene, {});
    for (double sigma : {100.0, 0.5}) {
        Image im;
        const FrameStats st = r.render(cam, TransferFunction("density", {{0.0, {1, 1, 1}}}, {{0.0, sigma}}),
                                       exact_options(), im);
        EXPECT_EQ(st.fragments, 100u * (layers + 1));
        EXPECT_EQ(nonfinite_pixels(im), 0u);
        EXPECT_NEAR(im.pixel(8, 8)[3], 1.0 - std::exp(-3.0 * sigma), 1e-6) << sigma;
        EXPECT_NEAR(im.pixel(3, 12)[3], 1.0 - std::exp(-3.0 * sigma), 1e-6) << sigma;
        EXPECT_EQ(im.pixel(2, 2)[3], 0.0f);
    }
    XrayImage x;
    r.render_xray(cam, {0.0, 0.5}, exact_options(), x);
    EXPECT_NEAR(x.value[8 * 16 + 8], 3.0, 1e-4);
}
