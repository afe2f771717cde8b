// SPDX-License-Identifier: MIT
// Kept views (Renderer::keep_views, render_kept_xray): one rasterisation of every face per
// camera, walked under many masks. The images must be render_xray's to the bit, and the
// counts those of a frame that sets faces up per tile, whatever the masks, the empty-space
// skipping, the walls and the overlap rule; views the near plane cuts or past the budget
// are rendered afresh.
#include <gtest/gtest.h>

#include "polyvol/convert/scene_io.hpp"
#include "polyvol/convert/tetrahedralize.hpp"
#include "polyvol/decimate.hpp"
#include "polyvol/render.hpp"
#include "render_fixtures.hpp"

using namespace polyvol;
using polyvol::test::load;
using polyvol::test::same_bits;

namespace {

const std::string data = POLYVOL_DATA_DIR;

Scene bluntfin() { return load(data + "/bluntfinxyz.bin+" + data + "/bluntfinq.bin"); }

const XrayRamp fin_ramps[2] = {{1.0, 5.0}, {1.0, 0.19}};

/// Kept view v against render_xray of its camera: the same bits, and the counts of a
/// frame set up per tile (what a kept view holds). Returns the kept frame's fragments.
std::size_t expect_kept_as_rendered(Renderer& r, const Camera& cam, std::size_t v,
                                    std::span<const XrayRamp> ramps, RenderOptions o = {}, bool kept_view = true) {
    std::vector<XrayImage> live(ramps.size()), kept(ramps.size());
    RenderOptions per_tile = o;
    per_tile.max_stored_setup_bytes = 0;
    r.render_xray(cam, ramps, o, live);  // the default set-up: the image, not the counts
    const FrameStats a = r.render_xray(cam, ramps, per_tile, live);
    std::vector<XrayImage> stored(ramps.size());
    r.render_xray(cam, ramps, o, stored);
    const FrameStats b = r.render_kept_xray(v, ramps, o, kept);
    for (std::size_t k = 0; k < ramps.size(); ++k) {
        EXPECT_TRUE(same_bits(live[k].value, kept[k].value)) << "ramp " << k;
        EXPECT_TRUE(same_bits(stored[k].value, kept[k].value)) << "ramp " << k;
    }
    EXPECT_EQ(a.faces, b.faces);
    EXPECT_EQ(a.faces_drawn, b.faces_drawn);
    EXPECT_EQ(a.culled_inactive, b.culled_inactive);
    EXPECT_EQ(a.culled_empty, b.culled_empty);
    EXPECT_EQ(a.culled_no_pixel, b.culled_no_pixel);
    EXPECT_EQ(a.culled_behind, b.culled_behind);
    EXPECT_EQ(a.culled_outside, b.culled_outside);
    EXPECT_EQ(a.triangles_drawn, b.triangles_drawn);
    EXPECT_EQ(a.fragments, b.fragments);
    EXPECT_EQ(a.max_pixel_fragments, b.max_pixel_fragments);
    EXPECT_EQ(a.tiles, b.tiles);
    EXPECT_LE(a.tiles_empty, b.tiles_empty);  // a kept view counts the tiles no fragment reaches
    EXPECT_EQ(a.segments, b.segments);
    EXPECT_EQ(a.segments_transparent, b.segments_transparent);
    EXPECT_EQ(a.rays_terminated, b.rays_terminated);
    if (kept_view) {
        EXPECT_FALSE(b.setups_stored);  // else a frame of its own, set-ups stored
    }
    return b.fragments;
}

}  // namespace

