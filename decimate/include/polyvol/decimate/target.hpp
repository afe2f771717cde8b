// SPDX-License-Identifier: MIT
#pragma once
/// Target rate: the strategy parameter N whose decimation comes closest to a wanted one.
#include <functional>
#include <span>
#include <vector>

#include "polyvol/decimate/buckets.hpp"

namespace polyvol {

struct TargetResult {
    int n = 0;                     ///< the parameter chosen
    double reached = 0.0;          ///< its decimation (fraction of faces removed)
    std::vector<double> boundaries;
    int evaluations = 0;           ///< how many N were tried
};

/// Searches N in [n_min, n_max] for the decimation closest to `wanted` (0..1; ties go to
/// the smaller N). Decimation is not assumed monotone in N: every N of a coarse,
/// roughly geometric ladder (n_min, then x1.25 rounded up, n_max) is evaluated, then every
/// N strictly between the best rung's two neighbouring rungs. `boundaries(n)` gives the
/// boundaries at N, `evaluate(boundaries)` their decimation; N giving the same boundaries
/// as one tried before is not evaluated again.
/// Throws polyvol::Error when wanted is outside 0..1 or the range is empty or n_min < 1.
TargetResult find_target(double wanted, int n_min, int n_max,
                         const std::function<std::vector<double>(int)>& boundaries,
                         const std::function<double(std::span<const double>)>& evaluate);

/// `evaluate(sets)`: per boundary set, the decimation of each variant.
using BatchEvaluation =
    std::function<std::vector<std::vector<double>>(std::span<const std::vector<double>> boundary_sets)>;

/// find_target for several variants of one rule at once (a strategy plain and relaxed at
/// several tolerances), the boundary sets evaluated in two batches (the ladder's rungs, then
/// every variant's refinement) so that an evaluation can share one pass over the mesh among
/// many sets; each set is evaluated once for all the variants. Each variant's result is what
/// find_target with its own evaluation gives (its ladder, then the N between its own best
/// rung's neighbours; `evaluations` counts the boundary sets it considered).
std::vector<TargetResult> find_targets(double wanted, int n_min, int n_max, std::size_t n_variants,
                                       const std::function<std::vector<double>(int)>& boundaries,
                                       const BatchEvaluation& evaluate);

/// Default search range of a counted strategy: 1..256 for the uniform ones (buckets; one
/// bucket removes every vertex that is not exterior, the most the rule can),
/// 1..254 for curvature and features (boundaries; 254 bins can hold one).
std::pair<int, int> target_range(Strategy s);

/// Throws polyvol::Error unless 0 <= wanted <= 1 (and finite).
void check_target(double wanted);

}  // namespace polyvol
