// SPDX-License-Identifier: MIT
#include "polyvol/render/xray_error.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "polyvol/mesh/error.hpp"

namespace polyvol {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// The representative of an opposite pair: y > 0, ties z > 0, then x > 0.
bool on_hemisphere(const glm::dvec3& d) {
    constexpr double eps = 1e-9;
    if (std::abs(d.y) > eps) return d.y > 0;
    if (std::abs(d.z) > eps) return d.z > 0;
    return d.x > 0;
}

}  // namespace

std::vector<glm::dvec3> hemisphere_view_directions() {
    const double phi = 0.5 * (1.0 + std::sqrt(5.0));
    // Icosahedron: cyclic permutations of (0, +-1, +-phi); edge length 2.
    std::vector<glm::dvec3> ico;
    for (double a : {1.0, -1.0})
        for (double b : {phi, -phi}) {
            ico.push_back({0.0, a, b});
            ico.push_back({a, b, 0.0});
            ico.push_back({b, 0.0, a});
        }
    std::vector<glm::dvec3> out;
    for (const auto& v : ico)
        if (on_hemisphere(v)) out.push_back(glm::normalize(v));
    // Its dual dodecahedron: the directions of the 20 face centres (triples at distance 2).
    const std::size_t n = ico.size();
    auto edge = [&](std::size_t i, std::size_t j) { return std::abs(glm::distance(ico[i], ico[j]) - 2.0) < 1e-9; };
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j)
            for (std::size_t k = j + 1; k < n; ++k)
                if (edge(i, j) && edge(j, k) && edge(i, k)) {
                    const glm::dvec3 c = ico[i] + ico[j] + ico[k];
                    if (on_hemisphere(c)) out.push_back(glm::normalize(c));
                }
    return out;
}

Camera error_view_camera(const Bounds& bounds, const glm::dvec3& direction, int size) {
    const double len = glm::length(direction);
    if (!(len > 0.0) || !std::isfinite(len)) throw Error("error view: the direction needs a positive, finite length");
    const glm::dvec3 d = direction / len;
    const double az = std::atan2(d.x, d.z) * 180.0 / M_PI;
    const double el = std::asin(std::clamp(d.y, -1.0, 1.0)) * 180.0 / M_PI;
    return orbit_camera(bounds, az, el, 1.0, size, size);
}

double ImagePairError::error() const { return std::sqrt(mse); }

double ImagePairError::psnr() const {
    return mse > 0.0 ? 10.0 * std::log10(1.0 / mse) : std::numeric_limits<double>::infinity();
}

namespace {

/// Scratch of one thread's comparisons, kept between calls: a fresh 4 KiB page costs about
/// 20 us to fault in on this project's virtual machines, so 25 MB of new buffers a pair
/// (SSIM's moments in double) cost more than the arithmetic.
struct CompareScratch {
    std::vector<float> a, b;
    std::vector<double> tmp, mom, map;
};

void ssim_map_into(std::span<const float> a, std::span<const float> b, int width, int height, CompareScratch& sc) {
    const std::size_t np = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    if (width < 1 || height < 1 || a.size() != np || b.size() != np)
        throw Error("ssim: two images of " + std::to_string(width) + " x " + std::to_string(height) + " pixels needed");
    constexpr int radius = 5;
    constexpr double sigma = 1.5, c1 = 0.01 * 0.01, c2 = 0.03 * 0.03;
    std::array<double, 2 * radius + 1> g{};
    for (int k = -radius; k <= radius; ++k) g[k + radius] = std::exp(-0.5 * k * k / (sigma * sigma));
    // Five moments filtered: a, b, a^2, b^2, ab; horizontal pass into tmp, vertical into out.
    constexpr int nm = 5;
    sc.tmp.resize(np * nm);
    sc.mom.resize(np * nm);
    sc.map.resize(np);
    std::vector<double>& tmp = sc.tmp;
    std::vector<double>& mom = sc.mom;
    auto moment = [&](std::size_t i, int m) {
        const double x = a[i], y = b[i];
        switch (m) {
            case 0: return x;
            case 1: return y;
            case 2: return x * x;
            case 3: return y * y;
            default: return x * y;
        }
    };
    tbb::parallel_for(0, height, [&](int y) {
        for (int x = 0; x < width; ++x) {
            double s[nm] = {}, wsum = 0.0;
            for (int k = std::max(-radius, -x); k <= std::min(radius, width - 1 - x); ++k) {
                const std::size_t i = static_cast<std::size_t>(y) * width + (x + k);
                const double w = g[k + radius];
                wsum += w;
                for (int m = 0; m < nm; ++m) s[m] += w * moment(i, m);
            }
            const std::size_t o = (static_cast<std::size_t>(y) * width + x) * nm;
            for (int m = 0; m < nm; ++m) tmp[o + m] = s[m] / wsum;
        }
    });
    tbb::parallel_for(0, height, [&](int y) {
        for (int x = 0; x < width; ++x) {
            double s[nm] = {}, wsum = 0.0;
            for (int k = std::max(-radius, -y); k <= std::min(radius, height - 1 - y); ++k) {
                const std::size_t o = (static_cast<std::size_t>(y + k) * width + x) * nm;
                const double w = g[k + radius];
                wsum += w;
                for (int m = 0; m < nm; ++m) s[m] += w * tmp[o + m];
            }
            const std::size_t o = (static_cast<std::size_t>(y) * width + x) * nm;
            for (int m = 0; m < nm; ++m) mom[o + m] = s[m] / wsum;
        }
    });
    std::vector<double>& out = sc.map;
    tbb::parallel_for(std::size_t(0), np, [&](std::size_t i) {
        const double* m = &mom[i * nm];
        const double va = std::max(0.0, m[2] - m[0] * m[0]), vb = std::max(0.0, m[3] - m[1] * m[1]);
        const double cov = m[4] - m[0] * m[1];
        out[i] = ((2 * m[0] * m[1] + c1) * (2 * cov + c2)) / ((m[0] * m[0] + m[1] * m[1] + c1) * (va + vb + c2));
    });
}

}  // namespace

