// SPDX-License-Identifier: MIT
// Issue 20: tests for the mistakes planted by hand that passed the suite before. Each test
// names the mistake it catches; expected values are computed here independently (brute-force
// SSIM, hand-made cameras, PNG and PFM files decoded byte by byte).
#include <png.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "polyvol/convert/scene_io.hpp"
#include "polyvol/pipeline.hpp"
#include "polyvol/render.hpp"
#include "render_reference.hpp"

using namespace polyvol;
using polyvol::testing::bluntfin_spec;
using polyvol::testing::data;
using polyvol::testing::run_cli;

namespace {

std::string tmp(const std::string& name) {
    return (std::filesystem::temp_directory_path() / ("polyvol_planted_" + name)).string();
}

/// Decodes a PNG with libpng's simplified API into 8- or 16-bit samples of `channels`.
std::vector<std::uint16_t> read_png(const std::string& path, int& width, int& height, int& channels, int& depth) {
    png_image im;
    std::memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    EXPECT_TRUE(png_image_begin_read_from_file(&im, path.c_str())) << path;
    width = static_cast<int>(im.width);
    height = static_cast<int>(im.height);
    depth = (im.format & PNG_FORMAT_FLAG_LINEAR) ? 16 : 8;
    channels = PNG_IMAGE_SAMPLE_CHANNELS(im.format);
    std::vector<std::uint16_t> out(static_cast<std::size_t>(width) * height * channels);
    if (depth == 16) {
        // The simplified API's linear format is 16-bit; read the file's samples as they are.
        im.format = channels == 1 ? PNG_FORMAT_LINEAR_Y : PNG_FORMAT_LINEAR_RGB;
        EXPECT_TRUE(png_image_finish_read(&im, nullptr, out.data(), 0, nullptr));
    } else {
        std::vector<std::uint8_t> b(out.size());
        EXPECT_TRUE(png_image_finish_read(&im, nullptr, b.data(), 0, nullptr));
        for (std::size_t i = 0; i < b.size(); ++i) out[i] = b[i];
    }
    png_image_free(&im);
    return out;
}

/// Reads a grey PFM ("Pf", little-endian, bottom row first) into top-row-first floats.
std::vector<float> read_pfm(const std::string& path, int& width, int& height) {
    std::ifstream f(path, std::ios::binary);
    std::string magic;
    double scale = 0;
    f >> magic >> width >> height >> scale;
    f.get();
    EXPECT_EQ(magic, "Pf");
    EXPECT_LT(scale, 0.0);  // little-endian
    std::vector<float> rows(static_cast<std::size_t>(width) * height), out(rows.size());
    f.read(reinterpret_cast<char*>(rows.data()), static_cast<std::streamsize>(rows.size() * sizeof(float)));
    for (int y = 0; y < height; ++y)
        std::memcpy(&out[static_cast<std::size_t>(y) * width], &rows[static_cast<std::size_t>(height - 1 - y) * width],
                    static_cast<std::size_t>(width) * sizeof(float));
    return out;
}

Scene bluntfin() {
    pipeline::SceneRequest r;
    r.specs = {bluntfin_spec()};
    return pipeline::load_grids(r);
}

/// The orbit camera written out by hand: eye on the unit direction (cos el sin az, sin el,
/// cos el cos az) at three radii, up tilted with the elevation, the sphere's diameter / zoom
/// across the view.
Camera hand_camera(const Bounds& b, double az_deg, double el_deg, double zoom, int size) {
    const double az = az_deg * std::numbers::pi / 180, el = el_deg * std::numbers::pi / 180;
    const glm::dvec3 centre = 0.5 * (b.min + b.max);
    const double r = 0.5 * glm::length(b.max - b.min);
    Camera c;
    c.centre = centre;
    c.eye = centre + 3.0 * r * glm::dvec3(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
    c.up = {-std::sin(el) * std::sin(az), std::cos(el), -std::sin(el) * std::cos(az)};
    c.ortho_height = 2.0 * r / zoom;
    c.width = c.height = size;
    return c;
}

/// The x-ray the CLI writes to a .pfm (value / the image's largest) from the library.
std::vector<float> library_xray(const Scene& scene, const Camera& cam, XrayRamp ramp, OverlapRule overlap = OverlapRule::average) {
    Renderer r(scene, {});
    RenderOptions o;
    o.overlap = overlap;
    XrayImage x;
    r.render_xray(cam, ramp, o, x);
    const double n = xray_normalisation(std::span<const XrayImage>(&x, 1));
    std::vector<float> v(x.value.size());
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>(x.value[i] / n);
    return v;
}

double max_abs_difference(const std::vector<float>& a, const std::vector<float>& b) {
    EXPECT_EQ(a.size(), b.size());
    double m = 0;
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) m = std::max(m, std::abs(double(a[i]) - b[i]));
    return m;
}

}  // namespace

