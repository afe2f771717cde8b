// SPDX-License-Identifier: MIT
// The compositor's pixel lanes (render/src/composite.cpp, RenderOptions::pixel_lanes): 4
// pixels at once (AVX2) or one at a time must give the same bits and the same counts, on scenes that take every path of the walk: walls, a decimation mask, empty-space
// skipping on and off, early termination, perspective from inside the grid (clipping and
// caps), missing data (NaN), a transfer function of more than 16 knots, and image widths that
// leave lanes empty at the edge.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "polyvol/convert/scene_io.hpp"
#include "polyvol/convert/tetrahedralize.hpp"
#include "polyvol/decimate.hpp"
#include "polyvol/render.hpp"

using namespace polyvol;

namespace {

const std::string data = POLYVOL_DATA_DIR;

Scene bluntfin() {
    const std::string specs[1] = {data + "/bluntfinxyz.bin+" + data + "/bluntfinq.bin"};
    return load_scene(specs);
}

const TransferFunction& fin_tf() {
    static const TransferFunction tf = read_transfer_function(data + "/bluntfin_density_tf.json");
    return tf;
}

/// A transfer function with knots on some of `values` themselves (a sample lands exactly on
/// a knot), extinction everywhere (also below the first knot, where NaN would look up).
TransferFunction knots_on_values(std::vector<double> values, std::size_t n) {
    std::sort(values.begin(), values.end());
    values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
    values.erase(std::unique(values.begin(), values.end()), values.end());
    std::vector<ColorPoint> colour;
    std::vector<OpacityPoint> opacity;
    for (std::size_t i = 0; i < n; ++i) {
        const double v = values[(i + 1) * values.size() / (n + 2)];
        colour.push_back({v, {double(i % 5) / 4.0, 1.0 - double(i % 3) / 2.0, double(i % 2)}});
        opacity.push_back({v, 0.2 + double(i % 4) * 0.3});
    }
    return TransferFunction("density", colour, opacity);
}

/// Renders colour with 1 and 4 lanes; expects the same bits and counts.
void expect_same_every_width(Renderer& r, const Camera& cam, const TransferFunction& tf, RenderOptions o = {}) {
    Image one;
    o.pixel_lanes = 1;
    const FrameStats s1 = r.render(cam, tf, o, one);
    EXPECT_GT(s1.segments, 1000u);
    for (int lanes : {4}) {
        SCOPED_TRACE(lanes);
        Image img;
        o.pixel_lanes = lanes;
        const FrameStats s = r.render(cam, tf, o, img);
        ASSERT_EQ(img.rgba.size(), one.rgba.size());
        EXPECT_EQ(std::memcmp(img.rgba.data(), one.rgba.data(), one.rgba.size() * sizeof(float)), 0);
        EXPECT_EQ(s.fragments, s1.fragments);
        EXPECT_EQ(s.segments, s1.segments);
        EXPECT_EQ(s.segments_transparent, s1.segments_transparent);
        EXPECT_EQ(s.rays_terminated, s1.rays_terminated);
        EXPECT_EQ(s.max_pixel_fragments, s1.max_pixel_fragments);
    }
}

}  // namespace

TEST(RenderPixelLanes, BluntFinWithWallsDecimationAndTermination) {
    Scene scene = bluntfin();
    RenderSetup setup;
    setup.walls = {block_wall_faces(scene.grids()[0], "k=1")};
    Renderer r(scene, setup);
    // 203 x 151: neither a multiple of 4 nor of 2, so the last lanes of a row are empty.
    const Camera cam = orbit_camera(scene.grid_bounds(), 40.0, 25.0, 1.2, 203, 151);
    expect_same_every_width(r, cam, fin_tf());
    RenderOptions no_skip;
    no_skip.skip_empty = false;
    expect_same_every_width(r, cam, fin_tf(), no_skip);
    RenderOptions early;
    early.termination_opacity = 0.3;  // many rays end inside the grid
    Image probe;
    ASSERT_GT(r.render(cam, fin_tf(), early, probe).rays_terminated, 1000u);
    expect_same_every_width(r, cam, fin_tf(), early);
    const Mask m = decimate(scene.grids()[0], "density", feature_boundaries(make_histogram(scene, "density"), 4));
    r.set_face_active(0, m.face_active);
    expect_same_every_width(r, cam, fin_tf());
}