std::vector<double> ssim_map(std::span<const float> a, std::span<const float> b, int width, int height) {
    CompareScratch sc;
    ssim_map_into(a, b, width, height, sc);
    return std::move(sc.map);
}

ImagePairError compare_xray(const XrayImage& reference, const XrayImage& test, double normalisation, bool ssim) {
    if (reference.width != test.width || reference.height != test.height ||
        reference.value.size() != test.value.size())
        throw Error("error metric: images of " + std::to_string(reference.width) + " x " +
                    std::to_string(reference.height) + " and " + std::to_string(test.width) + " x " +
                    std::to_string(test.height) + " pixels cannot be compared");
    if (!(normalisation > 0.0) || !std::isfinite(normalisation))
        throw Error("error metric: the normalisation must be positive and finite");
    const std::size_t np = reference.value.size();
    const double inv = 1.0 / normalisation;
    ImagePairError e;
    double sum = 0.0;
    for (std::size_t i = 0; i < np; ++i) {
        if (reference.value[i] == 0.0f && test.value[i] == 0.0f) continue;
        const double d = (double(reference.value[i]) - double(test.value[i])) * inv;
        sum += d * d;
        ++e.observed;
    }
    if (e.observed == 0) return e;
    e.mse = sum / double(e.observed);
    if (!ssim) return e;
    thread_local CompareScratch sc;
    sc.a.resize(np);
    sc.b.resize(np);
    std::vector<float>& a = sc.a;
    std::vector<float>& b = sc.b;
    for (std::size_t i = 0; i < np; ++i) {
        a[i] = static_cast<float>(reference.value[i] * inv);
        b[i] = static_cast<float>(test.value[i] * inv);
    }
    ssim_map_into(a, b, reference.width, reference.height, sc);
    const std::vector<double>& map = sc.map;
    double ssum = 0.0;
    for (std::size_t i = 0; i < np; ++i)
        if (reference.value[i] != 0.0f || test.value[i] != 0.0f) ssum += map[i];
    e.ssim = ssum / double(e.observed);
    return e;
}

XrayImage difference_image(const XrayImage& reference, const XrayImage& test, double normalisation, double gain) {
    if (reference.value.size() != test.value.size() || reference.width != test.width)
        throw Error("error metric: a difference image needs two images of one size");
    XrayImage d;
    d.resize(reference.width, reference.height);
    for (std::size_t i = 0; i < d.value.size(); ++i)
        d.value[i] = static_cast<float>(
            std::min(1.0, gain * std::abs(double(reference.value[i]) - double(test.value[i])) / normalisation));
    return d;
}

