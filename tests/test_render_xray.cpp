// SPDX-License-Identifier: MIT
// X-ray images: the ramp's integral along each ray, one normalisation for a set, and the
// image files (8- and 16-bit PNG, float PFM) written through a temporary file.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "polyvol/convert/tetrahedralize.hpp"
#include "polyvol/render.hpp"
#include "render_reference.hpp"

using namespace polyvol;

namespace {

std::vector<unsigned char> bytes_of(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

std::string temp_path(const std::string& name) {
    return (std::filesystem::temp_directory_path() / ("polyvol_test_" + name)).string();
}

}  // namespace

/// A slab z in [0, 0.5] over [0, 1]^2 whose value is linear in z, 0.1 (z = 0) to 0.9, as
/// hexahedra or tetrahedra, and a camera looking down z whose rays all cross it.
Scene slab(bool tets, Index nz) {
    Grid g = test::make_block({3, 3, nz}, {0, 0, 0}, {1, 1, 0.5}, 0.0, [](const glm::dvec3& p) { return 0.1 + 1.6 * p.z; });
    Scene s;
    s.add(tets ? split_to_tetrahedra(g) : std::move(g));
    return s;
}

Camera slab_camera() {
    Camera cam;
    cam.eye = {0.5, 0.5, 4};
    cam.centre = {0.5, 0.5, 0};
    cam.width = cam.height = 10;
    cam.ortho_height = 0.8;
    return cam;
}

TEST(RenderXray, SlabIntegralIsRampTimesThickness) {
    // Ramp [0.3, 0.7] along a vertical ray: the ramp is 0 for z < 0.125, 1 above 0.375 and
    // linear between, so the integral is 0.125 + 0.125 = 0.25 (0.125 of ramp-up at mean 0.5).
    for (bool tets : {false, true}) {
        const Scene s = slab(tets, 3);
        Renderer r(s, {});
        XrayImage im;
        r.render_xray(slab_camera(), {0.3, 0.7}, {}, im);
        for (float v : im.value) EXPECT_NEAR(v, 0.25, 1e-6);
    }
}

TEST(RenderXray, FallingRampIsThicknessLessTheRisingOne) {
    // Rising [0.4, 0.8] is 0 below z = 0.1875, 1 above 0.4375, so its integral is
    // 0.125 + 0.0625 = 0.1875; the falling ramp over the same values (lo = 0.8, hi = 0.4) is
    // its complement: 0.5 - 0.1875 = 0.3125.
    for (bool tets : {false, true}) {
        const Scene s = slab(tets, 5);
        Renderer r(s, {});
        const XrayRamp ramps[2] = {{0.4, 0.8}, {0.8, 0.4}};
        XrayImage im[2];
        r.render_xray(slab_camera(), ramps, {}, im);
        for (float v : im[0].value) EXPECT_NEAR(v, 0.1875, 1e-6);
        for (float v : im[1].value) EXPECT_NEAR(v, 0.3125, 1e-6);
        EXPECT_DOUBLE_EQ(ramps[1].at(0.3), 1.0);
        EXPECT_DOUBLE_EQ(ramps[1].at(0.7), 0.25);
        EXPECT_DOUBLE_EQ(ramps[1].at(0.9), 0.0);
        EXPECT_NEAR(xray_segment(ramps[1], 0.1, 0.9, 0.5), 0.3125, 1e-12);
    }
}

TEST(RenderXray, OneNormalisationForASet) {
    XrayImage a, b;
    a.resize(2, 1);
    b.resize(2, 1);
    a.value = {1.0f, 2.0f};
    b.value = {4.0f, 0.5f};
    const XrayImage set[2] = {a, b};
    EXPECT_EQ(xray_normalisation(set), 4.0);
    XrayImage zero;
    zero.resize(3, 3);
    EXPECT_EQ(xray_normalisation(std::span<const XrayImage>(&zero, 1)), 1.0);
    EXPECT_NEAR(rms_difference(a, b, 4.0), std::sqrt((0.75 * 0.75 + 0.375 * 0.375) / 2), 1e-12);
}

TEST(RenderXray, OpaqueSurfacesStopXrays) {
    Grid g = test::make_block({2, 2, 2}, {0, 0, 0}, {1, 1, 1}, 0.0, [](const glm::dvec3&) { return 1.0; });
    Scene s;
    s.add(std::move(g));
    RenderSetup setup;
    Surface plate;  // z = 0.5 across the left half
    plate.positions = {{-1, -1, 0.5}, {0.5, -1, 0.5}, {0.5, 2, 0.5}, {-1, 2, 0.5}};
    plate.triangles = {{0, 1, 2}, {0, 2, 3}};
    s.add_surface(plate);
    Renderer r(s, setup);
    Camera cam;
    cam.eye = {0.5, 0.5, 4};
    cam.centre = {0.5, 0.5, 0};
    cam.width = cam.height = 10;
    cam.ortho_height = 0.8;
    XrayImage im;
    r.render_xray(cam, {0.0, 1.0}, {}, im);
    EXPECT_NEAR(im.value[5 * 10 + 1], 0.5, 1e-6);  // stopped half way
    EXPECT_NEAR(im.value[5 * 10 + 8], 1.0, 1e-6);  // all the way through
}

TEST(RenderXray, SeveralRampsInOnePassEqualOneAtATime) {
    // One grid (the fast walk) and two overlapping grids plus a wall (the general walk):
    // each image of a multi-ramp pass has the same bits as its ramp rendered alone.
    auto wavy = [](const glm::dvec3& p) { return 0.5 + 0.45 * std::sin(3.1 * p.x) * std::cos(2.3 * p.y + 0.4 * p.z); };
    Scene one, two;
    one.add(split_to_tetrahedra(test::make_block({5, 5, 5}, {0, 0, 0}, {1, 1, 1}, 0.3, wavy)));
    two.add(test::make_block({5, 5, 5}, {0, 0, 0}, {1, 1, 1}, 0.2, wavy));
    two.add(test::make_block({4, 4, 4}, {0.4, 0.3, 0.2}, {1.4, 1.3, 1.2}, 0.2, wavy));
    RenderSetup walls;
    walls.walls = {block_wall_faces(two.grids()[0], "k=1")};
    const XrayRamp ramps[3] = {{0.1, 0.5}, {0.5, 0.95}, {0.0, 1.0}};
    for (Scene* scene : {&one, &two}) {
        Renderer r(*scene, scene == &two ? walls : RenderSetup{});
        const Camera cam = orbit_camera(scene->grids()[0].bounds(), 35, 25, 0.9, 40, 40);
        XrayImage together[3];
        const FrameStats st = r.render_xray(cam, ramps, {}, together);
        EXPECT_GT(st.segments, 0u);
        for (int k = 0; k < 3; ++k) {
            XrayImage alone;
            r.render_xray(cam, ramps[k], {}, alone);
            ASSERT_EQ(alone.value.size(), 40u * 40u);
            EXPECT_EQ(together[k].value, alone.value) << "ramp " << k << (scene == &two ? ", two grids" : ", one grid");
            EXPECT_GT(*std::max_element(alone.value.begin(), alone.value.end()), 0.05f);
        }
        XrayImage five[5];
        const XrayRamp many[5] = {ramps[0], ramps[1], ramps[2], ramps[0], ramps[1]};
        EXPECT_THROW(r.render_xray(cam, many, {}, five), Error);                                    // more than 4
        EXPECT_THROW(r.render_xray(cam, std::span<const XrayRamp>(ramps, 2), {}, std::span<XrayImage>(five, 3)), Error);
        EXPECT_THROW(r.render_xray(cam, XrayRamp{0.5, 0.5}, {}, five[0]), Error);                  // LO = HI
    }
}

TEST(ImageIo, WritesPngAndPfmThroughATemporaryFile) {
    XrayImage x;
    x.resize(4, 3);
    for (std::size_t i = 0; i < x.value.size(); ++i) x.value[i] = static_cast<float>(i);
    const std::string p8 = temp_path("x8.png"), p16 = temp_path("x16.png"), pf = temp_path("x.pfm");
    write_xray(p8, x, 11.0, 8);
    write_xray(p16, x, 11.0, 16);
    write_xray(pf, x, 11.0);
    const auto b8 = bytes_of(p8), b16 = bytes_of(p16), bf = bytes_of(pf);
    ASSERT_GT(b8.size(), 33u);
    const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    EXPECT_TRUE(std::equal(sig, sig + 8, b8.begin()));
    EXPECT_EQ(b8[24], 8);    // IHDR bit depth
    EXPECT_EQ(b8[25], 0);    // grey
    EXPECT_EQ(b16[24], 16);
    EXPECT_EQ(b8[19], 4);    // width 4 (big-endian int32 at 16)
    EXPECT_EQ(b8[23], 3);    // height 3
    const std::string head(bf.begin(), bf.begin() + 3);
    EXPECT_EQ(head, "Pf\n");
    EXPECT_EQ(bf.size(), std::string("Pf\n4 3\n-1.0\n").size() + 12 * 4);
    Image c;
    c.resize(5, 2);
    const std::string pc = temp_path("c.png");
    write_png(pc, c);
    EXPECT_EQ(bytes_of(pc)[25], 2);  // RGB
    for (const auto& p : {p8, p16, pf, pc}) std::remove(p.c_str());

    // A failed write throws, names the file and leaves nothing behind.
    const std::string bad = "/nonexistent-dir/polyvol.png";
    try {
        write_png(bad, c);
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.file(), bad);
    }
    EXPECT_THROW(write_png(temp_path("wrong.png"), 4, 4, 3, std::vector<std::uint8_t>(5), 8), Error);
    EXPECT_FALSE(std::filesystem::exists(temp_path("wrong.png")));
}
