// SPDX-License-Identifier: MIT
#pragma once
/// Bucket boundaries (paper section 3.2) and the vertex -> bucket map.
///
/// Boundaries are strictly increasing finite values b_0 < b_1 < ... < b_{n-1}.
/// Bucket semantics, which every strategy and the decimation rule share:
///   bucket_of(v) = number of boundaries <= v   (std::upper_bound over the boundaries)
/// so bucket 0 is (-inf, b_0), bucket k is [b_{k-1}, b_k), bucket n is [b_{n-1}, +inf):
/// a value equal to a boundary belongs to the bucket above it. A non-finite value (NaN,
/// inf) maps to `nonfinite_bucket`: the rule always keeps such a vertex, and its finite
/// neighbours too (their bucket differs).
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "polyvol/decimate/histogram.hpp"

namespace polyvol {

using Bucket = std::uint16_t;
inline constexpr Bucket nonfinite_bucket = 0xffff;
inline constexpr std::size_t max_boundaries = 0xfffe;

/// bucket_of(v) for every value (parallel; the same result on any thread count).
/// Throws polyvol::Error when the boundaries are not valid (see check_boundaries).
std::vector<Bucket> bucket_of(std::span<const double> values, std::span<const double> boundaries);
/// One value; the boundaries are taken as valid (not checked).
Bucket bucket_of(double value, std::span<const double> boundaries);

/// Throws polyvol::Error unless the boundaries are finite, strictly increasing and at most
/// max_boundaries; `what` names them in the message (e.g. "--boundaries").
void check_boundaries(std::span<const double> boundaries, std::string_view what = "boundaries");

enum class Strategy {
    uniform_range,      ///< N buckets of equal width over the range: N - 1 boundaries
    uniform_histogram,  ///< N buckets of equal smoothed-histogram mass: N - 1 boundaries
    curvature,          ///< N boundaries at the bins of largest |curvature|
    features,           ///< N boundaries on both sides of histogram features
    transfer_function,  ///< one boundary per transfer-function control point
    user,               ///< boundaries given as values
};
/// "uniform-range", "uniform-histogram", "curvature", "features", "tf", "user".
std::string_view strategy_name(Strategy s);
/// Inverse of strategy_name; throws polyvol::Error listing the names.
Strategy parse_strategy(std::string_view name);
/// Whether the strategy takes the count N (the first four).
bool strategy_takes_count(Strategy s);

/// 1. Uniform by range: min + k (max - min) / N for k = 1 .. N-1 (N >= 1 buckets).
std::vector<double> uniform_range_boundaries(double min, double max, int n_buckets);
/// 2. Uniform by histogram: b_k = the smallest x with C(x) = k / N of the smoothed mass,
/// k = 1 .. N-1, where C is the cumulative smoothed histogram with each bin's mass spread
/// evenly over the bin (piecewise linear). Repeated values (possible only where the mass
/// is zero) are merged, so fewer than N - 1 boundaries may come back.
std::vector<double> uniform_histogram_boundaries(const Histogram& h, int n_buckets);

/// Curvature of the smoothed histogram: c[i] = h[i-1] - 2 h[i] + h[i+1] for i = 1..254;
/// c[0] = c[255] = 0 (the end bins have no curvature and never hold a boundary).
std::array<double, histogram_bins> histogram_curvature(const Histogram& h);

/// 3. Histogram curvature: the centres of the N bins of largest |c[i]| (ties: lower bin
/// first; bins with c = 0 never), sorted. Fewer when fewer bins have c != 0.
std::vector<double> curvature_boundaries(const Histogram& h, int n_boundaries);

/// 4. Histogram features. Repeat until N boundaries or no candidate is left:
///  - the centre m is the bin of largest |c| (ties: lower bin) with c[m] != 0 that is
///    neither inside a feature found before nor holding a boundary;
///  - from m, scan left (m-1, m-2, ..., 1) for the first peak of the curvature of
///    opposite sign: with s = sign c[m] and q = -s c, the first i with q[i] > 0,
///    q[i] >= q[i-1] and q[i] >= q[i+1]; likewise scan right (m+1, ..., 254);
///  - each side found puts a boundary at its bin's centre (left first; a bin that already
///    holds a boundary gets no second one), and the bins from the left to the right peak
///    (or to the end of the scan when a side has none) form the feature.
/// The result is sorted; when the last feature would overshoot N, its right side is dropped.
std::vector<double> feature_boundaries(const Histogram& h, int n_boundaries);

/// 5. Transfer function: one boundary per control-point value (sorted, repeats merged;
/// values outside the data range are kept and do not change the decimation).
/// Throws polyvol::Error on a non-finite value.
std::vector<double> transfer_function_boundaries(std::span<const double> control_points);

/// 6. User boundaries: checked (check_boundaries) and returned as given.
std::vector<double> user_boundaries(std::span<const double> values);

/// Any strategy's boundaries thinned to the subset with the given indices (into
/// `boundaries`); throws polyvol::Error on an index out of range or repeated.
std::vector<double> thin_boundaries(std::span<const double> boundaries, std::span<const int> keep);

/// The boundaries of a counted strategy (the first four) at parameter N.
/// Throws polyvol::Error when N < 1 or the strategy takes no count.
std::vector<double> strategy_boundaries(Strategy s, const Histogram& h, int n);

}  // namespace polyvol
