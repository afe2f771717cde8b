// SPDX-License-Identifier: MIT
#include "bucket_choice.hpp"

#include <chrono>
#include <cmath>


namespace polyvol::cli {

void BucketChoice::add_to(CLI::App& cmd) {
    cmd.add_option("--buckets", buckets, "N: buckets (uniform strategies) or boundaries (curvature, features)");
    cmd.add_option("--boundaries", boundaries, "Bucket boundaries for the user strategy, ascending")->delimiter(',');
    cmd.add_option("--use", use, "Keep only these boundaries (indices from 0, comma-separated)")->delimiter(',');
    cmd.add_option("--target", target, "Wanted fraction of faces removed (0..1): searches N");
    cmd.add_option("--keep", keep,
                   "Importance region kept whole: box:x0,y0,z0,x1,y1,z1 or sphere:cx,cy,cz,r, optionally GRID@ "
                   "first (repeatable)");
    cmd.add_option("--tolerance", tolerance, "Local baseline: plane-fit residual limit relative to the field's range");
    cmd.add_option("--linear", linear,
                   "Also remove vertices whose neighbourhood is linear within this fraction of the range, across "
                   "bucket boundaries (polyvol's relaxation of the paper's rule; 0.005 is a good start)");
}

void BucketChoice::note_given(const CLI::App& cmd) {
    buckets_given = cmd.count("--buckets") > 0;
    target_given = cmd.count("--target") > 0;
    tolerance_given = cmd.count("--tolerance") > 0;
    linear_given = cmd.count("--linear") > 0;
}

void BucketChoice::check(const std::string& flag, bool has_tf) const {
    if (strategy.empty()) {
        if (buckets_given || target_given || tolerance_given || linear_given || !boundaries.empty() || !use.empty() ||
            !keep.empty())
            throw Error("--buckets, --target, --tolerance, --linear, --boundaries, --use and --keep go with " + flag +
                        " STRATEGY");
        return;
    }
    const bool local = strategy == "local";
    const bool counted = !local && strategy_takes_count(parse_strategy(strategy));
    if (target_given) naming_option("--target", [&] { check_target(target); });
    if (tolerance_given && !local) throw Error("--tolerance goes with " + flag + " local");
    if (tolerance_given && !(tolerance >= 0.0 && std::isfinite(tolerance)))
        throw Error("--tolerance must be >= 0, got " + std::to_string(tolerance));
    if (linear_given && local) throw Error("--linear relaxes a bucket strategy; the local method is all plane fits");
    if (linear_given && !(linear >= 0.0 && std::isfinite(linear)))
        throw Error("--linear must be >= 0, got " + std::to_string(linear));
    (void)regions();  // a bad --keep fails before any file is read
    if (buckets_given && buckets < 1) throw Error("--buckets must be at least 1, got " + std::to_string(buckets));
    if (counted && !buckets_given && !target_given)
        throw Error(flag + " " + strategy + " needs --buckets N or --target FRACTION");
    if (buckets_given && target_given) throw Error("give --buckets or --target, not both");
    if (!counted && buckets_given)
        throw Error("--buckets goes with uniform-range, uniform-histogram, curvature or features");
    if (target_given && !counted)
        throw Error("--target needs a strategy with a bucket count (uniform-range, uniform-histogram, "
                    "curvature, features)");
    if (strategy == "user" && boundaries.empty()) throw Error(flag + " user needs --boundaries v,...");
    if (strategy != "user" && !boundaries.empty()) throw Error("--boundaries goes with " + flag + " user");
    if (strategy == "user") check_boundaries(boundaries, "--boundaries");
    if (strategy == "tf" && !has_tf) throw Error(flag + " tf needs --tf FILE");
    if (local && !use.empty()) throw Error("--use thins bucket boundaries; the local method has none");
    if (target_given && !use.empty())
        throw Error("--use and --target do not combine: thinning would change the rate the search reached");
}

std::vector<ImportanceRegion> BucketChoice::regions() const {
    std::vector<ImportanceRegion> out;
    for (const auto& k : keep) out.push_back(naming_option("--keep", [&] { return parse_region(k); }));
    return out;
}

ChosenBoundaries choose_boundaries(const BucketChoice& c, const Histogram& hist, std::span<const double> tf_points,
                                   const std::function<double(std::span<const double>)>& decimation_of) {
    const Strategy s = parse_strategy(c.strategy);
    ChosenBoundaries out;
    if (c.target_given) {
        const auto t0 = std::chrono::steady_clock::now();
        const auto [lo, hi] = target_range(s);
        out.target = find_target(
            c.target, lo, hi, [&](int n) { return strategy_boundaries(s, hist, n); }, decimation_of);
        out.boundaries = out.target->boundaries;
        out.n = out.target->n;
        out.search_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    } else if (strategy_takes_count(s)) {
        out.boundaries = strategy_boundaries(s, hist, c.buckets);
        out.n = c.buckets;
    } else if (s == Strategy::transfer_function) {
        out.boundaries = transfer_function_boundaries(tf_points);
    } else {
        out.boundaries = user_boundaries(c.boundaries);
    }
    if (!c.use.empty()) out.boundaries = thin_boundaries(out.boundaries, c.use);
    return out;
}

}  // namespace polyvol::cli
