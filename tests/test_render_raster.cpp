// SPDX-License-Identifier: MIT
// Rasterisation: no cracks or double counting where rays run along faces or through edges
// and vertices; culling statistics; masks; the same image whatever the thread count.
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include "polyvol/convert/tetrahedralize.hpp"
#include "polyvol/render.hpp"
#include "render_reference.hpp"

using namespace polyvol;

namespace {

/// A regular block of unit cells over [0, 4]^3, constant field.
Grid unit_block(double value = 0.5) {
    return test::make_block({5, 5, 5}, {0, 0, 0}, {4, 4, 4}, 0.0, [=](const glm::dvec3&) { return value; });
}

/// Looks down -z with grid vertices exactly on pixel centres: 33 pixels, 4 per unit, so
/// x = 0 .. 4 lands on pixel centres 8.5 .. 24.5.
Camera aligned_camera() {
    Camera c;
    c.eye = {2, 2, 20};
    c.centre = {2, 2, 0};
    c.up = {0, 1, 0};
    c.width = c.height = 33;
    c.ortho_height = 33.0 / 4.0;
    return c;
}

const TransferFunction constant_tf("density", {{0.0, {1.0, 0.5, 0.25}}}, {{0.0, 0.3}});

}  // namespace

TEST(RenderRaster, AxisAlignedRegularGridsHaveNoCracks) {
    // Rays through vertices, along edges and inside faces of the grid: every pixel whose
    // centre is strictly inside the footprint sees exactly 4 units of medium.
    const double want = 1.0 - std::exp(-0.3 * 4.0);
    for (bool tets : {false, true}) {
        Scene scene;
        scene.add(tets ? split_to_tetrahedra(unit_block()) : unit_block());
        Renderer r(scene, {});
        RenderOptions o;
        o.termination_opacity = 1.0;
        Image im;
        const FrameStats st = r.render(aligned_camera(), constant_tf, o, im);
        EXPECT_GT(st.culled_no_pixel, 0u);  // faces seen edge-on
        int full = 0;
        for (int y = 0; y < 33; ++y)
            for (int x = 0; x < 33; ++x) {
                const float a = im.pixel(x, y)[3];
                if (x > 8 && x < 24 && y > 8 && y < 24) {
                    EXPECT_NEAR(a, want, 1e-6) << "tets " << tets << " pixel " << x << "," << y;
                } else if (x >= 8 && x <= 24 && y >= 8 && y <= 24) {
                    // On the silhouette: the front and back faces agree, all or nothing.
                    EXPECT_TRUE(std::abs(a - want) < 1e-6 || a == 0.0f) << x << "," << y << " " << a;
                } else {
                    EXPECT_EQ(a, 0.0f);
                }
                full += std::abs(a - want) < 1e-6;
            }
        // The half-open fill rule takes exactly one of the two silhouette rows and columns.
        EXPECT_EQ(full, 16 * 16) << "tets " << tets;
        if (!tets) {
            EXPECT_EQ(st.fragments, 16u * 16u * 5u);  // one per pixel per layer of quads
        }
    }
}

TEST(RenderRaster, DiagonalViewsMatchTheRayLengthThroughTheBox) {
    // Rays along the body diagonal run through many vertices and edges at once.
    Scene scene;
    scene.add(split_to_tetrahedra(unit_block()));
    Renderer r(scene, {});
    RenderOptions o;
    o.termination_opacity = 1.0;
    for (auto [az, el] : {std::pair{45.0, 35.26438968275466}, std::pair{0.0, 45.0}, std::pair{45.0, 0.0}}) {
        const Camera cam = orbit_camera(scene.grids()[0].bounds(), az, el, 1.0, 41, 41);
        Image im;
        r.render(cam, constant_tf, o, im);
        const CameraFrame f = camera_frame(cam);
        double worst = 0.0;
        for (int y = 0; y < 41; ++y)
            for (int x = 0; x < 41; ++x) {
                glm::dvec3 org, d;
                f.ray(x + 0.5, y + 0.5, org, d);
                double t0 = -1e30, t1 = 1e30;  // the slab method
                for (int k = 0; k < 3; ++k) {
                    if (d[k] == 0.0) {
                        if (org[k] < 0 || org[k] > 4) t1 = -1;
                        continue;
                    }
                    double a = (0 - org[k]) / d[k], b = (4 - org[k]) / d[k];
                    if (a > b) std::swap(a, b);
                    t0 = std::max(t0, a), t1 = std::min(t1, b);
                }
                const double len = std::max(0.0, t1 - t0);
                if (len < 1e-3) continue;  // grazing the silhouette
                worst = std::max(worst, std::abs(im.pixel(x, y)[3] - (1.0 - std::exp(-0.3 * len))));
            }
        EXPECT_LT(worst, 1e-5) << "az " << az << " el " << el;
    }
}

