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

    /// Registers --buckets, --boundaries, --use, --target and --keep (the strategy option is
    /// the command's own: --strategy or --decimate).
    void add_to(CLI::App& cmd);
    /// Call in the command's callback: records which of --buckets and --target were given.
    void note_given(const CLI::App& cmd);
    /// Option combinations, checked before any file is read; `flag` names the strategy option
    /// in messages; `has_tf` says whether a transfer function was given.
    void check(const std::string& flag, bool has_tf) const;
    std::vector<ImportanceRegion> regions() const;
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
