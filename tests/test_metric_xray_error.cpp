// SPDX-License-Identifier: MIT
// The paper's image-based error metric: its 16 view directions, the pair comparison (MSE over
// pixels not black in both, PSNR, SSIM), and whole-scene errors against closed forms.
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "polyvol/convert/tetrahedralize.hpp"
#include "polyvol/decimate.hpp"
#include "polyvol/render.hpp"
#include "render_reference.hpp"

using namespace polyvol;

namespace {

XrayImage image_of(int w, int h, std::vector<float> v) {
    XrayImage x;
    x.width = w;
    x.height = h;
    x.value = std::move(v);
    return x;
}

}  // namespace

TEST(ErrorViews, SixteenOfTheThirtyTwoPolyhedronDirections) {
    const auto d = hemisphere_view_directions();
    ASSERT_EQ(d.size(), 16u);
    const double phi = 0.5 * (1.0 + std::sqrt(5.0));
    // Each is a unit vector; with their opposites they are 32 distinct directions.
    std::vector<glm::dvec3> all;
    for (const auto& v : d) {
        EXPECT_NEAR(glm::length(v), 1.0, 1e-12);
        EXPECT_TRUE(v.y > 1e-9 || (std::abs(v.y) < 1e-9 && v.z > 0)) << v.x << " " << v.y << " " << v.z;
        all.push_back(v);
        all.push_back(-v);
    }
    for (std::size_t i = 0; i < all.size(); ++i)
        for (std::size_t j = i + 1; j < all.size(); ++j) EXPECT_LT(glm::dot(all[i], all[j]), 1.0 - 1e-6);
    // The first 6 are icosahedron vertices: any two non-opposite ones are 1/sqrt(5) apart in
    // cosine. The other 10 are the dodecahedron's: each lies at the centre of an icosahedron
    // face: from its three corners, e.g. (1,1,1) from (0,1,phi), cos = phi^2 / (sqrt 3 sqrt(1 + phi^2)).
    for (int i = 0; i < 6; ++i)
        for (int j = i + 1; j < 6; ++j) EXPECT_NEAR(std::abs(glm::dot(d[i], d[j])), 1.0 / std::sqrt(5.0), 1e-12);
    const double face_cos = phi * phi / (std::sqrt(3.0) * std::sqrt(1.0 + phi * phi));
    for (int k = 6; k < 16; ++k) {
        int nearest = 0;
        for (int i = 0; i < 12; ++i) {
            const glm::dvec3 ico = i < 6 ? d[i] : -d[i - 6];
            if (std::abs(glm::dot(ico, d[k]) - face_cos) < 1e-12) ++nearest;
        }
        EXPECT_EQ(nearest, 3) << "dodecahedron direction " << k;
    }
    // The cube's diagonals are among the dodecahedron's vertices.
    int diagonals = 0;
    for (const auto& v : d)
        if (std::abs(std::abs(v.x) - 1 / std::sqrt(3.0)) < 1e-12 && std::abs(std::abs(v.y) - 1 / std::sqrt(3.0)) < 1e-12)
            ++diagonals;
    EXPECT_EQ(diagonals, 4);
}

TEST(ErrorPair, MeanOverPixelsNotBlackInBoth) {
    // Pixels 0 and 4 are black in both and do not count: 4 observations, differences
    // (0 - 1) / 4 and (2 - 0) / 4 -> MSE = (1/16 + 1/4) / 4 = 0.078125.
    const XrayImage ref = image_of(3, 2, {0, 0, 1, 2, 0, 4});
    const XrayImage dec = image_of(3, 2, {0, 1, 1, 0, 0, 4});
    const ImagePairError e = compare_xray(ref, dec, 4.0);
    EXPECT_EQ(e.observed, 4u);
    EXPECT_DOUBLE_EQ(e.mse, 0.078125);
    EXPECT_DOUBLE_EQ(e.error(), std::sqrt(0.078125));
    EXPECT_DOUBLE_EQ(e.psnr(), 10.0 * std::log10(1.0 / 0.078125));
    EXPECT_LT(e.ssim, 1.0);
    // A black border around the same pixels changes nothing but the SSIM windows.
    XrayImage ref_big = image_of(5, 4, std::vector<float>(20, 0.0f)), dec_big = ref_big;
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x) {
            ref_big.value[(y + 1) * 5 + x + 1] = ref.value[y * 3 + x];
            dec_big.value[(y + 1) * 5 + x + 1] = dec.value[y * 3 + x];
        }
    const ImagePairError big = compare_xray(ref_big, dec_big, 4.0);
    EXPECT_EQ(big.observed, 4u);
    EXPECT_DOUBLE_EQ(big.mse, 0.078125);
    // Identical images: no error, PSNR infinite, SSIM 1; all black: nothing observed.
    const ImagePairError same = compare_xray(ref, ref, 4.0);
    EXPECT_EQ(same.mse, 0.0);
    EXPECT_TRUE(std::isinf(same.psnr()));
    EXPECT_DOUBLE_EQ(same.ssim, 1.0);
    const XrayImage black = image_of(3, 2, std::vector<float>(6, 0.0f));
    EXPECT_EQ(compare_xray(black, black, 1.0).observed, 0u);
    EXPECT_THROW(compare_xray(ref, ref_big, 1.0), Error);
    EXPECT_THROW(compare_xray(ref, dec, 0.0), Error);
}