TEST(RenderKeptViews, BluntFinUnderMasksWithAndWithoutEmptySpace) {
    Scene scene = bluntfin();
    Renderer r(scene, RenderSetup{});
    const Bounds bounds = scene.grid_bounds();
    const Camera cams[3] = {error_view_camera(bounds, {0.3, 1.0, 0.2}, 96), error_view_camera(bounds, {1.0, 0.2, 0.0}, 80),
                            orbit_camera(bounds, 40.0, 25.0, 1.2, 120, 72)};
    ASSERT_EQ(r.keep_views(cams, std::size_t{1} << 30), 3u);
    EXPECT_EQ(r.kept_view_count(), 3u);
    EXPECT_GT(r.kept_view_bytes(), 16u * 10000);
    const Grid& g = scene.grids()[0];
    const Histogram h = make_histogram(scene, "density");
    const Mask masks[] = {decimate(g, "density", feature_boundaries(h, 4)),
                          decimate(g, "density", uniform_range_boundaries(h.min, h.max, 8)),
                          decimate(g, "density", feature_boundaries(h, 12))};
    RenderOptions no_skip;
    no_skip.skip_empty = false;
    for (std::size_t v = 0; v < 3; ++v) {
        r.set_face_active(0, {});
        const std::size_t full = expect_kept_as_rendered(r, cams[v], v, fin_ramps);
        EXPECT_GT(full, 10000u);
        expect_kept_as_rendered(r, cams[v], v, fin_ramps, no_skip);
        for (const Mask& m : masks) {
            r.set_face_active(0, m.face_active);
            const std::size_t fewer = expect_kept_as_rendered(r, cams[v], v, fin_ramps);
            EXPECT_LT(fewer, full);
            expect_kept_as_rendered(r, cams[v], v, std::span(fin_ramps, 1), no_skip);
        }
        // Without empty-space skipping twice in a row under two masks: the counts follow the mask.
        for (const Mask& m : masks) {
            r.set_face_active(0, m.face_active);
            expect_kept_as_rendered(r, cams[v], v, fin_ramps, no_skip);
        }
    }
}

TEST(RenderKeptViews, WallsEndTheRayInAKeptView) {
    Scene scene = bluntfin();
    RenderSetup setup;
    setup.walls = {block_wall_faces(scene.grids()[0], "k=1")};
    Renderer r(scene, setup);
    const Camera cam[1] = {orbit_camera(scene.grid_bounds(), 200.0, -30.0, 1.0, 100, 90)};
    ASSERT_EQ(r.keep_views(cam, std::size_t{1} << 30), 1u);
    const Mask m = decimate(scene.grids()[0], "density", feature_boundaries(make_histogram(scene, "density"), 4));
    r.set_face_active(0, m.face_active);
    expect_kept_as_rendered(r, cam[0], 0, fin_ramps);
    std::vector<XrayImage> img(2);
    EXPECT_GT(r.render_kept_xray(0, fin_ramps, RenderOptions{}, img).rays_terminated, 100u);
}

TEST(RenderKeptViews, OverlappingGridsEveryRule) {
    Scene scene = load(data + "/multi-bin.xyz+" + data + "/multi-bin.q");
    ASSERT_GE(scene.size(), 2u);
    Renderer r(scene, RenderSetup{});
    const Camera cam[1] = {orbit_camera(scene.grid_bounds(), 20.0, 30.0, 1.0, 100, 100)};
    ASSERT_EQ(r.keep_views(cam, std::size_t{1} << 30), 1u);
    const Histogram h = make_histogram(scene, "density");
    const std::vector<double> bounds = uniform_range_boundaries(h.min, h.max, 6);
    for (std::size_t g = 0; g < scene.size(); ++g)
        r.set_face_active(g, decimate(scene.grids()[g], "density", bounds).face_active);
    // A ramp that is 0 on the lower half of the range: cells there are empty, and the
    // walks of summed and prioritised grids skip their spans (segments_transparent).
    const XrayRamp upper[1] = {{0.5 * (h.min + h.max), h.max}};
    for (OverlapRule rule : {OverlapRule::average, OverlapRule::sum, OverlapRule::priority}) {
        RenderOptions o;
        o.overlap = rule;
        expect_kept_as_rendered(r, cam[0], 0, fin_ramps, o);
        expect_kept_as_rendered(r, cam[0], 0, upper, o);
    }
    RenderOptions sum;
    sum.overlap = OverlapRule::sum;
    std::vector<XrayImage> img(1);
    EXPECT_GT(r.render_kept_xray(0, upper, sum, img).segments_transparent, 1000u);
}

