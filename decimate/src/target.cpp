// SPDX-License-Identifier: MIT
#include "polyvol/decimate/target.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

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

std::vector<TargetResult> find_targets(double wanted, int n_min, int n_max, std::size_t n_variants,
                                       const std::function<std::vector<double>(int)>& boundaries,
                                       const BatchEvaluation& evaluate) {
    check_target(wanted);
    if (n_min < 1 || n_max < n_min)
        throw Error("target search: the range " + std::to_string(n_min) + ".." + std::to_string(n_max) +
                    " of bucket counts is empty or below 1");
    if (n_variants == 0) throw Error("target search: no variant to search for");
    // Each boundary set's decimations, evaluated once whichever variants ask for it.
    std::map<std::vector<double>, std::vector<double>> seen;
    std::vector<TargetResult> best(n_variants);
    std::vector<bool> have(n_variants, false);
    std::vector<std::set<std::vector<double>>> considered(n_variants);
    // The boundary sets of these N not seen yet, evaluated in one batch.
    auto evaluate_all = [&](const std::vector<std::vector<double>>& sets) {
        std::vector<std::vector<double>> fresh;
        for (const auto& b : sets)
            if (!seen.count(b) && std::find(fresh.begin(), fresh.end(), b) == fresh.end()) fresh.push_back(b);
        if (fresh.empty()) return;
        const std::vector<std::vector<double>> reached = evaluate(fresh);
        if (reached.size() != fresh.size())
            throw Error("target search: " + std::to_string(reached.size()) + " results for " +
                        std::to_string(fresh.size()) + " boundary sets");
        for (std::size_t i = 0; i < fresh.size(); ++i) {
            if (reached[i].size() != n_variants)
                throw Error("target search: " + std::to_string(reached[i].size()) + " decimations for " +
                            std::to_string(n_variants) + " variants");
            seen.emplace(fresh[i], reached[i]);
        }
    };
    auto try_n = [&](int n, const std::vector<double>& b, std::size_t variant_begin, std::size_t variant_end) {
        const std::vector<double>& rates = seen.at(b);
        for (std::size_t v = variant_begin; v < variant_end; ++v) {
            considered[v].insert(b);
            const double reached = rates[v];
            const double err = std::abs(reached - wanted);
            const double best_err = std::abs(best[v].reached - wanted);
            if (!have[v] || err < best_err || (err == best_err && n < best[v].n)) {
                best[v].n = n;
                best[v].reached = reached;
                best[v].boundaries = b;
                have[v] = true;
            }
        }
    };
    std::vector<int> ladder{n_min};
    while (ladder.back() < n_max)
        ladder.push_back(std::min(n_max, std::max(ladder.back() + 1, int(std::ceil(ladder.back() * 1.25)))));
    // The rungs in one batch, then taken in order as one at a time would take them.
    std::vector<std::vector<double>> rung_sets;
    for (int n : ladder) rung_sets.push_back(boundaries(n));
    evaluate_all(rung_sets);
    for (std::size_t i = 0; i < ladder.size(); ++i) try_n(ladder[i], rung_sets[i], 0, n_variants);
    // Then, per variant, every N strictly between its best rung's neighbours (in N order, as
    // a search of its own would take them: ties go to the smaller N): all variants' in one
    // batch, each variant's choice its own.
    std::vector<std::vector<int>> refine(n_variants);
    std::map<int, std::vector<double>> sets_of;
    std::vector<std::vector<double>> refine_sets;
    for (std::size_t v = 0; v < n_variants; ++v) {
        const int rung = best[v].n;
        const auto at = std::find(ladder.begin(), ladder.end(), rung) - ladder.begin();
        const int lo = at > 0 ? ladder[at - 1] : ladder[0];
        const int hi = std::size_t(at) + 1 < ladder.size() ? ladder[at + 1] : ladder.back();
        for (int n = lo + 1; n < hi; ++n) {
            if (n == rung) continue;
            refine[v].push_back(n);
            if (!sets_of.count(n)) refine_sets.push_back(sets_of[n] = boundaries(n));
        }
    }
    evaluate_all(refine_sets);
    for (std::size_t v = 0; v < n_variants; ++v)
        for (int n : refine[v]) try_n(n, sets_of.at(n), v, v + 1);
    for (std::size_t v = 0; v < n_variants; ++v) best[v].evaluations = static_cast<int>(considered[v].size());
    return best;
}

TargetResult find_target(double wanted, int n_min, int n_max,
                         const std::function<std::vector<double>(int)>& boundaries,
                         const std::function<double(std::span<const double>)>& evaluate) {
    return find_targets(wanted, n_min, n_max, 1, boundaries,
                        [&](std::span<const std::vector<double>> sets) {
                            std::vector<std::vector<double>> out;
                            for (const auto& b : sets) out.push_back({evaluate(b)});
                            return out;
                        })
        .front();
}

}  // namespace polyvol
