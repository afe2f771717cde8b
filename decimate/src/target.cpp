// SPDX-License-Identifier: MIT
#include "polyvol/decimate/target.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace polyvol {

void check_target(double wanted) {
    if (!(wanted >= 0.0 && wanted <= 1.0))
        throw Error("target decimation must be a fraction in 0..1, got " + std::to_string(wanted));
}

std::pair<int, int> target_range(Strategy s) {
    switch (s) {
        case Strategy::uniform_range:
        case Strategy::uniform_histogram: return {1, 256};
        case Strategy::curvature:
        case Strategy::features: return {1, histogram_bins - 2};
        case Strategy::transfer_function:
        case Strategy::user: break;
    }
    throw Error("strategy '" + std::string(strategy_name(s)) +
                "' takes no bucket count, so a target rate cannot be searched for");
}

TargetResult find_target(double wanted, int n_min, int n_max,
                         const std::function<std::vector<double>(int)>& boundaries,
                         const std::function<double(std::span<const double>)>& evaluate) {
    check_target(wanted);
    if (n_min < 1 || n_max < n_min)
        throw Error("target search: the range " + std::to_string(n_min) + ".." + std::to_string(n_max) +
                    " of bucket counts is empty or below 1");
    TargetResult best;
    bool have = false;
    std::map<std::vector<double>, double> seen;
    auto try_n = [&](int n) {
        auto b = boundaries(n);
        double reached;
        if (auto it = seen.find(b); it != seen.end()) {
            reached = it->second;
        } else {
            reached = evaluate(b);
            ++best.evaluations;
            seen.emplace(b, reached);
        }
        const double err = std::abs(reached - wanted);
        const double best_err = std::abs(best.reached - wanted);
        if (!have || err < best_err || (err == best_err && n < best.n)) {
            best.n = n;
            best.reached = reached;
            best.boundaries = std::move(b);
            have = true;
        }
    };
    std::vector<int> ladder{n_min};
    while (ladder.back() < n_max)
        ladder.push_back(std::min(n_max, std::max(ladder.back() + 1, int(std::ceil(ladder.back() * 1.25)))));
    for (int n : ladder) try_n(n);
    const auto at = std::find(ladder.begin(), ladder.end(), best.n) - ladder.begin();
    const int lo = at > 0 ? ladder[at - 1] : ladder[0];
    const int hi = std::size_t(at) + 1 < ladder.size() ? ladder[at + 1] : ladder.back();
    for (int n = lo + 1; n < hi; ++n)
        if (n != best.n) try_n(n);
    return best;
}

}  // namespace polyvol
