// SPDX-License-Identifier: MIT
#pragma once
/// How `decimate` and `render --decimate` choose bucket boundaries from their options: one
/// place for the option checks and for strategy -> boundaries (count, target search, transfer
/// function, user list, thinning).
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "polyvol/decimate.hpp"

namespace polyvol::cli {

struct BucketChoice {
    std::string strategy;  ///< a decimate strategy name; "" = none
    int buckets = 0;
    bool buckets_given = false;
    std::vector<double> boundaries;
    std::vector<int> use;
    double target = 0.0;
    bool target_given = false;
    std::vector<std::string> keep;
    double tolerance = 0.01;  ///< --tolerance, the local baseline's
    bool tolerance_given = false;
    double linear = 0.0;  ///< --linear: polyvol's relaxation of the bucket rule
    bool linear_given = false;

    /// Registers --buckets, --boundaries, --use, --target, --keep, --tolerance and --linear (the
    /// strategy option is the command's own: --strategy or --decimate).
    void add_to(CLI::App& cmd);
    /// Call in the command's callback: records which of --buckets, --target, --tolerance and
    /// --linear were given.
    void note_given(const CLI::App& cmd);
    /// Option combinations, checked before any file is read; `flag` names the strategy option
    /// in messages; `has_tf` says whether a transfer function was given.
    void check(const std::string& flag, bool has_tf) const;
    std::vector<ImportanceRegion> regions() const;
    /// Whether the decimation fits planes to neighbourhoods (the local baseline, or --linear):
    /// it needs every grid's vertex-neighbour CSR.
    bool uses_local_fits() const { return strategy == "local" || linear_given; }
    /// A name for reports: the strategy, "+linear" when relaxed.
    std::string label() const { return linear_given ? strategy + "+linear" : strategy; }
};

struct ChosenBoundaries {
    std::vector<double> boundaries;
    std::optional<int> n;               ///< the strategy's N, where it has one
    std::optional<TargetResult> target; ///< with --target
    double search_seconds = 0.0;
};

/// Boundaries for a bucket strategy (not the local baseline). `decimation_of` gives the
/// fraction of faces a set of boundaries removes (for --target); `tf_points` the transfer
/// function's control-point values (for --strategy tf).
ChosenBoundaries choose_boundaries(const BucketChoice& choice, const Histogram& hist,
                                   std::span<const double> tf_points,
                                   const std::function<double(std::span<const double>)>& decimation_of);

}  // namespace polyvol::cli
