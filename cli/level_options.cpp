// SPDX-License-Identifier: MIT
#include "level_options.hpp"

namespace polyvol::cli {

void LevelOptions::add_to(CLI::App& cmd) {
    cmd.add_option("--buckets", buckets, "N: buckets (uniform strategies) or boundaries (curvature, features)");
    cmd.add_option("--boundaries", boundaries, "Bucket boundaries for the user strategy, ascending")->delimiter(',');
    cmd.add_option("--use", use, "Keep only these boundaries (indices from 0, comma-separated)")->delimiter(',');
    cmd.add_option("--target", target, "Wanted fraction of faces removed (0..1): searches N");
    cmd.add_option("--max-error", max_error,
                   "With auto, instead of --target: remove the most faces whose error, judged by the paper's metric "
                   "at 96 x 96 over 8 views, is at most this");
    cmd.add_option("--keep", keep,
                   "Importance region kept whole: box:x0,y0,z0,x1,y1,z1 or sphere:cx,cy,cz,r, optionally GRID@ "
                   "first (repeatable)");
    cmd.add_option("--tolerance", tolerance, "Local baseline: plane-fit residual limit relative to the field's range");
    cmd.add_option("--linear", linear,
                   "Also remove vertices whose neighbourhood is linear within this fraction of the range, across "
                   "bucket boundaries (polyvol's relaxation of the paper's rule; 0.005 is a good start)");
    cmd.add_flag("--isolated", isolated,
                 "With --linear or the local baseline: no two neighbours both go by the plane fit (the most linear "
                 "first), so the error of each removal stays within the tolerance (try --linear 0.05 --isolated)");
}

pipeline::LevelRequest LevelOptions::request(const CLI::App& cmd) const {
    pipeline::LevelRequest r;
    r.strategy = strategy;
    if (cmd.count("--buckets") > 0) r.buckets = buckets;
    r.boundaries = boundaries;
    r.use = use;
    if (cmd.count("--target") > 0) r.target = target;
    if (cmd.count("--max-error") > 0) r.max_error = max_error;
    if (cmd.count("--tolerance") > 0) r.tolerance = tolerance;
    if (cmd.count("--linear") > 0) r.linear = linear;
    r.isolated = isolated;
    if (strategy.empty())
        r.keep.resize(keep.size());  // not parsed: LevelRequest::check says they need a strategy
    else
        for (const auto& k : keep) r.keep.push_back(naming_option("--keep", [&] { return parse_region(k); }));
    return r;
}

}  // namespace polyvol::cli