TEST(RenderPixelLanes, TetrahedraFromInsideWithMissingData) {
    Scene hex = bluntfin();
    Scene scene;
    Grid tets = split_to_tetrahedra(hex.grids()[0]);
    std::vector<double> d = tets.vertex_properties.get<double>("density");
    for (std::size_t v = 0; v < d.size(); v += 97) d[v] = std::numeric_limits<double>::quiet_NaN();
    tets.vertex_properties.add<double>("density", std::move(d));
    scene.add(std::move(tets));
    Renderer r(scene, RenderSetup{});
    const Bounds b = scene.grid_bounds();
    Camera cam = orbit_camera(b, 30.0, 20.0, 1.0, 161, 121, Projection::perspective, 70.0);
    cam.eye = 0.5 * (b.min + b.max);  // inside the grid: faces cross the near plane, caps
    cam.centre = b.max;
    Image probe;
    const FrameStats s = r.render(cam, fin_tf(), RenderOptions{}, probe);
    ASSERT_GT(s.cap_triangles, 0u);
    ASSERT_GT(s.segments_transparent, 0u);  // the NaN spans
    expect_same_every_width(r, cam, fin_tf());
    // Knots on data values, extinction below the first knot too: a NaN span integrated by
    // mistake, or a knot taken on the wrong side, changes the image.
    expect_same_every_width(r, cam, knots_on_values(scene.grids()[0].vertex_properties.get<double>("density"), 9));
}

TEST(RenderPixelLanes, CellDataWhoseValueChangesAcrossEachFace) {
    // Constant per cell: a fragment's front and back values differ, so the sample behind a
    // face is taken again.
    Scene hex = bluntfin();
    Grid tets = split_to_tetrahedra(hex.grids()[0]);
    const std::vector<double>& d = tets.vertex_properties.get<double>("density");
    std::vector<double> per_cell(tets.topology.n_cells());
    for (std::size_t c = 0; c < per_cell.size(); ++c) {
        double sum = 0.0;
        const auto cv = tets.topology.cell_vertices(CellHandle(static_cast<Index>(c)));
        for (Index v : cv) sum += d[v];
        per_cell[c] = sum / static_cast<double>(cv.size());
    }
    const TransferFunction on_cell_values = knots_on_values(per_cell, 9);
    tets.cell_properties.add<double>("density", std::move(per_cell));
    tets.vertex_properties.remove("density");
    Scene scene;
    scene.add(std::move(tets));
    RenderSetup setup;
    setup.field = "density";
    setup.cell_data = CellData::constant_per_cell;
    Renderer r(scene, setup);
    const Camera cam = orbit_camera(scene.grid_bounds(), 35.0, 25.0, 1.1, 142, 107);
    expect_same_every_width(r, cam, fin_tf());
    // Samples exactly on knots (a cell's value is one): each is in the piece the knot starts.
    expect_same_every_width(r, cam, on_cell_values);
}

TEST(RenderPixelLanes, ATransferFunctionOfManyKnots) {
    // 24 colour and 20 opacity points: more knots than the lanes count at once.
    std::vector<ColorPoint> colour;
    for (int i = 0; i < 24; ++i)
        colour.push_back({0.2 + 0.05 * i, {0.04 * i, 1.0 - 0.04 * i, (i % 3) * 0.4}});
    std::vector<OpacityPoint> opacity;
    for (int i = 0; i < 20; ++i) opacity.push_back({0.25 + 0.06 * i, (i % 4) * 0.5});
    const TransferFunction tf("density", colour, opacity);
    ASSERT_GT(tf.knots().size(), 16u);
    Scene scene = bluntfin();
    Renderer r(scene, RenderSetup{});
    const Camera cam = orbit_camera(scene.grid_bounds(), 60.0, 15.0, 1.0, 130, 97);
    expect_same_every_width(r, cam, tf);
}

TEST(RenderPixelLanes, AnImpossibleWidthIsRefused) {
    Scene scene = bluntfin();
    Renderer r(scene, RenderSetup{});
    const Camera cam = orbit_camera(scene.grid_bounds(), 60.0, 15.0, 1.0, 16, 16);
    RenderOptions o;
    o.pixel_lanes = 2;
    Image img;
    EXPECT_THROW(r.render(cam, fin_tf(), o, img), Error);
}
