// SPDX-License-Identifier: MIT
// Cameras: frames, projection, rays, orbit views, image sizes.
#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "polyvol/mesh/error.hpp"
#include "polyvol/render/camera.hpp"

using namespace polyvol;

TEST(Camera, OrbitZeroLooksDownMinusZWithYUp) {
    const Bounds b{{-1, -1, -1}, {1, 1, 1}};
    const Camera c = orbit_camera(b, 0, 0, 1, 100, 100);
    const CameraFrame f = camera_frame(c);
    EXPECT_NEAR(f.forward.z, -1.0, 1e-15);
    EXPECT_NEAR(f.up.y, 1.0, 1e-15);
    EXPECT_NEAR(f.right.x, 1.0, 1e-15);
    // The centre lands in the image centre; +x to the right, +y up (smaller row).
    const glm::dvec3 p = f.project({0, 0, 0});
    EXPECT_NEAR(p.x, 50, 1e-12);
    EXPECT_NEAR(p.y, 50, 1e-12);
    EXPECT_GT(f.project({0.5, 0, 0}).x, 50);
    EXPECT_LT(f.project({0, 0.5, 0}).y, 50);
    // Zoom 1 fits the bounding sphere (radius sqrt 3) in the image height.
    EXPECT_NEAR(c.ortho_height, 2 * std::sqrt(3.0), 1e-12);
}

TEST(Camera, AzimuthAndElevation) {
    const Bounds b{{0, 0, 0}, {2, 2, 2}};
    const CameraFrame az90 = camera_frame(orbit_camera(b, 90, 0, 1, 10, 10));
    EXPECT_NEAR(az90.forward.x, -1.0, 1e-12);
    const CameraFrame top = camera_frame(orbit_camera(b, 0, 90, 1, 10, 10));
    EXPECT_NEAR(top.forward.y, -1.0, 1e-12);
    EXPECT_NEAR(std::abs(glm::dot(top.up, top.forward)), 0.0, 1e-12);
}

TEST(Camera, RaysGoThroughTheirPixels) {
    const Bounds b{{0, 0, 0}, {3, 2, 1}};
    for (Projection proj : {Projection::orthographic, Projection::perspective}) {
        const CameraFrame f = camera_frame(orbit_camera(b, 33, 21, 1.3, 64, 48, proj, 40));
        for (auto [px, py] : {std::pair{0.5, 0.5}, std::pair{31.5, 20.25}, std::pair{63.5, 47.5}}) {
            glm::dvec3 o, d;
            f.ray(px, py, o, d);
            EXPECT_NEAR(glm::length(d), 1.0, 1e-12);
            for (double t : {1.0, 5.0}) {
                const glm::dvec3 s = f.project(o + t * d);
                EXPECT_NEAR(s.x, px, 1e-9);
                EXPECT_NEAR(s.y, py, 1e-9);
            }
        }
    }
}

TEST(Camera, PerspectiveShrinksWithDistance) {
    Camera c;
    c.projection = Projection::perspective;
    c.eye = {0, 0, 10};
    c.centre = {0, 0, 0};
    c.fov_y_degrees = 90;
    c.width = c.height = 200;
    const CameraFrame f = camera_frame(c);
    // fov 90: at depth 10, y = 10 is the image's top edge.
    EXPECT_NEAR(f.project({0, 10, 0}).y, 0.0, 1e-9);
    EXPECT_NEAR(f.project({0, 5, -10}).y, 100 - 100 * 5.0 / 20.0, 1e-9);
    EXPECT_NEAR(f.project({0, 0, 0}).z, 10.0, 1e-12);
}

TEST(Camera, Errors) {
    Camera c;
    c.eye = c.centre;
    EXPECT_THROW(camera_frame(c), Error);
    c.eye = {0, 5, 0};
    c.up = {0, 1, 0};
    EXPECT_THROW(camera_frame(c), Error);
    c.up = {1, 0, 0};
    c.width = 0;
    EXPECT_THROW(camera_frame(c), Error);
    EXPECT_THROW(orbit_camera(Bounds{}, 0, 0, 0, 10, 10), Error);
}

TEST(Camera, ParsesImageSizes) {
    EXPECT_EQ(parse_image_size("500x500"), (std::array<int, 2>{500, 500}));
    EXPECT_EQ(parse_image_size("640X480"), (std::array<int, 2>{640, 480}));
    for (const char* bad : {"500", "x500", "500x", "0x10", "10x-1", "5x5x5", "axb", "99999x10"})
        EXPECT_THROW(parse_image_size(bad), Error) << bad;
}

TEST(Camera, NearPlane) {
    Camera c;
    c.eye = {0, 0, 4};
    c.centre = {0, 0, 0};
    EXPECT_EQ(camera_frame(c).near, 0.0);  // orthographic: the eye plane
    c.projection = Projection::perspective;
    EXPECT_DOUBLE_EQ(camera_frame(c).near, 4e-3);  // 1e-3 of the eye-centre distance
    c.near_distance = 0.5;
    const CameraFrame f = camera_frame(c);
    EXPECT_EQ(f.near, 0.5);
    // A ray 60 degrees off the axis meets the near plane twice as far out.
    const double off = 60.0 * std::numbers::pi / 180.0;
    EXPECT_NEAR(f.near_ray_offset(std::sin(off) * f.right + std::cos(off) * f.forward), 1.0, 1e-12);
    c.near_distance = -1.0;
    EXPECT_THROW(camera_frame(c), Error);
}