TEST(RenderKeptViews, ViewsTheNearPlaneCutsOrPastTheBudgetAreRenderedAfresh) {
    Scene hex = bluntfin();
    Grid tets = split_to_tetrahedra(hex.grids()[0]);
    tets.topology.build_vertex_neighbours();
    Scene scene;
    scene.add(std::move(tets));
    Renderer r(scene, RenderSetup{});
    const Bounds b = scene.grid_bounds();
    Camera inside = orbit_camera(b, 30.0, 20.0, 1.0, 64, 48, Projection::perspective, 70.0);
    inside.eye = 0.5 * (b.min + b.max);
    inside.centre = b.max;
    const Camera cams[2] = {inside, error_view_camera(b, {0.0, 1.0, 0.0}, 64)};
    EXPECT_EQ(r.keep_views(cams, std::size_t{1} << 30), 1u);  // the outside view only
    const Mask m = decimate(scene.grids()[0], "density", feature_boundaries(make_histogram(scene, "density"), 4));
    r.set_face_active(0, m.face_active);
    std::vector<XrayImage> live(2), kept(2);
    r.render_xray(inside, fin_ramps, RenderOptions{}, live);
    const FrameStats s = r.render_kept_xray(0, fin_ramps, RenderOptions{}, kept);
    EXPECT_GT(s.cap_triangles, 0u);  // rendered as a frame: caps and all
    for (int k = 0; k < 2; ++k) EXPECT_TRUE(same_bits(live[k].value, kept[k].value));
    expect_kept_as_rendered(r, cams[1], 1, fin_ramps);

    const std::uint64_t id = r.kept_views_id();
    EXPECT_EQ(r.keep_views(std::span(cams + 1, 1), 1000), 0u);  // 1,000 bytes hold no view
    EXPECT_NE(r.kept_views_id(), id);
    EXPECT_EQ(r.kept_view_bytes(), 0u);
    expect_kept_as_rendered(r, cams[1], 0, fin_ramps, {}, false);
    EXPECT_THROW(r.render_kept_xray(1, fin_ramps, RenderOptions{}, kept), Error);
    EXPECT_THROW(r.render_kept_xray(0, fin_ramps, RenderOptions{}, std::span(kept.data(), 1)), Error);
    r.keep_views({}, 0);
    EXPECT_EQ(r.kept_view_count(), 0u);
}

TEST(RenderKeptViews, TheMetricMeasuresAlikeFromKeptViews) {
    Scene scene = bluntfin();
    Renderer r(scene, RenderSetup{});
    XrayErrorOptions o;
    o.ramps = {fin_ramps[0], fin_ramps[1]};
    o.size = 64;
    o.views = 6;
    XrayErrorMetric metric(r, scene.grid_bounds(), o);
    const Mask m = decimate(scene.grids()[0], "density", feature_boundaries(make_histogram(scene, "density"), 4));
    r.set_face_active(0, m.face_active);
    std::vector<XrayImage> live, kept;
    const XrayError a = metric.measure(r, &live);
    EXPECT_EQ(metric.keep_views(r, std::size_t{1} << 30), 6u);
    const XrayError b = metric.measure(r, &kept);
    EXPECT_GT(a.error, 0.0);
    EXPECT_EQ(a.error, b.error);
    EXPECT_EQ(a.max_view_error, b.max_view_error);
    ASSERT_EQ(live.size(), kept.size());
    for (std::size_t i = 0; i < live.size(); ++i) EXPECT_TRUE(same_bits(live[i].value, kept[i].value)) << i;
    // Another keep_views on the renderer: the metric renders afresh, with the same result.
    const Camera other[1] = {orbit_camera(scene.grid_bounds(), 10.0, 10.0, 1.0, 32, 32)};
    r.keep_views(other, std::size_t{1} << 30);
    EXPECT_EQ(metric.measure(r).error, a.error);
    // Kept by the constructor: the reference rendered from the kept views is the same.
    r.set_face_active(0, {});
    XrayErrorOptions keeping = o;
    keeping.keep_view_bytes = std::size_t{1} << 30;
    XrayErrorMetric kept_metric(r, scene.grid_bounds(), keeping);
    EXPECT_TRUE(kept_metric.views_kept_in(r));
    EXPECT_FALSE(metric.views_kept_in(r));
    ASSERT_EQ(kept_metric.reference().size(), metric.reference().size());
    for (std::size_t i = 0; i < metric.reference().size(); ++i)
        EXPECT_TRUE(same_bits(kept_metric.reference()[i].value, metric.reference()[i].value)) << i;
    r.set_face_active(0, m.face_active);
    EXPECT_EQ(kept_metric.measure(r).error, a.error);
    // Without SSIM: the same MSE, SSIM left at 1.
    XrayErrorOptions mse_only = o;
    mse_only.ssim = false;
    r.set_face_active(0, {});
    XrayErrorMetric fast(r, scene.grid_bounds(), mse_only);
    r.set_face_active(0, m.face_active);
    const XrayError c = fast.measure(r);
    EXPECT_EQ(c.error, a.error);
    ASSERT_EQ(c.views.size(), a.views.size());
    for (std::size_t i = 0; i < c.views.size(); ++i) {
        EXPECT_EQ(c.views[i].pair.mse, a.views[i].pair.mse);
        EXPECT_EQ(c.views[i].pair.ssim, 1.0);
    }
    EXPECT_LT(a.views[0].pair.ssim, 1.0);
}