XrayErrorMetric::XrayErrorMetric(Renderer& reference, const Bounds& bounds, XrayErrorOptions options)
    : bounds_(bounds), options_(std::move(options)) {
    const std::size_t nr = options_.ramps.size();
    if (nr == 0 || nr > Renderer::max_xray_ramps)
        throw Error("error metric: 1 to " + std::to_string(Renderer::max_xray_ramps) + " ramps, not " +
                    std::to_string(nr));
    if (options_.ramp_names.empty())
        for (std::size_t r = 0; r < nr; ++r) options_.ramp_names.push_back("ramp " + std::to_string(r));
    if (options_.ramp_names.size() != nr) throw Error("error metric: one name a ramp");
    if (options_.size < 1) throw Error("error metric: the image size must be at least 1");
    if (!options_.directions.empty()) {
        directions_ = options_.directions;
        options_.views = static_cast<int>(directions_.size());
    } else {
        if (options_.views < 1 || options_.views > max_error_views)
            throw Error("--views must be 1 to " + std::to_string(max_error_views) + ", got " +
                        std::to_string(options_.views));
        directions_ = hemisphere_view_directions();
        directions_.resize(static_cast<std::size_t>(options_.views));
    }
    if (options_.keep_view_bytes > 0) keep_views(reference, options_.keep_view_bytes);
    reference_seconds_ = render_all(reference, reference_);
    for (const XrayImage& image : reference_) normalisation_.push_back(xray_normalisation(std::span(&image, 1)));
    scratch_ = reference_;  // the first measure() then finds its image memory faulted in
}

namespace {
/// View v's images, one a ramp, into out[v * ramps ..], from the renderer's kept views when
/// `kept`; returns the seconds it took.
double render_view(Renderer& renderer, const Bounds& bounds, const glm::dvec3& direction, const XrayErrorOptions& o,
                   std::size_t v, std::vector<XrayImage>& out, bool kept = false) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t nr = o.ramps.size();
    const std::span<XrayImage> images(out.data() + v * nr, nr);
    if (kept)
        renderer.render_kept_xray(v, o.ramps, o.render, images);
    else
        renderer.render_xray(error_view_camera(bounds, direction, o.size), o.ramps, o.render, images);
    return seconds_since(t0);
}
}  // namespace

std::size_t XrayErrorMetric::keep_views(Renderer& test, std::size_t max_bytes) {
    std::vector<Camera> cameras;
    for (const glm::dvec3& d : directions_) cameras.push_back(error_view_camera(bounds_, d, options_.size));
    const std::size_t kept = test.keep_views(cameras, max_bytes);
    kept_in_ = &test;
    kept_id_ = test.kept_views_id();
    return kept;
}

double XrayErrorMetric::render_all(Renderer& renderer, std::vector<XrayImage>& out) const {
    out.resize(directions_.size() * options_.ramps.size());
    const bool kept = views_kept_in(renderer);
    double seconds = 0.0;
    for (std::size_t v = 0; v < directions_.size(); ++v)
        seconds += render_view(renderer, bounds_, directions_[v], options_, v, out, kept);
    return seconds;
}

bool XrayErrorMetric::views_kept_in(const Renderer& test) const {
    return &test == kept_in_ && test.kept_views_id() == kept_id_ && test.kept_view_count() == directions_.size();
}

XrayError XrayErrorMetric::measure(Renderer& test, std::vector<XrayImage>* images, double give_up_at) {
    std::vector<XrayImage>& decimated = images ? *images : scratch_;
    XrayError e;
    const std::size_t nr = options_.ramps.size();
    const double n_pairs = double(directions_.size() * nr);
    decimated.resize(directions_.size() * nr);
    double sum = 0.0;
    const bool kept = views_kept_in(test);
    // View by view, each compared once rendered (the same sum, in the same order, as
    // rendering all first): the sum so far is a lower bound of the whole.
    for (std::size_t v = 0; v < directions_.size(); ++v) {
        e.render_seconds += render_view(test, bounds_, directions_[v], options_, v, decimated, kept);
        const auto t1 = std::chrono::steady_clock::now();
        for (std::size_t r = 0; r < nr; ++r) {
            const std::size_t i = v * nr + r;
            ViewError ve{directions_[v], r,
                         compare_xray(reference_[i], decimated[i], normalisation_[i], options_.ssim)};
            sum += ve.pair.mse;
            e.max_view_error = std::max(e.max_view_error, ve.pair.error());
            e.views.push_back(ve);
        }
        e.compare_seconds += seconds_since(t1);
        e.error = std::sqrt(sum / n_pairs);
        if (e.error >= give_up_at && v + 1 < directions_.size()) {
            e.complete = false;
            return e;
        }
    }
    return e;
}

}  // namespace polyvol
