// SPDX-License-Identifier: MIT
#include "polyvol/render/segment_integration.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace polyvol {

namespace {

constexpr double gl4_x[4] = {-0.86113631159405258, -0.33998104358485626, 0.33998104358485626,
                             0.86113631159405258};
constexpr double gl4_w[4] = {0.34785484513745386, 0.65214515486254614, 0.65214515486254614,
                             0.34785484513745386};

// 5-point Gauss-Lobatto on [-1, 1]: nodes +-1 (weight 1/10), +-sqrt(3/7) (49/90), 0 (32/45).
constexpr double lobatto5_x = 0.65465367070797714;
constexpr double lobatto5_end = 1.0 / 10.0;
constexpr double lobatto5_inner = 49.0 / 90.0;
constexpr double lobatto5_mid = 32.0 / 45.0;

constexpr double small_depth = 0.01;   // a cubic Taylor series up to this optical depth
constexpr double sub_depth = 0.5;      // optical depth of one 4-node sub-piece
constexpr double deep = 40.0;          // e^-40: nothing past this counts
constexpr int max_sub = 96;

/// e^x - 1 for x in [-0.5, 0.5] by its Taylor series to x^11, evaluated by Estrin's scheme
/// (four dependent multiply-adds instead of Horner's eleven): truncation below
/// 0.5^11 / 12! < 3e-12 relative, no library call in the hot loop.
inline double expm1_small(double x) {
    const double x2 = x * x, x4 = x2 * x2, x8 = x4 * x4;
    const double a0 = 1.0 + x * (1.0 / 2.0), a1 = 1.0 / 6.0 + x * (1.0 / 24.0);
    const double a2 = 1.0 / 120.0 + x * (1.0 / 720.0), a3 = 1.0 / 5040.0 + x * (1.0 / 40320.0);
    const double a4 = 1.0 / 362880.0 + x * (1.0 / 3628800.0), a5 = 1.0 / 39916800.0;
    const double b0 = a0 + a1 * x2, b1 = a2 + a3 * x2, b2 = a4 + a5 * x2;
    return x * ((b0 + b1 * x4) + b2 * x8);
}

/// e^x - 1 for x in [-0.01, 0.01] to x^6: truncation below 0.01^6 / 7! < 2e-16 relative.
inline double expm1_tiny(double x) {
    const double x2 = x * x;
    const double a0 = 1.0 + x * (1.0 / 2.0), a1 = 1.0 / 6.0 + x * (1.0 / 24.0);
    const double a2 = 1.0 / 120.0 + x * (1.0 / 720.0);
    return x * (a0 + x2 * (a1 + x2 * a2));
}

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

/// integral_0^L (e^-tau(t) - 1) dt; em1_total = e^-tau(L) - 1.
double integral_expm1(const Depth& tau, double length, double tau_total, double em1_total) {
    if (tau_total <= small_depth) {
        // e^-tau - 1 = -tau + tau^2/2 - tau^3/6 + O(tau^4), each power of the quadratic
        // tau = a t + h t^2 integrated exactly; the rest is below tau^4 L / 24.
        const double a = tau.a, H = tau.h * length, L = length;
        const double L2 = L * L;
        const double i1 = L2 * (a * 0.5 + H * (1.0 / 3.0));
        const double i2 = L2 * L * (a * a * (1.0 / 3.0) + a * H * 0.5 + H * H * 0.2);
        const double i3 = L2 * L2 * (a * a * a * 0.25 + a * a * H * 0.6 + a * H * H * 0.5 + H * H * H * (1.0 / 7.0));
        return -i1 + i2 * 0.5 - i3 * (1.0 / 6.0);
    }
    if (tau_total <= sub_depth) {
        // 5-point Gauss-Lobatto: the end values are known (0 and em1_total): three new nodes.
        const double m = 0.5 * length, r = 0.5 * length;
        return r * (lobatto5_end * em1_total + lobatto5_mid * expm1_small(-tau(m)) +
                    lobatto5_inner * (expm1_small(-tau(m - r * lobatto5_x)) + expm1_small(-tau(m + r * lobatto5_x))));
    }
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
    const double tau_total = 0.5 * (sigma0 + sigma1) * length;
    const Depth tau{sigma0, (sigma1 - sigma0) / (2.0 * length)};
    const double em1 = tau_total <= small_depth ? expm1_tiny(-tau_total)
                       : tau_total <= sub_depth ? expm1_small(-tau_total)
                                                : std::expm1(-tau_total);
    const double one_minus_t = -em1;
    glm::dvec3 emission = c1 * one_minus_t;
    if (c1 != c0) emission += (c1 - c0) * (integral_expm1(tau, length, tau_total, em1) / length);
    acc.color += acc.transmittance * emission;
    acc.transmittance *= 1.0 - one_minus_t;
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
    double cut[4] = {0.0, 0.0, 0.0, 1.0};
    int n = 1;
    for (double k : {ramp.lo, ramp.hi}) {
        if ((k > s0 && k < s1) || (k < s0 && k > s1)) cut[n++] = (k - s0) / (s1 - s0);
    }
    cut[n++] = 1.0;
    if (n == 4 && cut[1] > cut[2]) std::swap(cut[1], cut[2]);
    double sum = 0.0;
    for (int i = 0; i + 1 < n; ++i) {
        const double u0 = cut[i], u1 = cut[i + 1];
        sum += 0.5 * (u1 - u0) * (ramp.at(s0 + (s1 - s0) * u0) + ramp.at(s0 + (s1 - s0) * u1));
    }
    return sum * length;
}

}  // namespace polyvol