// Planted: rays stopped at opacity 0.7 instead of 0.998.
TEST(Planted, EarlyTerminationAtTheDefaultBoundOnADeepSlab) {
    // A slab 1 deep along z, colour red at z = 0 and blue at z = 1, extinction ln 100: the ray
    // from above reaches 0.99 opacity at the bottom, never the default 0.998, so stopping
    // early (at any bound below 0.99) loses the red of the deep part.
    Scene scene;
    scene.add(test::make_block({3, 3, 9}, {0, 0, 0}, {1, 1, 1}, 0.0, [](const glm::dvec3& p) { return p.z; }));
    const TransferFunction tf("density", {{0.0, {1, 0, 0}}, {1.0, {0, 0, 1}}}, {{0.0, std::log(100.0)}});
    Camera cam;
    cam.eye = {0.5, 0.5, 3};
    cam.centre = {0.5, 0.5, 0.5};
    cam.ortho_height = 1.5;
    cam.width = cam.height = 24;
    Renderer r(scene, {});
    EXPECT_EQ(RenderOptions{}.termination_opacity, 0.998);
    Image by_default, never;
    r.render(cam, tf, RenderOptions{}, by_default);
    RenderOptions off;
    off.termination_opacity = 2.0;
    r.render(cam, tf, off, never);
    // Closed form at the centre: c(t) from blue to red over depth t in [0, 1], sigma = ln 100.
    const double s = std::log(100.0);
    const double blue = (1 - 0.01 - (1 - (1 + s) * 0.01) / s);   // integral of s (1 - t) e^{-s t}
    const double red = (1 - (1 + s) * 0.01) / s;                  // integral of s t e^{-s t}
    const float* p = never.pixel(12, 12);
    EXPECT_NEAR(p[3], 0.99, 1e-6);
    EXPECT_NEAR(p[0], red, 1e-5);
    EXPECT_NEAR(p[2], blue, 1e-5);
    for (int y = 6; y < 18; ++y)
        for (int x = 6; x < 18; ++x)
            for (int c = 0; c < 4; ++c) EXPECT_NEAR(by_default.pixel(x, y)[c], never.pixel(x, y)[c], 2e-3);
    // A bound that is reached stops the ray there: opacity at least the bound, colour short
    // of the red by about what the rest would have added.
    RenderOptions early;
    early.termination_opacity = 0.7;
    Image stopped;
    const FrameStats st = r.render(cam, tf, early, stopped);
    EXPECT_GT(st.rays_terminated, 0u);
    EXPECT_GE(stopped.pixel(12, 12)[3], 0.7f);
    EXPECT_LT(stopped.pixel(12, 12)[0], red - 0.05);
}

// Planted: rms_difference returning 0.
TEST(Planted, RmsDifferenceOfKnownImages) {
    Image a, b;
    a.resize(2, 1);
    b.resize(2, 1);
    b.pixel(0, 0)[0] = 1.0f;   // one channel of one pixel differs by 1: sqrt(1 / 6)
    b.pixel(1, 0)[3] = 1.0f;   // alpha does not count
    EXPECT_DOUBLE_EQ(rms_difference(a, b), std::sqrt(1.0 / 6.0));
    XrayImage x, y;
    x.resize(2, 2);
    y.resize(2, 2);
    y.value = {0, 2, 0, 0};    // (2 / 4)^2 over 4 pixels
    EXPECT_DOUBLE_EQ(rms_difference(x, y, 4.0), std::sqrt(0.25 / 4));
}

