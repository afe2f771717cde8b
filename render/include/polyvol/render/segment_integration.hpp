// SPDX-License-Identifier: MIT
#pragma once
/// The emission-absorption integral over one ray segment, for a piecewise-linear transfer
/// function, front to back:
///
///   C += T * integral_0^L sigma(t) c(t) exp(-tau(t)) dt,   T *= exp(-tau(L)),
///   tau(t) = integral_0^t sigma,
///
/// where the scalar varies linearly along the segment. The segment is split where the scalar
/// crosses a control point, so on each piece sigma and c are linear in t and tau is
/// quadratic. Integrating by parts,
///
///   integral sigma c e^-tau = c1 (1 - e^-tau(L)) + (c1 - c0) / L * integral_0^L (e^-tau(t) - 1) dt,
///
/// both terms free of cancellation (expm1). The transmittance is exact. The last integral
/// has a smooth integrand: when tau(L) <= 0.01 it is the cubic Taylor series of e^-tau - 1,
/// integrated exactly (truncation below tau^4 L / 24); when tau(L) <= 0.5, 5-node
/// Gauss-Lobatto (its end nodes are e^0 and the transmittance, known: three new exponentials);
/// otherwise 4-node Gauss-Legendre on sub-pieces chosen by optical depth, not by length,
/// each of optical depth at most 0.5 (nothing past optical depth 40, where e^-tau < 5e-18). The relative error of the emission
/// is below 1e-7 (tests/test_render_integration.cpp checks it against the closed form with
/// erf and a fine Simpson rule). Several media in one piece (the "sum" overlap rule) use the same
/// sub-pieces with 4 Gauss-Legendre nodes on the product sigma_g c_g, which is quadratic.
#include <span>

#include <glm/vec3.hpp>

#include "polyvol/render/transfer_function.hpp"

namespace polyvol {

/// Colour gathered so far and the transmittance left, front to back.
struct RayAccumulator {
    glm::dvec3 color{0.0};
    double transmittance = 1.0;
};

/// One piece: sigma and colour linear from (sigma0, c0) at t = 0 to (sigma1, c1) at t = L.
void integrate_linear_piece(double sigma0, double sigma1, const glm::dvec3& c0,
                            const glm::dvec3& c1, double length, RayAccumulator& acc);

/// A segment of length L (grid units) whose scalar goes linearly from s0 to s1. Returns the
/// number of pieces that had any extinction (0: the segment was transparent and cost nothing).
int integrate_segment(const TransferFunction& tf, double s0, double s1, double length,
                      RayAccumulator& acc);

/// Several media overlapping on one segment: medium g has scalar s0[g] -> s1[g]; their
/// extinctions add and each emits its own colour. Splits at every medium's control points.
void integrate_media_segment(const TransferFunction& tf, std::span<const double> s0,
                             std::span<const double> s1, double length, RayAccumulator& acc);

/// X-ray ramp: g(s) = clamp((s - lo) / (hi - lo), 0, 1), no absorption. Rising when
/// lo < hi; falling when hi < lo (1 at and below hi, 0 at and above lo), as the error
/// metric's ramp over the values below free stream needs.
struct XrayRamp {
    double lo = 0.0;
    double hi = 1.0;
    double at(double s) const;
};

/// Exact integral of the ramp over a segment whose scalar goes linearly s0 -> s1: the
/// trapezoid on one linear piece of the ramp, the ramp's antiderivative across pieces.
double xray_segment(const XrayRamp& ramp, double s0, double s1, double length);

}  // namespace polyvol
