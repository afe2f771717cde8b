// SPDX-License-Identifier: MIT
// Face footprints (Renderer::face_footprint, count_frame): one rasterisation of every face at
// a camera, from which any masks and transfer function give the faces a colour frame draws
// and its fragments without rendering it. The counts must be the frame's, exactly.
#include <gtest/gtest.h>

#include "polyvol/convert/scene_io.hpp"
#include "polyvol/convert/tetrahedralize.hpp"
#include "polyvol/decimate.hpp"
#include "polyvol/render.hpp"
#include "render_fixtures.hpp"

using namespace polyvol;
using polyvol::test::load;

namespace {

const std::string data = POLYVOL_DATA_DIR;

Scene bluntfin() { return load(data + "/bluntfinxyz.bin+" + data + "/bluntfinq.bin"); }

/// count_frame against the frame render() draws. Returns the frame's stats.
FrameStats expect_counted_as_rendered(Renderer& r, const FaceFootprint& fp, const TransferFunction& tf,
                                      const RenderOptions& o = {}) {
    const FrameCounts counted = r.count_frame(fp, tf, o);
    Image img;
    const FrameStats st = r.render(fp.camera, tf, o, img);
    EXPECT_EQ(counted.faces_drawn, st.faces_drawn);
    EXPECT_EQ(counted.fragments, st.fragments);
    return st;
}

}  // namespace

TEST(RenderFootprint, CountsWhatAFrameDrawsUnderMasksAndEmptySpace) {
    Scene scene = bluntfin();
    Renderer r(scene, RenderSetup{});
    const TransferFunction tf = read_transfer_function(data + "/bluntfin_density_tf.json");
    const Bounds b = scene.grid_bounds();
    const Camera cams[3] = {orbit_camera(b, 30.0, 20.0, 1.0, 120, 72),
                            orbit_camera(b, 200.0, -35.0, 1.7, 96, 96),  // zoomed: faces off the image
                            orbit_camera(b, 60.0, 10.0, 1.0, 80, 64, Projection::perspective, 40.0)};
    const Grid& g = scene.grids()[0];
    const Histogram h = make_histogram(scene, "density");
    const Mask masks[] = {decimate(g, "density", feature_boundaries(h, 4)),
                          decimate(g, "density", uniform_range_boundaries(h.min, h.max, 8))};
    RenderOptions no_skip;
    no_skip.skip_empty = false;
    for (const Camera& cam : cams) {
        r.set_face_active(0, {});
        const FaceFootprint fp = r.face_footprint(cam);
        ASSERT_EQ(fp.fragments.size(), r.n_faces());
        ASSERT_EQ(fp.drawn.size(), r.n_faces());
        const FrameStats full = expect_counted_as_rendered(r, fp, tf);
        EXPECT_GT(full.culled_empty, 1000u);  // the free stream is transparent: empty space counts
        EXPECT_GT(full.fragments, 10000u);
        expect_counted_as_rendered(r, fp, tf, no_skip);
        for (const Mask& m : masks) {
            r.set_face_active(0, m.face_active);
            const FrameStats fewer = expect_counted_as_rendered(r, fp, tf);
            EXPECT_LT(fewer.fragments, full.fragments);
            expect_counted_as_rendered(r, fp, tf, no_skip);
        }
    }
    r.set_face_active(0, {});
    const FrameStats zoomed = expect_counted_as_rendered(r, r.face_footprint(cams[1]), tf);
    EXPECT_GT(zoomed.culled_outside, 0u);
}

TEST(RenderFootprint, OverlappingGridsEveryRule) {
    Scene scene = load(data + "/multi-bin.xyz+" + data + "/multi-bin.q");
    ASSERT_GE(scene.size(), 2u);
    Renderer r(scene, RenderSetup{});
    const Histogram h = make_histogram(scene, "density");
    // Transparent on the lower half of the range.
    const double mid = 0.5 * (h.min + h.max);
    const TransferFunction tf("density", {{h.min, {0.2, 0.4, 0.9}}, {h.max, {1.0, 0.3, 0.1}}},
                              {{h.min, 0.0}, {mid, 0.0}, {h.max, 4.0}});
    const FaceFootprint fp = r.face_footprint(orbit_camera(scene.grid_bounds(), 20.0, 30.0, 1.0, 100, 100));
    const std::vector<double> bounds = uniform_range_boundaries(h.min, h.max, 6);
    for (std::size_t g = 0; g < scene.size(); ++g)
        r.set_face_active(g, decimate(scene.grids()[g], "density", bounds).face_active);
    for (OverlapRule rule : {OverlapRule::average, OverlapRule::sum, OverlapRule::priority}) {
        RenderOptions o;
        o.overlap = rule;
        const FrameStats st = expect_counted_as_rendered(r, fp, tf, o);
        EXPECT_GT(st.fragments, 1000u);
        if (rule != OverlapRule::average) {
            EXPECT_GT(st.culled_empty, 0u);
        }
    }
}

TEST(RenderFootprint, RefusesAViewThatClipsFacesAndAFootprintOfAnotherScene) {
    Scene scene = bluntfin();
    Renderer r(scene, RenderSetup{});
    const Bounds b = scene.grid_bounds();
    Camera inside = orbit_camera(b, 30.0, 20.0, 1.0, 64, 48, Projection::perspective, 70.0);
    inside.eye = 0.5 * (b.min + b.max);
    inside.centre = b.max;
    EXPECT_THROW(r.face_footprint(inside), Error);
    FaceFootprint fp = r.face_footprint(orbit_camera(b, 30.0, 20.0, 1.0, 32, 32));
    fp.drawn.pop_back();
    const TransferFunction tf = read_transfer_function(data + "/bluntfin_density_tf.json");
    EXPECT_THROW(r.count_frame(fp, tf, RenderOptions{}), Error);
}