// Planted: SSIM with the wrong constant or window.
TEST(Planted, SsimMatchesABruteForceDoubleLoop) {
    const int w = 13, h = 11;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<float> a(w * h), b(w * h);
    for (int i = 0; i < w * h; ++i) {
        a[i] = u(rng);
        b[i] = 0.6f * a[i] + 0.4f * u(rng);
    }
    // Wang et al. 2004: 11 x 11 Gaussian window, sigma 1.5, C1 = (0.01)^2, C2 = (0.03)^2;
    // the window is cut at the image's edges and its weights renormalised.
    const auto g = [](int k) { return std::exp(-0.5 * k * k / (1.5 * 1.5)); };
    const std::vector<double> map = ssim_map(a, b, w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double ws = 0, ma = 0, mb = 0, aa = 0, bb = 0, ab = 0;
            for (int dy = -5; dy <= 5; ++dy)
                for (int dx = -5; dx <= 5; ++dx) {
                    const int xx = x + dx, yy = y + dy;
                    if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
                    const double wt = g(dx) * g(dy), p = a[yy * w + xx], q = b[yy * w + xx];
                    ws += wt;
                    ma += wt * p;
                    mb += wt * q;
                    aa += wt * p * p;
                    bb += wt * q * q;
                    ab += wt * p * q;
                }
            ma /= ws, mb /= ws, aa /= ws, bb /= ws, ab /= ws;
            const double va = aa - ma * ma, vb = bb - mb * mb, cov = ab - ma * mb;
            const double c1 = 1e-4, c2 = 9e-4;
            const double want = (2 * ma * mb + c1) * (2 * cov + c2) / ((ma * ma + mb * mb + c1) * (va + vb + c2));
            EXPECT_NEAR(map[y * w + x], want, 1e-9) << x << "," << y;
        }
}

// Planted: the metric's views taken from mirrored directions, or at zoom 2.
TEST(Planted, MetricViewsAreTheHemisphereDirectionsAtZoomOne) {
    const Bounds b{{0, 0, 0}, {2, 1, 4}};
    const glm::dvec3 centre{1, 0.5, 2};
    const double r = 0.5 * std::sqrt(21.0);
    for (const glm::dvec3& d : hemisphere_view_directions()) {
        const Camera c = error_view_camera(b, d, 64);
        EXPECT_NEAR(glm::length(c.centre - centre), 0.0, 1e-12);
        const glm::dvec3 toward_eye = glm::normalize(c.eye - c.centre);
        EXPECT_NEAR(glm::dot(toward_eye, d), 1.0, 1e-12) << "the eye is on the direction's side";
        EXPECT_NEAR(c.ortho_height, 2 * r, 1e-12) << "zoom 1: the bounding sphere fits";
        EXPECT_EQ(c.projection, Projection::orthographic);
    }
    // The metric renders exactly those cameras: its reference images are theirs.
    Scene scene;
    scene.add(test::make_block({4, 4, 4}, {0, 0, 0}, {2, 1, 4}, 0.1, [](const glm::dvec3& p) { return p.x + p.z; }));
    Renderer rd(scene, {});
    XrayErrorOptions o;
    o.ramps = {XrayRamp{0.0, 6.0}};
    o.ramp_names = {"range"};
    o.size = 24;
    o.views = 16;
    const XrayErrorMetric m(rd, scene.grid_bounds(), o);
    ASSERT_EQ(m.directions().size(), 16u);
    for (int v : {0, 5, 15}) {
        EXPECT_EQ(m.directions()[v], hemisphere_view_directions()[v]);
        XrayImage x;
        rd.render_xray(error_view_camera(scene.grid_bounds(), m.directions()[v], 24), o.ramps[0], o.render, x);
        EXPECT_EQ(x.value, m.reference()[v].value) << "view " << v;
    }
}

