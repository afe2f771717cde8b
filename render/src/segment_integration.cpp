// SPDX-License-Identifier: MIT
#include "polyvol/render/segment_integration.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "integration_kernels.hpp"

namespace polyvol {

namespace {

constexpr double gl4_x[4] = {-0.86113631159405258, -0.33998104358485626, 0.33998104358485626,
                             0.86113631159405258};
constexpr double gl4_w[4] = {0.34785484513745386, 0.65214515486254614, 0.65214515486254614,
                             0.34785484513745386};

using render_detail::expm1_small;
using render_detail::sub_depth;
constexpr double deep = 40.0;          // e^-40: nothing past this counts
constexpr int max_sub = 96;

/// The optical depth tau(t) = sigma0 t + (sigma1 - sigma0) t^2 / (2 L).
struct Depth {
    double a;  // sigma0
    double h;  // (sigma1 - sigma0) / (2 L)
    double operator()(double t) const { return t * (a + h * t); }
    /// t where tau(t) = target (tau is increasing since sigma >= 0).
    double inverse(double target, double length) const {
        if (std::abs(h) * length < 1e-12 * std::max(a, 1e-300)) return target / a;
        // h t^2 + a t - target = 0, stable root.
        const double disc = std::sqrt(std::max(a * a + 4.0 * h * target, 0.0));
        return std::min(length, 2.0 * target / (a + disc));
    }
};

/// Sub-piece boundaries t_0 = 0 < t_1 < ... by optical depth; calls f(ta, tb) for each.
/// Returns the t past which nothing was integrated (L, or where tau passed `deep`).
template <class F>
double for_each_subpiece(const Depth& tau, double length, double tau_total, F&& f) {
    if (tau_total <= sub_depth) {
        f(0.0, length);
        return length;
    }
    const int n = std::min(max_sub, static_cast<int>(std::ceil(std::min(tau_total, deep) / sub_depth)));
    const double step = std::min(tau_total, deep) / n;
    double ta = 0.0;
    for (int i = 1; i <= n; ++i) {
        const double tb = (i == n && tau_total <= deep) ? length : tau.inverse(step * i, length);
        f(ta, std::max(ta, tb));  // always called: callers count sub-pieces
        ta = std::max(ta, tb);
    }
    return ta;
}

/// integral_0^L (e^-tau(t) - 1) dt for a piece deeper than sub_depth.
double integral_expm1_deep(const Depth& tau, double length, double tau_total) {
    // Sub-pieces of equal optical depth `step`: sub-piece k starts at optical depth k step,
    // so e^-tau(t) = e^-(k step) e^-(tau(t) - k step) with the second factor's exponent in
    // [0, step], step <= 0.5: one library exponential for the whole piece.
    double sum = 0.0;
    const double step_depth = std::min(tau_total, deep) /
                              std::min(max_sub, static_cast<int>(std::ceil(std::min(tau_total, deep) / sub_depth)));
    const double e_step = std::exp(-step_depth);
    double e_start = 1.0, depth_start = 0.0;
    const double reached = for_each_subpiece(tau, length, tau_total, [&](double ta, double tb) {
        const double m = 0.5 * (ta + tb), r = 0.5 * (tb - ta);
        double s = 0.0;
        for (int k = 0; k < 4; ++k) {
            const double d = tau(m + r * gl4_x[k]) - depth_start;
            s += gl4_w[k] * (e_start * (1.0 + expm1_small(-d)) - 1.0);
        }
        sum += r * s;
        e_start *= e_step;
        depth_start += step_depth;
    });
    return sum - (length - reached);  // past `deep`, e^-tau - 1 is -1
}

}  // namespace

void integrate_linear_piece(double sigma0, double sigma1, const glm::dvec3& c0,
                            const glm::dvec3& c1, double length, RayAccumulator& acc) {
    if (!(length > 0.0)) return;
    if (sigma0 <= 0.0 && sigma1 <= 0.0) return;
    if (render_detail::integrate_shallow_piece(sigma0, sigma1, c0, c1, length, acc)) return;
    const double tau_total = 0.5 * (sigma0 + sigma1) * length;
    const Depth tau{sigma0, (sigma1 - sigma0) / (2.0 * length)};
    const double em1 = std::expm1(-tau_total);
    glm::dvec3 emission = c1 * -em1;
    if (c1 != c0) emission += (c1 - c0) * (integral_expm1_deep(tau, length, tau_total) / length);
    acc.color += acc.transmittance * emission;
    acc.transmittance *= 1.0 + em1;
}

int integrate_segment(const TransferFunction& tf, double s0, double s1, double length,
                      RayAccumulator& acc) {
    if (!(length > 0.0)) return 0;
    const double* kv = tf.knots().data();
    const double* ks = tf.knot_extinction().data();
    const glm::dvec3* kc = tf.knot_rgb().data();
    const std::size_t n = tf.knots().size();
    // Interval i holds values in [kv[i-1], kv[i]): 0 below the first knot, n above the last,
    // where the curves are constant.
    auto interval = [&](double s) { return tf.interval_of(s); };
    const double* kinv = tf.knot_inverse_width().data();
    auto at = [&](std::size_t i, double s, double& sig, glm::dvec3& rgb) {
        if (i == 0) { sig = ks[0]; rgb = kc[0]; return; }
        if (i == n) { sig = ks[n - 1]; rgb = kc[n - 1]; return; }
        const double t = (s - kv[i - 1]) * kinv[i];
        sig = ks[i - 1] + (ks[i] - ks[i - 1]) * t;
        rgb = kc[i - 1] + (kc[i] - kc[i - 1]) * t;
    };
    const std::size_t i0 = interval(s0), i1 = interval(s1);
    double sig0, sig1;
    glm::dvec3 c0, c1;
    if (i0 == i1) {  // the common case: no control point inside the segment
        at(i0, s0, sig0, c0);
        at(i1, s1, sig1, c1);
        if (sig0 <= 0.0 && sig1 <= 0.0) return 0;
        integrate_linear_piece(sig0, sig1, c0, c1, length, acc);
        return 1;
    }
    // Split at the knots crossed, in the order the segment meets them.
    at(i0, s0, sig0, c0);
    int pieces = 0;
    double t_prev = 0.0;
    auto piece_to = [&](double t_next, double sig_next, const glm::dvec3& c_next) {
        if (sig0 > 0.0 || sig_next > 0.0) {
            integrate_linear_piece(sig0, sig_next, c0, c_next, t_next - t_prev, acc);
            ++pieces;
        }
        t_prev = t_next;
        sig0 = sig_next;
        c0 = c_next;
    };
    const double inv = length / (s1 - s0);
    if (i1 > i0) {
        for (std::size_t k = i0; k < i1; ++k) piece_to((kv[k] - s0) * inv, ks[k], kc[k]);
    } else {
        for (std::size_t k = i0; k-- > i1;) piece_to((kv[k] - s0) * inv, ks[k], kc[k]);
    }
    at(i1, s1, sig1, c1);
    piece_to(length, sig1, c1);
    return pieces;
}

void integrate_media_segment(const TransferFunction& tf, std::span<const double> s0,
                             std::span<const double> s1, double length, RayAccumulator& acc) {
    if (!(length > 0.0) || s0.empty()) return;
    if (s0.size() == 1) {
        integrate_segment(tf, s0[0], s1[0], length, acc);
        return;
    }
    // Split points: every t where some medium's scalar crosses a knot.
    std::vector<double> cuts{0.0, length};
    const auto& kv = tf.knots();
    for (std::size_t g = 0; g < s0.size(); ++g) {
        const double lo = std::min(s0[g], s1[g]), hi = std::max(s0[g], s1[g]);
        for (double k : kv)
            if (k > lo && k < hi) cuts.push_back((k - s0[g]) / (s1[g] - s0[g]) * length);
    }
    std::sort(cuts.begin(), cuts.end());
    const std::size_t m = s0.size();
    auto medium = [&](double t, double& sigma, glm::dvec3& emission) {
        sigma = 0.0;
        emission = glm::dvec3(0.0);
        for (std::size_t g = 0; g < m; ++g) {
            const double s = s0[g] + (s1[g] - s0[g]) * (t / length);
            const double sg = tf.extinction_at(s);
            sigma += sg;
            emission += sg * tf.rgb_at(s);
        }
    };
    for (std::size_t p = 0; p + 1 < cuts.size(); ++p) {
        const double ta = cuts[p], L = cuts[p + 1] - cuts[p];
        if (!(L > 0.0)) continue;
        double sa, sb, sm;
        glm::dvec3 ea, eb, em;
        medium(ta, sa, ea);
        medium(ta + L, sb, eb);
        if (sa <= 0.0 && sb <= 0.0) continue;
        medium(ta + 0.5 * L, sm, em);
        (void)sm;
        // Emission density is quadratic in t on the piece: Lagrange through 0, L/2, L.
        auto e_at = [&](double u) {  // u in [0, 1]
            return ea * ((1 - u) * (1 - 2 * u)) + em * (4 * u * (1 - u)) + eb * (u * (2 * u - 1));
        };
        const double tau_total = 0.5 * (sa + sb) * L;
        const Depth tau{sa, (sb - sa) / (2.0 * L)};
        glm::dvec3 sum(0.0);
        for_each_subpiece(tau, L, tau_total, [&](double a, double b) {
            const double mid = 0.5 * (a + b), r = 0.5 * (b - a);
            for (int k = 0; k < 4; ++k) {
                const double t = mid + r * gl4_x[k];
                sum += (gl4_w[k] * r * std::exp(-tau(t))) * e_at(t / L);
            }
        });
        acc.color += acc.transmittance * sum;
        acc.transmittance *= std::exp(-tau_total);
    }
}

double XrayRamp::at(double s) const { return std::clamp((s - lo) / (hi - lo), 0.0, 1.0); }

double xray_segment(const XrayRamp& ramp, double s0, double s1, double length) {
    if (!(length > 0.0)) return 0.0;
    using namespace render_detail;
    return xray_piece(ramp, s0, s1, xray_sample(ramp, s0), xray_sample(ramp, s1), length);
}

}  // namespace polyvol