TEST(RenderRaster, SharedEdgesAndVerticesOfOneSurfaceCoverOnce) {
    // An opaque square [0, 4]^2 as a fan of 8 triangles around (2, 2), whose edges and
    // centre fall on pixel centres: one fragment per covered pixel.
    Surface s;
    s.positions = {{2, 2, 1}, {0, 0, 1}, {2, 0, 1}, {4, 0, 1}, {4, 2, 1}, {4, 4, 1}, {2, 4, 1}, {0, 4, 1}, {0, 2, 1}};
    for (Index i = 1; i <= 8; ++i) s.triangles.push_back({0, i, i % 8 + 1});
    Scene empty;
    empty.add_surface(s);
    RenderSetup setup;
    Renderer r(empty, setup);
    Image im;
    const FrameStats st = r.render(aligned_camera(), constant_tf, {}, im);
    std::size_t covered = 0;
    for (int y = 0; y < 33; ++y)
        for (int x = 0; x < 33; ++x) covered += im.pixel(x, y)[3] == 1.0f;
    EXPECT_EQ(covered, 16u * 16u);
    EXPECT_EQ(st.fragments, covered);
    EXPECT_EQ(st.faces_drawn, 8u);
    // Shaded by the headlight: facing the viewer, full brightness of the wall colour.
    EXPECT_NEAR(im.pixel(16, 16)[0], 0.8f, 1e-6);
}

TEST(RenderRaster, CullStatisticsAddUp) {
    Scene scene;
    scene.add(split_to_tetrahedra(unit_block()));
    Renderer r(scene, {});
    const std::size_t faces = r.n_faces();
    auto sum = [](const FrameStats& s) {
        return s.faces_drawn + s.culled_empty + s.culled_inactive + s.culled_behind + s.culled_outside + s.culled_no_pixel;
    };
    Image im;
    FrameStats st = r.render(orbit_camera(scene.grids()[0].bounds(), 30, 20, 1, 40, 40), constant_tf, {}, im);
    EXPECT_EQ(sum(st), faces);
    EXPECT_EQ(st.faces, faces);
    EXPECT_EQ(st.culled_inactive, 0u);
    EXPECT_GT(st.faces_drawn, faces / 2);

    // Off to the side: everything outside the image.
    Camera away = aligned_camera();
    away.eye += glm::dvec3(100, 0, 0), away.centre += glm::dvec3(100, 0, 0);
    st = r.render(away, constant_tf, {}, im);
    EXPECT_EQ(st.culled_outside, faces);
    EXPECT_EQ(st.fragments, 0u);
    EXPECT_EQ(st.tiles_empty, st.tiles);

    // Far too small: no face covers a pixel centre.
    Camera tiny = aligned_camera();
    tiny.ortho_height = 1e5;
    tiny.centre.x += 0.5 * 1e5 / 33;  // put the grid between pixel centres
    tiny.eye.x = tiny.centre.x;
    st = r.render(tiny, constant_tf, {}, im);
    EXPECT_EQ(st.culled_no_pixel + st.faces_drawn, faces);
    EXPECT_EQ(st.fragments, 0u);

    // The eye inside the block: faces with a vertex behind it are culled as such.
    Camera inside;
    inside.projection = Projection::perspective;
    inside.eye = {2, 2, 2};
    inside.centre = {2, 2, 0};
    inside.width = inside.height = 20;
    st = r.render(inside, constant_tf, {}, im);
    EXPECT_GT(st.culled_behind, 0u);
    EXPECT_EQ(sum(st), faces);

    // The mask.
    std::vector<std::uint8_t> mask(faces, 1);
    for (std::size_t f = 0; f < faces; f += 3) mask[f] = 0;
    r.set_face_active(0, mask);
    st = r.render(orbit_camera(scene.grids()[0].bounds(), 30, 20, 1, 40, 40), constant_tf, {}, im);
    EXPECT_EQ(st.culled_inactive, (faces + 2) / 3);
    EXPECT_EQ(sum(st), faces);
    EXPECT_THROW(r.set_face_active(0, std::vector<std::uint8_t>(3, 1)), Error);
    EXPECT_THROW(r.set_face_active(1, {}), Error);
}