// Planted: PNG writers producing black x-ray images, or red and blue swapped.
TEST(Planted, PngFilesHoldTheImagesSamplesInOrder) {
    Image im;
    im.resize(3, 2);
    const float rgb[6][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0.2f, 0.5f, 0.9f}, {1.5f, -0.5f, 0.5f}, {0.001f, 0.999f, 0.5f}};
    for (int i = 0; i < 6; ++i)
        for (int c = 0; c < 3; ++c) im.rgba[4 * i + c] = rgb[i][c];
    const std::string path = tmp("colour.png");
    write_png(path, im);
    int w, h, ch, depth;
    const auto px = read_png(path, w, h, ch, depth);
    ASSERT_EQ(w, 3);
    ASSERT_EQ(h, 2);
    ASSERT_EQ(ch, 3);
    ASSERT_EQ(depth, 8);
    for (int i = 0; i < 6; ++i)
        for (int c = 0; c < 3; ++c)
            EXPECT_EQ(px[3 * i + c], std::lround(std::clamp(rgb[i][c], 0.0f, 1.0f) * 255.0f)) << i << " " << c;
    XrayImage x;
    x.resize(4, 1);
    x.value = {0.0f, 1.0f, 2.0f, 4.0f};
    const std::string grey = tmp("xray.png");
    write_xray(grey, x, 4.0, 8);
    const auto g8 = read_png(grey, w, h, ch, depth);
    ASSERT_EQ(ch, 1);
    EXPECT_EQ(g8, (std::vector<std::uint16_t>{0, 64, 128, 255}));
    write_xray(grey, x, 4.0, 16);
    const auto g16 = read_png(grey, w, h, ch, depth);
    ASSERT_EQ(depth, 16);
    EXPECT_EQ(g16, (std::vector<std::uint16_t>{0, 16384, 32768, 65535}));
    std::filesystem::remove(path);
    std::filesystem::remove(grey);
}

