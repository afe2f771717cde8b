// SPDX-License-Identifier: MIT
#include "scene_decimation.hpp"

#include <chrono>

namespace polyvol::cli {

std::size_t SceneDecimationResult::faces() const {
    std::size_t total = 0;
    for (const Mask& m : masks) total += m.n_faces();
    return total;
}

std::size_t SceneDecimationResult::faces_kept() const {
    std::size_t total = 0;
    for (const Mask& m : masks) total += m.faces_kept;
    return total;
}

SceneDecimation::SceneDecimation(Scene& scene, const std::string& field, bool local,
                                 std::vector<ImportanceRegion> regions)
    : scene_(scene) {
    check_region_grids(scene, regions);
    prepare_neighbours(scene);
    for (Grid& g : scene.grids()) {
        if (local) g.topology.build_vertex_neighbours();
        grids_.push_back({&g, field_values(g, field), decimate_options(g, regions)});
    }
    std::vector<std::span<const double>> spans;
    for (const auto& p : grids_) spans.emplace_back(p.values);
    histogram_ = make_histogram(std::span<const std::span<const double>>(spans));
}

std::vector<Mask> SceneDecimation::rule(std::span<const double> boundaries) const {
    std::vector<Mask> masks;
    for (const PerGrid& p : grids_) masks.push_back(decimate(p.grid->topology, p.values, boundaries, p.options));
    return masks;
}

LocalOptions SceneDecimation::local_options(const PerGrid& p, double tolerance) const {
    LocalOptions o;
    o.tolerance = tolerance;
    o.range = histogram_.max - histogram_.min;
    o.keep = p.options.keep;
    return o;
}

std::vector<Mask> SceneDecimation::local(double tolerance) const {
    std::vector<Mask> masks;
    for (const PerGrid& p : grids_)
        masks.push_back(decimate_local(p.grid->topology, p.grid->positions, p.values, local_options(p, tolerance)));
    return masks;
}

std::vector<Mask> SceneDecimation::linear_relaxed(std::span<const double> boundaries, double tolerance) const {
    std::vector<Mask> masks;
    for (const PerGrid& p : grids_)
        masks.push_back(decimate_linear_relaxed(p.grid->topology, p.grid->positions, p.values, boundaries, p.options,
                                                local_options(p, tolerance)));
    return masks;
}

SceneDecimationResult SceneDecimation::run(const BucketChoice& choice, std::span<const double> tf_points) const {
    SceneDecimationResult out;
    const bool is_local = choice.strategy == "local";
    auto rule_of = [&](std::span<const double> b) { return choice.linear_given ? linear_relaxed(b, choice.linear) : rule(b); };
    if (!is_local) {
        // A target search evaluates many boundary sets: with --linear, fit the planes once.
        std::vector<Mask> fits;
        if (choice.linear_given && choice.target_given) fits = local(choice.linear);
        auto decimation_of = [&](std::span<const double> b) {
            if (fits.empty()) return decimation(rule_of(b));
            std::vector<Mask> masks = rule(b);
            for (std::size_t g = 0; g < masks.size(); ++g)
                masks[g] = remove_either(grids_[g].grid->topology, std::move(masks[g]), fits[g]);
            return decimation(masks);
        };
        ChosenBoundaries chosen = choose_boundaries(choice, histogram_, tf_points, decimation_of);
        out.boundaries = std::move(chosen.boundaries);
        out.n = chosen.n;
        out.target = std::move(chosen.target);
        out.search_seconds = chosen.search_seconds;
    }
    auto timed = [&] {
        const auto t0 = std::chrono::steady_clock::now();
        out.masks = is_local ? local(choice.tolerance) : rule_of(out.boundaries);
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    out.seconds_first_run = timed();
    out.seconds = timed();
    return out;
}

}  // namespace polyvol::cli