TEST(RenderRaster, DecimatedInteriorFacesKeepALinearFieldsImage) {
    // With a field linear in space, the scalar is linear along every ray, so dropping any
    // interior faces (boundary faces are always kept) leaves the image as it was.
    Scene scene;
    scene.add(split_to_tetrahedra(test::make_block({6, 6, 6}, {0, 0, 0}, {1, 1, 1}, 0.3,
                                                   [](const glm::dvec3& p) { return 0.2 + 0.3 * p.x + 0.2 * p.y + 0.25 * p.z; })));
    const TransferFunction tf("density", {{0.2, {0, 0, 1}}, {0.5, {0, 1, 0}}, {0.9, {1, 0, 0}}},
                              {{0.2, 0.5}, {0.45, 3.0}, {0.6, 0.0}, {0.9, 2.0}});
    Renderer r(scene, {});
    const Camera cam = orbit_camera(scene.grids()[0].bounds(), 37, 23, 1.1, 48, 48);
    RenderOptions o;
    o.termination_opacity = 1.0;
    Image full, decimated;
    const FrameStats a = r.render(cam, tf, o, full);
    const Topology& t = scene.grids()[0].topology;
    std::vector<std::uint8_t> mask(t.n_faces(), 1);
    std::size_t removed = 0;
    for (Index f = 0; f < t.n_faces(); ++f)
        if (!t.is_boundary(FaceHandle(f)) && (f * 2654435761u) % 10 < 6) mask[f] = 0, ++removed;
    r.set_face_active(0, mask);
    const FrameStats b = r.render(cam, tf, o, decimated);
    EXPECT_EQ(b.culled_inactive, removed);
    EXPECT_LT(b.fragments, a.fragments * 6 / 10);
    EXPECT_LT(rms_difference(full, decimated), 1e-5);
}

TEST(RenderRaster, SameImageWhateverTheThreadCount) {
    Scene scene;
    scene.add(split_to_tetrahedra(test::make_block({7, 6, 5}, {0, 0, 0}, {1, 1, 1}, 0.3, [](const glm::dvec3& p) {
        return 0.5 + 0.4 * std::sin(5 * p.x) * std::cos(4 * p.y + p.z);
    })));
    const TransferFunction tf("density", {{0.1, {0, 0, 1}}, {0.9, {1, 0, 0}}}, {{0.1, 0.5}, {0.5, 4.0}, {0.9, 0.2}});
    Renderer r(scene, {});
    const Camera cam = orbit_camera(scene.grids()[0].bounds(), 10, 40, 1, 70, 50, Projection::perspective);
    std::vector<Image> images;
    std::vector<std::size_t> fragments;
    for (int threads : {1, 2, tbb::task_arena::automatic}) {
        tbb::task_arena arena(threads);
        Image im;
        arena.execute([&] { fragments.push_back(r.render(cam, tf, {}, im).fragments); });
        images.push_back(std::move(im));
    }
    for (std::size_t i = 1; i < images.size(); ++i) {
        EXPECT_EQ(fragments[i], fragments[0]);
        ASSERT_EQ(images[i].rgba.size(), images[0].rgba.size());
        EXPECT_EQ(std::memcmp(images[i].rgba.data(), images[0].rgba.data(), images[0].rgba.size() * sizeof(float)), 0);
    }
}

TEST(RenderRaster, NearPlaneAndGuardBandClippingLeaveNoCracks) {
    // A ground plane of 512 triangles, 1000 units wide, seen from 0.5 above it: it passes
    // under the eye, so the near plane cuts it, and its far corners project far beyond the
    // guard band. Every pixel whose ray (from the near plane on) meets the plane is covered
    // exactly once, across every clipped shared edge.
    Surface ground;
    ground.name = "ground";
    const int n = 16;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) ground.positions.push_back({-500.0 + 1000.0 * i / n, -500.0 + 1000.0 * j / n, 0.0});
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const Index a = static_cast<Index>(j * (n + 1) + i), b = a + 1, c = a + n + 1, d = c + 1;
            ground.triangles.push_back({a, b, d});
            ground.triangles.push_back({a, d, c});
        }
    Scene scene;
    scene.add_surface(std::move(ground));
    Renderer r(scene, {});
    Camera cam;
    cam.projection = Projection::perspective;
    cam.eye = {0.31, 0.17, 0.5};
    cam.centre = {0.9, 3.0, -0.4};
    cam.up = {0, 0, 1};
    cam.fov_y_degrees = 80.0;
    cam.width = cam.height = 48;
    cam.near_distance = 0.2;  // cuts the plane well inside the view
    Image im;
    const FrameStats st = r.render(cam, constant_tf, {}, im);
    EXPECT_GT(st.faces_clipped, 0u);
    EXPECT_EQ(st.cap_triangles, 0u);  // surfaces have no inside
    const CameraFrame f = camera_frame(cam);
    std::size_t want_covered = 0, wrong = 0;
    for (int y = 0; y < 48; ++y)
        for (int x = 0; x < 48; ++x) {
            glm::dvec3 o, d;
            f.ray(x + 0.5, y + 0.5, o, d);
            const double t = d.z < 0.0 ? -o.z / d.z : -1.0;
            const glm::dvec3 p = o + t * d;
            const bool hit = t >= f.near_ray_offset(d) && std::abs(p.x) < 500.0 && std::abs(p.y) < 500.0;
            want_covered += hit;
            wrong += hit != (im.pixel(x, y)[3] == 1.0f);
        }
    EXPECT_GT(want_covered, 300u);
    EXPECT_LT(want_covered, 48u * 48u - 300u);  // the near plane's cut and the horizon are in view
    EXPECT_EQ(wrong, 0u);
    EXPECT_EQ(st.fragments, want_covered);  // no pixel covered twice
}