TEST(ErrorPair, SsimOfKnownImages) {
    // A constant image against itself scaled: mu_a = 0.5, mu_b = 0.25, no variance, so
    // SSIM = (2 mu_a mu_b + C1) / (mu_a^2 + mu_b^2 + C1) at every pixel.
    const std::vector<float> a(64, 0.5f), b(64, 0.25f);
    const std::vector<double> map = ssim_map(a, b, 8, 8);
    const double c1 = 1e-4;
    for (double v : map) EXPECT_NEAR(v, (2 * 0.5 * 0.25 + c1) / (0.25 + 0.0625 + c1), 1e-12);
    // A pattern against its negative: strong negative structure correlation.
    std::vector<float> p(256), q(256);
    for (int i = 0; i < 256; ++i) p[i] = (i % 2) ? 0.8f : 0.2f, q[i] = 1.0f - p[i];
    for (double v : ssim_map(p, q, 16, 16)) EXPECT_LT(v, 0.0);
    for (double v : ssim_map(p, p, 16, 16)) EXPECT_NEAR(v, 1.0, 1e-12);
}

TEST(ErrorMetric, IdenticalScenesGiveZero) {
    auto wavy = [](const glm::dvec3& p) { return 0.6 + 0.5 * std::sin(3.1 * p.x) * std::cos(2.3 * p.y + 0.4 * p.z); };
    Scene s;
    s.add(test::make_block({6, 5, 4}, {0, 0, 0}, {1.5, 1, 0.8}, 0.2, wavy));
    Renderer r(s, {});
    XrayErrorOptions o;
    o.ramps = {{1.0, 0.1}, {1.0, 1.1}};  // below and above "free stream" 1.0
    o.ramp_names = {"below", "above"};
    o.size = 48;
    XrayErrorMetric metric(r, s.grids()[0].bounds(), o);
    ASSERT_EQ(metric.reference().size(), 32u);
    for (double n : metric.normalisation()) EXPECT_GT(n, 0.0);
    std::vector<XrayImage> images;
    const XrayError e = metric.measure(r, &images);
    EXPECT_EQ(e.error, 0.0);
    EXPECT_EQ(e.max_view_error, 0.0);
    ASSERT_EQ(e.views.size(), 32u);
    for (const ViewError& v : e.views) {
        EXPECT_GT(v.pair.observed, 20u);
        EXPECT_DOUBLE_EQ(v.pair.ssim, 1.0);
    }
    EXPECT_EQ(images.size(), 32u);
    EXPECT_EQ(images[5].value, metric.reference()[5].value);
}

TEST(ErrorMetric, OneVertexAlteredGivesTheClosedFormError) {
    // One hexahedron [0,1]^3, every vertex 0.5, seen along -z (the view direction +z) with
    // the ramp [0, 1]: each ray through the cube integrates s over unit depth, so the
    // reference is 0.5 wherever the cube is and the normalisation 0.5. Raising the corner
    // (1,1,1) to 0.9 changes the back face only: its quad is split from its lowest vertex
    // (0,0,1) along the diagonal to (1,1,1), so the corner's weight there is min(x, y), the
    // ray's mean rises by 0.2 min(x, y) and the normalised difference is 0.4 min(x, y). The
    // error is the root of the mean of 0.16 min(x, y)^2 over the pixel centres in the cube.
    // The cube scaled by 1e-3 or 1e4 gives the same error: the normalisation takes the path
    // length out.
    for (double scale : {1.0, 1e-3, 1e4}) {
        auto make = [&](double corner) {
            Grid g = test::make_block({2, 2, 2}, {0, 0, 0}, {scale, scale, scale}, 0.0,
                                      [](const glm::dvec3&) { return 0.5; });
            auto& v = *g.vertex_properties.find<double>("density");
            v[7] = corner;  // (i, j, k) = (1, 1, 1), i fastest
            Scene s;
            s.add(std::move(g));
            return s;
        };
        Scene ref = make(0.5), alt = make(0.9);
        ASSERT_EQ(ref.grids()[0].positions[7], glm::dvec3(scale));
        Renderer rr(ref, {}), ra(alt, {});
        XrayErrorOptions o;
        o.ramps = {{0.0, 1.0}};
        o.size = 60;
        o.directions = {{0, 0, 1}};
        XrayErrorMetric metric(rr, ref.grids()[0].bounds(), o);
        EXPECT_NEAR(metric.normalisation()[0], 0.5 * scale, 1e-6 * scale);
        const XrayError e = metric.measure(ra);

        const Camera cam = error_view_camera(ref.grids()[0].bounds(), {0, 0, 1}, o.size);
        const double h = cam.ortho_height / scale;  // in cube units
        double sum = 0.0;
        std::size_t inside = 0;
        for (int py = 0; py < o.size; ++py)
            for (int px = 0; px < o.size; ++px) {
                const double x = 0.5 - 0.5 * h + (px + 0.5) * h / o.size;
                const double y = 0.5 + 0.5 * h - (py + 0.5) * h / o.size;
                if (x < 0 || x > 1 || y < 0 || y > 1) continue;
                const double d = 0.4 * std::min(x, y);
                sum += d * d;
                ++inside;
            }
        ASSERT_GT(inside, 300u);
        ASSERT_EQ(e.views.size(), 1u);
        EXPECT_EQ(e.views[0].pair.observed, inside) << scale;
        EXPECT_NEAR(e.views[0].pair.mse, sum / double(inside), 1e-6) << scale;
        EXPECT_NEAR(e.error, std::sqrt(sum / double(inside)), 1e-6) << scale;
    }
}

