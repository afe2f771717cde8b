// SPDX-License-Identifier: MIT
// The two ways a frame sets up its triangles (render/src/projection.cpp): kept for every
// drawn triangle, or each face set up again in every tile it covers (scenes beyond
// RenderOptions::max_stored_setup_bytes). They must give the same bits, with several grids,
// walls, decimation masks, near-plane clipping and caps, colour and x-ray.
#include <glm/geometric.hpp>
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

RenderOptions per_tile() {
    RenderOptions o;
    o.max_stored_setup_bytes = 0;  // nothing fits: every face is set up in its tiles
    return o;
}

/// Renders colour with both set-ups; expects identical images and counts.
void expect_same_colour(Renderer& r, const Camera& cam, const TransferFunction& tf, RenderOptions stored = {}) {
    Image a, b;
    RenderOptions tiled = per_tile();
    tiled.overlap = stored.overlap;
    const FrameStats sa = r.render(cam, tf, stored, a);
    const FrameStats sb = r.render(cam, tf, tiled, b);
    EXPECT_TRUE(sa.setups_stored);
    EXPECT_FALSE(sb.setups_stored);
    EXPECT_TRUE(same_bits(a.rgba, b.rgba));
    EXPECT_EQ(sa.fragments, sb.fragments);
    EXPECT_EQ(sa.faces_drawn, sb.faces_drawn);
    EXPECT_EQ(sa.triangles_drawn, sb.triangles_drawn);
    EXPECT_EQ(sa.faces_clipped, sb.faces_clipped);
    EXPECT_EQ(sa.cap_triangles, sb.cap_triangles);
    EXPECT_EQ(sa.max_pixel_fragments, sb.max_pixel_fragments);
    EXPECT_GT(sa.fragments, 1000u);
}

const TransferFunction& fin_tf() {
    static const TransferFunction tf = read_transfer_function(data + "/bluntfin_density_tf.json");
    return tf;
}

}  // namespace

TEST(RenderTileSetup, BluntFinWithWallsAndDecimation) {
    Scene scene = load(data + "/bluntfinxyz.bin+" + data + "/bluntfinq.bin");
    RenderSetup setup;
    setup.walls = {block_wall_faces(scene.grids()[0], "k=1")};
    Renderer r(scene, setup);
    const Camera cam = orbit_camera(scene.grid_bounds(), 40.0, 25.0, 1.2, 200, 150);
    expect_same_colour(r, cam, fin_tf());
    const Mask m = decimate(scene.grids()[0], "density", feature_boundaries(make_histogram(scene, "density"), 4));
    r.set_face_active(0, m.face_active);
    expect_same_colour(r, cam, fin_tf());
}

TEST(RenderTileSetup, TetrahedraSeenFromInsideClipAndCap) {
    Scene hex = load(data + "/bluntfinxyz.bin+" + data + "/bluntfinq.bin");
    Scene scene;
    scene.add(split_to_tetrahedra(hex.grids()[0]));
    Renderer r(scene, RenderSetup{});
    const Bounds b = scene.grid_bounds();
    Camera cam = orbit_camera(b, 30.0, 20.0, 1.0, 160, 120, Projection::perspective, 70.0);
    cam.eye = 0.5 * (b.min + b.max);  // inside the grid: faces cross the near plane, caps
    cam.centre = b.max;
    const FrameStats probe = [&] {
        Image img;
        return r.render(cam, fin_tf(), RenderOptions{}, img);
    }();
    ASSERT_GT(probe.faces_clipped, 0u);
    ASSERT_GT(probe.cap_triangles, 0u);
    expect_same_colour(r, cam, fin_tf());
}

TEST(RenderTileSetup, OverlappingGridsEveryRule) {
    Scene scene = load(data + "/multi-bin.xyz+" + data + "/multi-bin.q");
    ASSERT_GE(scene.size(), 2u);
    Renderer r(scene, RenderSetup{});
    const Camera cam = orbit_camera(scene.grid_bounds(), 20.0, 30.0, 1.0, 128, 128);
    for (OverlapRule rule : {OverlapRule::average, OverlapRule::sum, OverlapRule::priority}) {
        RenderOptions o;
        o.overlap = rule;
        expect_same_colour(r, cam, fin_tf(), o);
    }
}

TEST(RenderTileSetup, XrayTwoRamps) {
    Scene scene = load(data + "/bluntfinxyz.bin+" + data + "/bluntfinq.bin");
    Renderer r(scene, RenderSetup{});
    const Camera cam = orbit_camera(scene.grid_bounds(), 70.0, 10.0, 1.0, 128, 96);
    const XrayRamp ramps[2] = {{1.0, 5.0}, {1.0, 0.19}};
    XrayImage a[2], b[2];
    r.render_xray(cam, ramps, RenderOptions{}, a);
    r.render_xray(cam, ramps, per_tile(), b);
    for (int k = 0; k < 2; ++k) EXPECT_TRUE(same_bits(a[k].value, b[k].value)) << k;
}

// A scene whose faces all have as many triangles (hexahedra: two) finds a face's triangles
// without offsets (SceneCache::tris_per_face); one surface triangle more, out of view, makes
// the counts differ and the offsets come back. Both set-ups must draw the same in both.
TEST(RenderTileSetup, FacesOfEqualTriangleCountsDrawAsWithOffsets) {
    Scene uniform = load(data + "/bluntfinxyz.bin+" + data + "/bluntfinq.bin");
    Scene mixed = load(data + "/bluntfinxyz.bin+" + data + "/bluntfinq.bin");
    const Bounds box = uniform.grid_bounds();
    const Camera cam = orbit_camera(box, 40.0, 25.0, 1.2, 200, 150);
    // Beside the box, far off the image to the right, in front of the eye.
    const CameraFrame frame = camera_frame(cam);
    const glm::dvec3 far = cam.centre + 100.0 * glm::length(box.max - box.min) * frame.right;
    Surface off_screen;
    off_screen.name = "off screen";
    off_screen.positions = {far, far + glm::dvec3(1, 0, 0), far + glm::dvec3(0, 1, 0)};
    off_screen.triangles = {{0, 1, 2}};
    mixed.add_surface(off_screen);
    Renderer ru(uniform, RenderSetup{}), rm(mixed, RenderSetup{});
    for (const RenderOptions& o : {RenderOptions{}, per_tile()}) {
        Image a, b;
        const FrameStats sa = ru.render(cam, fin_tf(), o, a);
        const FrameStats sb = rm.render(cam, fin_tf(), o, b);
        EXPECT_TRUE(same_bits(a.rgba, b.rgba));
        EXPECT_EQ(sa.fragments, sb.fragments);
        EXPECT_EQ(sa.faces_drawn, sb.faces_drawn);
        EXPECT_EQ(sa.triangles_drawn, sb.triangles_drawn);
        EXPECT_EQ(sa.culled_outside + 1, sb.culled_outside);
        EXPECT_GT(sa.fragments, 1000u);
    }
}
