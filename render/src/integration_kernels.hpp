// SPDX-License-Identifier: MIT
#pragma once
/// The inline kernels of the exact segment integral (segment_integration.hpp), shared by the
/// library functions (segment_integration.cpp) and the compositor's hot path (composite.cpp),
/// so both evaluate the same series and nodes.
///
/// One linear piece of length L: extinction a -> b, colour c0 -> c1, in dimensionless form
/// u = t / L, tau(u) = alpha u + eta u^2 with alpha = a L, eta = (b - a) L / 2, total optical
/// depth alpha + eta. Integrating by parts,
///   emission = c1 (1 - T) + (c1 - c0) * mean_expm1,   mean_expm1 = integral_0^1 (e^-tau(u) - 1) du.
#include <cmath>

#include <glm/vec3.hpp>

#include "polyvol/render/segment_integration.hpp"

namespace polyvol::render_detail {

inline constexpr double small_depth = 0.01;  // cubic Taylor series up to this optical depth
inline constexpr double sub_depth = 0.5;     // 5-point Gauss-Lobatto up to this; sub-pieces beyond

// The kernels below take a double or a vector of doubles (GCC vector extensions, the
// compositor's pixel lanes): one text, so a lane computes what the scalar path does, to the
// bit. always_inline: a vector never crosses a call (whose ABI would depend on the target).

/// e^x - 1 for x in [-0.5, 0.5] by its Taylor series to x^11, evaluated by Estrin's scheme
/// (four dependent multiply-adds instead of Horner's eleven): truncation below
/// 0.5^11 / 12! < 3e-12 relative, no library call in the hot loop.
template <class V>
[[gnu::always_inline]] inline V expm1_small(V x) {
    const V x2 = x * x, x4 = x2 * x2, x8 = x4 * x4;
    const V a0 = 1.0 + x * (1.0 / 2.0), a1 = 1.0 / 6.0 + x * (1.0 / 24.0);
    const V a2 = 1.0 / 120.0 + x * (1.0 / 720.0), a3 = 1.0 / 5040.0 + x * (1.0 / 40320.0);
    const V a4 = 1.0 / 362880.0 + x * (1.0 / 3628800.0);
    constexpr double a5 = 1.0 / 39916800.0;
    const V b0 = a0 + a1 * x2, b1 = a2 + a3 * x2, b2 = a4 + a5 * x2;
    return x * ((b0 + b1 * x4) + b2 * x8);
}

/// e^x - 1 for x in [-0.01, 0.01] to x^6: truncation below 0.01^6 / 7! < 2e-16 relative.
template <class V>
[[gnu::always_inline]] inline V expm1_tiny(V x) {
    const V x2 = x * x;
    const V a0 = 1.0 + x * (1.0 / 2.0), a1 = 1.0 / 6.0 + x * (1.0 / 24.0);
    const V a2 = 1.0 / 120.0 + x * (1.0 / 720.0);
    return x * (a0 + x2 * (a1 + x2 * a2));
}

/// mean_expm1 for alpha + eta <= small_depth: e^-tau - 1 = -tau + tau^2/2 - tau^3/6 + O(tau^4),
/// each power of the quadratic tau(u) integrated exactly; the rest is below tau^4 / 24.
template <class V>
[[gnu::always_inline]] inline V mean_expm1_series(V alpha, V eta) {
    const V j1 = alpha * 0.5 + eta * (1.0 / 3.0);
    const V j2 = alpha * alpha * (1.0 / 3.0) + alpha * eta * 0.5 + eta * eta * 0.2;
    const V j3 = alpha * alpha * (alpha * 0.25 + eta * 0.6) + eta * eta * (alpha * 0.5 + eta * (1.0 / 7.0));
    return -j1 + j2 * 0.5 - j3 * (1.0 / 6.0);
}

/// mean_expm1 for alpha + eta <= sub_depth by 5-point Gauss-Lobatto (nodes 0, 1/2 -+ sqrt(3/7)/2,
/// 1/2, 1; weights 1/20, 49/180, 16/45): the end values are known (0 and em1_total), so three
/// new exponentials.
template <class V>
[[gnu::always_inline]] inline V mean_expm1_lobatto(V alpha, V eta, V em1_total) {
    constexpr double x = 0.65465367070797714;  // sqrt(3/7)
    auto minus_tau = [&](double u) -> V { return -u * (alpha + eta * u); };
    const V inner = expm1_small(minus_tau(0.5 - 0.5 * x)) + expm1_small(minus_tau(0.5 + 0.5 * x));
    return 0.5 * ((1.0 / 10.0) * em1_total + (32.0 / 45.0) * expm1_small(minus_tau(0.5)) + (49.0 / 90.0) * inner);
}

/// One linear piece of optical depth at most sub_depth, added to `acc`: a, b extinction at
/// the ends (>= 0, not both 0), c0, c1 colour, L length. Returns false (and does nothing)
/// when the piece is deeper, for integrate_linear_piece's sub-pieces.
inline bool integrate_shallow_piece(double a, double b, const glm::dvec3& c0, const glm::dvec3& c1, double L,
                                    RayAccumulator& acc) {
    const double alpha = a * L, eta = 0.5 * (b - a) * L;
    const double tau = alpha + eta;
    double em1, mean;
    if (tau <= small_depth) {
        em1 = expm1_tiny(-tau);
        mean = mean_expm1_series(alpha, eta);
    } else if (tau <= sub_depth) {
        em1 = expm1_small(-tau);
        mean = mean_expm1_lobatto(alpha, eta, em1);
    } else {
        return false;
    }
    // c1 (1 - T) + (c1 - c0) mean = c1 (mean - em1) - c0 mean.
    const double w1 = mean - em1, w0 = -mean;
    acc.color += acc.transmittance * (c1 * w1 + c0 * w0);
    acc.transmittance += acc.transmittance * em1;
    return true;
}

/// The x-ray ramp at one scalar: its value g(s) = clamp((s - lo) / (hi - lo), 0, 1), its
/// antiderivative G(s) and which of its three linear pieces s is on. A falling ramp
/// (hi < lo) is the rising ramp over [-lo, -hi] at -s, its antiderivative negated (so that
/// dG/ds = g still holds and xray_piece needs no case of its own).
struct XraySample {
    double g, G;
    int piece;  // 0: before the ramp, 1: inside, 2: past it (in the ramp's own direction)
};

inline XraySample rising_xray_sample(double lo, double hi, double s) {
    const double w = hi - lo;
    if (!(s > lo)) return {0.0, 0.0, 0};
    if (!(s < hi)) return {1.0, 0.5 * w + (s - hi), 2};
    const double u = (s - lo) / w;
    return {u, 0.5 * u * (s - lo), 1};
}

inline XraySample xray_sample(const XrayRamp& r, double s) {
    if (r.hi > r.lo) return rising_xray_sample(r.lo, r.hi, s);
    XraySample x = rising_xray_sample(-r.lo, -r.hi, -s);
    x.G = -x.G;
    return x;
}

/// Exact integral of the ramp along a segment of length L whose scalar goes linearly from
/// a to b: on one piece the ramp is linear (the trapezoid is exact); across pieces
/// L (G(b) - G(a)) / (b - a), unless b - a is so small against the ramp's width that the
/// quotient would lose digits, where the trapezoid's error (below (b - a) L / width) is
/// smaller still.
inline double xray_piece(const XrayRamp& r, double s0, double s1, const XraySample& a, const XraySample& b,
                         double L) {
    const double ds = s1 - s0;
    if (a.piece == b.piece || !(std::abs(ds) > 1e-7 * std::abs(r.hi - r.lo))) return 0.5 * L * (a.g + b.g);
    return L * (b.G - a.G) / ds;
}

}  // namespace polyvol::render_detail