TEST(ErrorMetric, GivesUpOnceTheViewsSoFarShowTheErrorReachesTheBound) {
    // The one-cube scene above, one vertex altered, seen from three sides. The error is
    // sqrt(mean of the pairs' MSE): after view k the partial sum gives a lower bound, and
    // measure() stops as soon as that bound reaches give_up_at (not after the last view).
    auto make = [](double corner) {
        Grid g = test::make_block({2, 2, 2}, {0, 0, 0}, {1, 1, 1}, 0.0, [](const glm::dvec3&) { return 0.5; });
        (*g.vertex_properties.find<double>("density"))[7] = corner;
        Scene s;
        s.add(std::move(g));
        return s;
    };
    Scene ref = make(0.5), alt = make(0.9);
    Renderer rr(ref, {}), ra(alt, {});
    XrayErrorOptions o;
    o.ramps = {{0.0, 1.0}};
    o.size = 40;
    o.directions = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}};
    XrayErrorMetric metric(rr, ref.grids()[0].bounds(), o);
    const XrayError whole = metric.measure(ra);
    ASSERT_TRUE(whole.complete);
    ASSERT_EQ(whole.views.size(), 3u);
    const double m0 = whole.views[0].pair.mse, m1 = whole.views[1].pair.mse;
    ASSERT_GT(m0, 0.0);
    ASSERT_GT(m1, 0.0);
    const double after0 = std::sqrt(m0 / 3.0), after1 = std::sqrt((m0 + m1) / 3.0);
    ASSERT_LT(after1, whole.error);  // the third view adds to it too

    const XrayError at0 = metric.measure(ra, nullptr, after0);
    EXPECT_FALSE(at0.complete);
    EXPECT_EQ(at0.views.size(), 1u);
    EXPECT_EQ(at0.error, after0);
    const XrayError at1 = metric.measure(ra, nullptr, std::nextafter(after0, 1.0));
    EXPECT_FALSE(at1.complete);
    EXPECT_EQ(at1.views.size(), 2u);
    EXPECT_EQ(at1.error, after1);
    // A bound the last view reaches stops nothing: the error is whole, the same bits.
    for (double bound : {whole.error, std::nextafter(after1, 1.0), std::numeric_limits<double>::infinity()}) {
        const XrayError e = metric.measure(ra, nullptr, bound);
        EXPECT_TRUE(e.complete);
        EXPECT_EQ(e.views.size(), 3u);
        EXPECT_EQ(e.error, whole.error);
    }
}

TEST(ErrorMetric, DecimatingALinearFieldCostsNothing) {
    // s linear in position is linear along every ray, and the renderer integrates any ramp
    // exactly over a linear span (kinks included, through its antiderivative). So removing
    // every interior face costs (float) zero error, with a rising and a falling ramp; the
    // same decimation of a quadratic field does not.
    auto linear = [](const glm::dvec3& p) { return 0.2 + 0.3 * p.x + 0.2 * p.y + 0.25 * p.z; };
    auto quadratic = [](const glm::dvec3& p) { return 0.2 + 0.6 * p.x * p.x + 0.2 * p.y + 0.25 * p.z * p.y; };
    XrayErrorOptions o;
    o.ramps = {{0.2, 0.95}, {0.6, 0.2}};
    o.size = 40;
    o.views = 4;
    const std::vector<double> none;  // one bucket: every interior vertex goes
    for (bool is_linear : {true, false}) {
        Scene s;
        s.add(test::make_block({6, 6, 6}, {0, 0, 0}, {1, 1, 1}, 0.0, is_linear ? linear : quadratic));
        prepare_neighbours(s);
        const std::vector<Mask> masks = decimate(s, "density", none);
        ASSERT_EQ(masks[0].vertices_kept, 6u * 6u * 6u - 4u * 4u * 4u);  // the exterior stays
        Renderer full(s, {}), dec(s, {});
        dec.set_face_active(0, masks[0].face_active);
        XrayErrorMetric metric(full, s.grids()[0].bounds(), o);
        const XrayError e = metric.measure(dec);
        ASSERT_EQ(e.views.size(), 8u);
        if (is_linear) {
            EXPECT_LT(e.max_view_error, 1e-5);
        } else {
            EXPECT_GT(e.error, 1e-3);
            EXPECT_GE(e.max_view_error, e.error);
        }
    }
}
