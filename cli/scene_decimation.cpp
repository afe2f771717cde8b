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
    for (const auto& r : regions)
        if (!r.grid.empty()) (void)scene.grid(r.grid);  // a region naming no grid fails here
    prepare_neighbours(scene);
    for (Grid& g : scene.grids()) {
        const bool implicit = uses_implicit_neighbours(g);
        if (local) g.topology.build_vertex_neighbours();
        PerGrid p{&g, field_values(g, field), {}};
        p.options.keep = regions_for(regions, g.name);
        p.options.positions = g.positions;
        if (implicit) p.options.block_dims = g.dims;
        grids_.push_back(std::move(p));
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
        ChosenBoundaries chosen = choose_boundaries(
            choice, histogram_, tf_points, [&](std::span<const double> b) { return decimation(rule_of(b)); });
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