// Planted: decimate --out writing the removed faces instead of the kept ones.
TEST(Planted, DecimateOutHoldsExactlyTheKeptFaces) {
    const std::string out = tmp("kept.vtk");
    const auto r = run_cli("decimate " + bluntfin_spec() + " --strategy features --buckets 4 --json --out " + out);
    ASSERT_EQ(r.code, 0) << r.err;
    // The library's level, face by face.
    Scene scene = bluntfin();
    pipeline::PreparedDecimation prepared(scene, "density");
    pipeline::LevelRequest req;
    req.strategy = "features";
    req.buckets = 4;
    const pipeline::Level level = prepared.level(req);
    EXPECT_EQ(nlohmann::json::parse(r.out)["grids"][0]["faces_kept"], level.faces_kept());
    EXPECT_EQ(level.faces_kept(), 43673u);  // the README's figure for features N=4
    // Legacy binary polydata: POINTS (big-endian doubles), then POLYGONS n size of
    // big-endian int32 (count, indices...).
    std::ifstream f(out, std::ios::binary);
    const std::string file((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    const std::size_t at = file.find("POLYGONS ");
    ASSERT_NE(at, std::string::npos);
    std::istringstream head(file.substr(at + 9, 40));
    std::size_t n = 0, size = 0;
    head >> n >> size;
    ASSERT_EQ(n, level.faces_kept());
    std::size_t pos = file.find('\n', at) + 1;
    const auto be32 = [&](std::size_t p) {
        return (std::uint32_t(std::uint8_t(file[p])) << 24) | (std::uint32_t(std::uint8_t(file[p + 1])) << 16) |
               (std::uint32_t(std::uint8_t(file[p + 2])) << 8) | std::uint32_t(std::uint8_t(file[p + 3]));
    };
    const Topology& t = scene.grids()[0].topology;
    std::size_t row = 0;
    for (Index face = 0; face < t.n_faces(); ++face) {
        if (!level.masks[0].face_active[face]) continue;
        const auto vs = t.face_vertices(FaceHandle(face));
        ASSERT_EQ(be32(pos), vs.size()) << "polygon " << row;
        for (std::size_t k = 0; k < vs.size(); ++k) ASSERT_EQ(be32(pos + 4 * (k + 1)), std::uint32_t(vs[k])) << "polygon " << row;
        pos += 4 * (vs.size() + 1);
        ++row;
    }
    EXPECT_EQ(row, n);
    std::filesystem::remove(out);
}

// Planted: render --view's azimuth and elevation swapped; --zoom and --orbit ignored.
TEST(Planted, RenderCameraOptionsMatchAHandMadeCamera) {
    const Scene scene = bluntfin();
    const Bounds b = scene.grid_bounds();
    const XrayRamp ramp{0.19, 4.98};
    const std::string base = "render " + bluntfin_spec() + " --xray 0.19,4.98 --size 48x48";
    int w, h;
    const std::string out = tmp("view.pfm");
    ASSERT_EQ(run_cli(base + " --view 30,20 --out " + out).code, 0);
    EXPECT_LT(max_abs_difference(read_pfm(out, w, h), library_xray(scene, hand_camera(b, 30, 20, 1, 48), ramp)), 1e-6);
    ASSERT_EQ(run_cli(base + " --view 30,20 --zoom 2 --out " + out).code, 0);
    EXPECT_LT(max_abs_difference(read_pfm(out, w, h), library_xray(scene, hand_camera(b, 30, 20, 2, 48), ramp)), 1e-6);
    // And the image does change with each: not a camera that ignores them.
    EXPECT_GT(max_abs_difference(library_xray(scene, hand_camera(b, 30, 20, 1, 48), ramp),
                                 library_xray(scene, hand_camera(b, 20, 30, 1, 48), ramp)), 0.05);
    // A turntable of 2 frames over 90 degrees: frame 1 at azimuth 30 + 45, both frames on the
    // largest value of the two.
    const std::string frames = tmp("orbit.pfm");
    ASSERT_EQ(run_cli(base + " --view 30,20 --frames 2 --orbit 90 --out " + frames).code, 0);
    Renderer r(scene, {});
    XrayImage f0, f1;
    r.render_xray(hand_camera(b, 30, 20, 1, 48), ramp, {}, f0);
    r.render_xray(hand_camera(b, 75, 20, 1, 48), ramp, {}, f1);
    const XrayImage both[2] = {f0, f1};
    const double n = xray_normalisation(both);
    std::vector<float> want(f1.value.size());
    for (std::size_t i = 0; i < want.size(); ++i) want[i] = static_cast<float>(f1.value[i] / n);
    EXPECT_LT(max_abs_difference(read_pfm(tmp("orbit_001.pfm"), w, h), want), 1e-6);
    for (const auto& p : {out, tmp("orbit_000.pfm"), tmp("orbit_001.pfm")}) std::filesystem::remove(p);
}

// Planted: --overlap and --background ignored.
TEST(Planted, RenderOverlapAndBackgroundAct) {
    // Two blocks that overlap in their middle third, with different fields: files written
    // here, so the command reads the same grids the library renders.
    Scene scene;
    scene.add(test::make_block({5, 5, 5}, {0, 0, 0}, {1.5, 1, 1}, 0.0, [](const glm::dvec3& p) { return 0.3 + p.x; }));
    scene.add(test::make_block({5, 5, 5}, {1, 0, 0}, {2.5, 1, 1}, 0.0, [](const glm::dvec3& p) { return 3.0 - p.y; }));
    scene.grids()[1].name = "second";
    const std::string a = tmp("a.vts"), c = tmp("c.vts");
    write_grid(scene.grids()[0], a, FileFormat::vts);
    write_grid(scene.grids()[1], c, FileFormat::vts);
    pipeline::SceneRequest req;
    req.specs = {a, c};
    scene = pipeline::load_grids(req);
    const Bounds b = scene.grid_bounds();
    // Colour: the PNG against the library's render with a hand-made camera, per rule.
    const TransferFunction tf = read_transfer_function(data("bluntfin_density_tf.json"));
    const std::string base = "render " + a + " " + c + " --tf " + data("bluntfin_density_tf.json") + " --size 40x40 --view 30,20";
    const std::string out = tmp("overlap.png");
    int w, h, ch, depth;
    std::vector<std::vector<std::uint8_t>> by_rule;
    for (const auto& [name, rule] : {std::pair{"sum", OverlapRule::sum}, std::pair{"average", OverlapRule::average}}) {
        ASSERT_EQ(run_cli(base + " --overlap " + name + " --out " + out).code, 0);
        const auto px = read_png(out, w, h, ch, depth);
        Renderer r(scene, {});
        RenderOptions o;
        o.overlap = rule;
        Image im;
        r.render(hand_camera(b, 30, 20, 1, 40), tf, o, im);
        by_rule.push_back(to_rgb8(im));
        EXPECT_EQ(std::vector<std::uint16_t>(by_rule.back().begin(), by_rule.back().end()), px) << name;
    }
    std::size_t differ = 0;
    for (std::size_t i = 0; i < by_rule[0].size(); ++i) differ += by_rule[0][i] != by_rule[1][i];
    EXPECT_GT(differ, 100u) << "sum and average must draw overlaps differently";
    // The background shows, as given, where no ray meets the scene (the image's corner).
    const std::string png = tmp("background.png");
    ASSERT_EQ(run_cli("render " + bluntfin_spec() + " --tf " + data("bluntfin_density_tf.json") +
                      " --size 40x40 --background 0.2,0.4,0.6 --out " + png).code, 0);
    const auto px = read_png(png, w, h, ch, depth);
    EXPECT_EQ(px[0], 51);
    EXPECT_EQ(px[1], 102);
    EXPECT_EQ(px[2], 153);
    for (const auto& p : {out, png, a, c}) std::filesystem::remove(p);
}

// Seen by reading: nothing checked that empty-space flags follow the transfer function.
TEST(Planted, EmptySpaceSkippingFollowsTheTransferFunction) {
    Scene scene;
    scene.add(test::make_block({6, 6, 6}, {0, 0, 0}, {1, 1, 1}, 0.1, [](const glm::dvec3& p) { return p.x; }));
    // First opaque only where x > 0.5, then only where x < 0.5: faces skipped as empty
    // under the first must be drawn under the second.
    const TransferFunction right("density", {{0.0, {1, 0, 0}}, {1.0, {0, 1, 0}}}, {{0.0, 0.0}, {0.55, 0.0}, {0.6, 3.0}});
    const TransferFunction left("density", {{0.0, {1, 0, 0}}, {1.0, {0, 1, 0}}}, {{0.4, 3.0}, {0.45, 0.0}, {1.0, 0.0}});
    const Camera cam = hand_camera(scene.grid_bounds(), 30, 20, 1, 40);
    Renderer reused(scene, {});
    Image first, second, fresh;
    const FrameStats a = reused.render(cam, right, {}, first);
    const FrameStats b = reused.render(cam, left, {}, second);
    Renderer other(scene, {});
    other.render(cam, left, {}, fresh);
    EXPECT_GT(a.culled_empty, 0u);
    EXPECT_GT(b.culled_empty, 0u);
    EXPECT_EQ(second.rgba, fresh.rgba);
    EXPECT_NE(first.rgba, second.rgba);
}

// Seen by reading: nothing checked that the CLI's histogram spans every grid of a scene.
TEST(Planted, TheHistogramSpansEveryGrid) {
    const std::string spec = data("multi-bin.xyz") + "+" + data("multi-bin.q");
    const auto info = run_cli("info " + spec + " --json");
    ASSERT_EQ(info.code, 0) << info.err;
    double lo = 1e300, hi = -1e300;
    const auto grids = nlohmann::json::parse(info.out)["grids"];
    ASSERT_EQ(grids.size(), 2u);
    for (const auto& g : grids) {
        lo = std::min(lo, g["fields"]["density"]["min"].get<double>());
        hi = std::max(hi, g["fields"]["density"]["max"].get<double>());
    }
    const auto dec = run_cli("decimate " + spec + " --strategy uniform-range --buckets 4 --json");
    ASSERT_EQ(dec.code, 0) << dec.err;
    const auto j = nlohmann::json::parse(dec.out);
    EXPECT_EQ(j["range"][0].get<double>(), lo);
    EXPECT_EQ(j["range"][1].get<double>(), hi);
    // Uniform by range: the boundaries split [lo, hi] into four equal buckets.
    ASSERT_EQ(j["boundaries"].size(), 3u);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(j["boundaries"][k].get<double>(), lo + (k + 1) * (hi - lo) / 4, 1e-12 * (hi - lo));
}
