// SPDX-License-Identifier: MIT
// Decimation levels: a request's checks, its boundaries (count, target search, transfer
// function, user list, thinning), and the rule, its linear relaxation or the local baseline
// over every grid of a prepared scene.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <exception>

#include <tbb/parallel_for.h>

#include "polyvol/convert/polydata.hpp"
#include "format.hpp"
#include "polyvol/pipeline.hpp"

namespace polyvol::pipeline {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::span<const std::string_view> level_strategy_names() {
    static constexpr std::string_view names[] = {"uniform-range", "uniform-histogram", "curvature", "features",
                                                 "tf",            "user",              "local",     "auto"};
    return names;
}

void LevelRequest::check(const std::string& flag, bool has_tf) const {
    if (strategy.empty()) {
        if (buckets || target || max_error || frame_budget || tolerance || linear || isolated || !boundaries.empty() ||
            !use.empty() || !keep.empty())
            throw Error("--buckets, --target, --max-error, --tolerance, --linear, --isolated, --boundaries, --use and "
                        "--keep go "
                        "with " + flag + " STRATEGY");
        return;
    }
    const bool local = is_local();
    if (is_auto()) {
        if (target) naming_option("--target", [&] { check_target(*target); });
        if (int(target.has_value()) + int(max_error.has_value()) + int(frame_budget.has_value()) > 1)
            throw Error("give --target or --max-error, not both" + std::string(frame_budget ? " (nor with --budget)" : ""));
        if (!target && !max_error && !frame_budget)
            throw Error(flag + " auto needs --target FRACTION (the faces to remove) or --max-error E (the error allowed)" +
                        (flag == "--decimate" ? ", or --budget TIME" : ""));
        if (frame_budget && !(*frame_budget > 0.0 && std::isfinite(*frame_budget)))
            throw Error("--budget must be a positive time");
        if (max_error && !(*max_error >= 0.0 && std::isfinite(*max_error)))
            throw Error("--max-error must be a finite error >= 0, got " + detail::format("%g", *max_error));
        if (buckets) throw Error("--buckets: " + flag + " auto chooses its own boundaries; give --target FRACTION");
        if (!boundaries.empty()) throw Error("--boundaries goes with " + flag + " user");
        if (!use.empty()) throw Error("--use thins a strategy's boundaries; " + flag + " auto chooses its own");
        if (tolerance) throw Error("--tolerance goes with " + flag + " local");
        if (linear || isolated)
            throw Error(std::string(linear ? "--linear" : "--isolated") + " relaxes a paper strategy; " + flag +
                        " auto weighs linear regions itself");
        return;
    }
    if (max_error) throw Error("--max-error goes with " + flag + " auto");
    if (frame_budget) throw Error("a frame budget chooses a level for " + flag + " auto only");
    const bool counted = !local && strategy_takes_count(parse_strategy(strategy));
    if (target) naming_option("--target", [&] { check_target(*target); });
    if (tolerance && !local) throw Error("--tolerance goes with " + flag + " local");
    if (tolerance && !(*tolerance >= 0.0 && std::isfinite(*tolerance)))
        throw Error("--tolerance must be >= 0, got " + std::to_string(*tolerance));
    if (linear && local) throw Error("--linear relaxes a bucket strategy; the local method is all plane fits");
    if (isolated && !linear && !local) throw Error("--isolated goes with --linear TOL or " + flag + " local");
    if (linear && !(*linear >= 0.0 && std::isfinite(*linear)))
        throw Error("--linear must be >= 0, got " + std::to_string(*linear));
    if (buckets && *buckets < 1) throw Error("--buckets must be at least 1, got " + std::to_string(*buckets));
    if (counted && !buckets && !target) throw Error(flag + " " + strategy + " needs --buckets N or --target FRACTION");
    if (buckets && target) throw Error("give --buckets or --target, not both");
    if (!counted && buckets) throw Error("--buckets goes with uniform-range, uniform-histogram, curvature or features");
    if (target && !counted)
        throw Error("--target needs a strategy with a bucket count (uniform-range, uniform-histogram, "
                    "curvature, features)");
    if (strategy == "user" && boundaries.empty()) throw Error(flag + " user needs --boundaries v,...");
    if (strategy != "user" && !boundaries.empty()) throw Error("--boundaries goes with " + flag + " user");
    if (strategy == "user") check_boundaries(boundaries, "--boundaries");
    if (strategy == "tf" && !has_tf) throw Error(flag + " tf needs --tf FILE");
    if (local && !use.empty()) throw Error("--use thins bucket boundaries; the local method has none");
    if (target && !use.empty())
        throw Error("--use and --target do not combine: thinning would change the rate the search reached");
}

namespace {
template <class Count>
std::size_t sum_over(std::span<const Mask> masks, Count count) {
    std::size_t total = 0;
    for (const Mask& m : masks) total += count(m);
    return total;
}
}  // namespace

std::size_t Level::faces() const { return sum_over(masks, [](const Mask& m) { return m.n_faces(); }); }
std::size_t Level::faces_kept() const { return sum_over(masks, [](const Mask& m) { return m.faces_kept; }); }
std::size_t Level::vertices() const { return sum_over(masks, [](const Mask& m) { return m.n_vertices(); }); }
std::size_t Level::vertices_kept() const { return sum_over(masks, [](const Mask& m) { return m.vertices_kept; }); }

double Level::vertex_decimation() const {
    const std::size_t nv = vertices();
    return nv ? 1.0 - double(vertices_kept()) / double(nv) : 0.0;
}

void write_kept_faces(const std::string& path, const PreparedDecimation& prepared, const Level& level) {
    std::vector<glm::dvec3> points;
    std::vector<double> values;
    RaggedArray polygons;
    std::vector<Index> row;
    const Scene& scene = prepared.scene();
    for (std::size_t g = 0; g < scene.size(); ++g) {
        const Grid& grid = scene.grids()[g];
        const Index base = static_cast<Index>(points.size());
        points.insert(points.end(), grid.positions.begin(), grid.positions.end());
        values.insert(values.end(), prepared.values(g).begin(), prepared.values(g).end());
        for (Index f = 0; f < grid.topology.n_faces(); ++f) {
            if (!level.masks[g].face_active[f]) continue;
            row.clear();
            for (Index v : grid.topology.face_vertices(FaceHandle(f))) row.push_back(base + v);
            polygons.push_back(row);
        }
    }
    const PointScalars scalars[1] = {{prepared.field(), values}};
    write_polydata(path, points, polygons, scalars);
}

PreparedDecimation::PreparedDecimation(Scene& scene, std::string field) : scene_(scene), field_(std::move(field)) {
    // The bucket rule needs the CSR where a grid has no implicit 26-neighbourhood.
    for (Grid& g : scene.grids())
        if (!uses_implicit_neighbours(g) && !g.topology.has_vertex_neighbours()) {
            g.topology.build_vertex_neighbours();
            ++neighbour_builds_;
        }
    for (Grid& g : scene.grids()) grids_.push_back({&g, field_values(g, field_)});
    std::vector<std::span<const double>> spans;
    for (const auto& p : grids_) spans.emplace_back(p.values);
    histogram_ = make_histogram(std::span<const std::span<const double>>(spans));
}

void PreparedDecimation::need_neighbour_lists() {
    if (all_lists_) return;
    for (PerGrid& p : grids_)
        if (!p.grid->topology.has_vertex_neighbours()) {
            p.grid->topology.build_vertex_neighbours();
            ++neighbour_builds_;
        }
    all_lists_ = true;
}

std::vector<DecimateOptions> PreparedDecimation::options_for(std::span<const ImportanceRegion> keep) const {
    check_region_grids(scene_, keep);
    std::vector<DecimateOptions> out;
    for (const PerGrid& p : grids_) out.push_back(decimate_options(*p.grid, keep));
    return out;
}

std::vector<Mask> PreparedDecimation::rule(std::span<const double> boundaries,
                                           std::span<const DecimateOptions> options) const {
    std::vector<Mask> masks;
    for (std::size_t g = 0; g < grids_.size(); ++g)
        masks.push_back(decimate(grids_[g].grid->topology, grids_[g].values, boundaries, options[g]));
    return masks;
}

namespace {
bool same_regions(std::span<const ImportanceRegion> a, std::span<const ImportanceRegion> b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const ImportanceRegion& x, const ImportanceRegion& y) {
        return x.kind == y.kind && x.min == y.min && x.max == y.max && x.radius == y.radius && x.grid == y.grid;
    });
}

LocalOptions local_options(const DecimateOptions& o, const Histogram& h, double tolerance, bool isolated) {
    LocalOptions l;
    l.tolerance = tolerance;
    l.isolated = isolated;
    l.range = h.max - h.min;
    l.keep = o.keep;
    return l;
}
}  // namespace

const std::vector<NeighbourhoodFits>& PreparedDecimation::fits() {
    if (fits_.empty()) {
        need_neighbour_lists();
        for (const PerGrid& p : grids_)
            fits_.push_back(fit_neighbourhoods(p.grid->topology, p.grid->positions, p.values));
    }
    return fits_;
}

std::vector<Mask> PreparedDecimation::local(double tolerance, bool isolated, std::span<const DecimateOptions> options) {
    const auto& f = fits();
    std::vector<std::vector<ImportanceRegion>> keep;  // the key of the isolated masks kept
    if (isolated) {
        for (const DecimateOptions& o : options) keep.push_back(o.keep);
        if (isolated_ && isolated_->tolerance == tolerance &&
            std::equal(keep.begin(), keep.end(), isolated_->keep.begin(), isolated_->keep.end(),
                       [](const auto& a, const auto& b) { return same_regions(a, b); }))
            return isolated_->masks;
    }
    std::vector<Mask> masks;
    for (std::size_t g = 0; g < grids_.size(); ++g)
        masks.push_back(decimate_local(grids_[g].grid->topology, grids_[g].grid->positions, grids_[g].values, f[g],
                                       local_options(options[g], histogram_, tolerance, isolated)));
    if (isolated) isolated_ = IsolatedRemovals{tolerance, std::move(keep), masks};
    return masks;
}

std::vector<Mask> PreparedDecimation::linear_relaxed(std::span<const double> boundaries, double tolerance,
                                                     bool isolated, std::span<const DecimateOptions> options) {
    // decimate_linear_relaxed over the session's fits: the bucket rule and the local fit
    // united by their removals.
    const std::vector<Mask> fitted = local(tolerance, isolated, options);
    std::vector<Mask> masks = rule(boundaries, options);
    for (std::size_t g = 0; g < grids_.size(); ++g)
        masks[g] = remove_either(grids_[g].grid->topology, std::move(masks[g]), fitted[g]);
    return masks;
}

std::vector<std::vector<TargetResult>> PreparedDecimation::find_targets(
    const LevelRequest& r, std::span<const std::string> strategies, std::span<const std::optional<double>> linears) {
    if (!r.target) throw Error("a target search needs --target FRACTION");
    if (linears.empty() || linears.size() > 8) throw Error("a target search takes 1 to 8 variants");
    std::vector<Strategy> parsed;
    for (const std::string& name : strategies) {
        parsed.push_back(parse_strategy(name));
        target_range(parsed.back());  // throws for a strategy without a count
    }
    const std::vector<DecimateOptions> options = options_for(r.keep);
    // Per grid and vertex, bit i: kept by variant i's own rule beside the buckets' (its plane
    // fits thresholded once; always, without relaxation). A variant keeps a vertex when both
    // keep it, as remove_either does.
    std::vector<std::vector<std::uint8_t>> own(grids_.size());
    for (std::size_t g = 0; g < grids_.size(); ++g) own[g].assign(grids_[g].values.size(), 0);
    for (std::size_t i = 0; i < linears.size(); ++i) {
        const auto bit = static_cast<std::uint8_t>(1u << i);
        if (!linears[i]) {
            for (auto& o : own) for (std::uint8_t& b : o) b |= bit;
            continue;
        }
        const std::vector<Mask> fitted = local(*linears[i], r.isolated, options);
        for (std::size_t g = 0; g < grids_.size(); ++g)
            for (std::size_t v = 0; v < own[g].size(); ++v) own[g][v] |= fitted[g].vertex_active[v] ? bit : std::uint8_t{0};
    }
    // The bucket rule as neighbourhood ranges, and what no boundary set changes counted,
    // once for every boundary set of the search (face_rule_search).
    std::vector<FaceRuleSearch> face_rule(grids_.size());
    tbb::parallel_for(std::size_t{0}, grids_.size(), [&](std::size_t g) {
        const Topology& t = grids_[g].grid->topology;
        face_rule[g] = face_rule_search(t, bucket_rule_ranges(t, grids_[g].values, options[g]), own[g]);
    });
    // From here on nothing of this object changes: the strategies search side by side.
    std::vector<std::vector<TargetResult>> out(parsed.size());
    std::vector<std::exception_ptr> error(parsed.size());
    tbb::parallel_for(std::size_t{0}, parsed.size(), [&](std::size_t k) {
        try {
            const Strategy s = parsed[k];
            std::vector<std::uint64_t> kept;  // this strategy's, reused by every batch
            auto decimations_of = [&](std::span<const std::vector<double>> sets) {
                std::vector<std::array<std::size_t, 8>> faces_kept(sets.size());
                std::size_t faces = 0;
                for (std::size_t g = 0; g < grids_.size(); ++g) {
                    const auto c = faces_kept_by_ranges(face_rule[g], sets, kept);
                    for (std::size_t j = 0; j < sets.size(); ++j)
                        for (std::size_t i = 0; i < 8; ++i) faces_kept[j][i] += c[j][i];
                    faces += grids_[g].grid->topology.n_faces();
                }
                std::vector<std::vector<double>> d(sets.size(), std::vector<double>(linears.size()));
                for (std::size_t j = 0; j < sets.size(); ++j)  // as decimation(masks) counts
                    for (std::size_t i = 0; i < linears.size(); ++i)
                        d[j][i] = faces ? 1.0 - double(faces_kept[j][i]) / double(faces) : 0.0;
                return d;
            };
            const auto [lo, hi] = target_range(s);
            out[k] = polyvol::find_targets(
                *r.target, lo, hi, linears.size(), [&](int n) { return strategy_boundaries(s, histogram_, n); },
                decimations_of);
        } catch (...) {
            error[k] = std::current_exception();
        }
    });
    for (const auto& e : error)
        if (e) std::rethrow_exception(e);
    for (std::size_t k = 0; k < out.size(); ++k)
        for (std::size_t i = 0; i < out[k].size(); ++i) {
            LevelRequest one = r;
            one.strategy = strategies[k];
            one.linear = linears[i];
            if (searched(one)) continue;
            searched_.push_back({strategies[k], linears[i], r.isolated, *r.target, r.keep, out[k][i]});
        }
    constexpr std::size_t kept_searches = 64;
    if (searched_.size() > kept_searches)
        searched_.erase(searched_.begin(), searched_.end() - static_cast<std::ptrdiff_t>(kept_searches));
    return out;
}

const TargetResult* PreparedDecimation::searched(const LevelRequest& r) const {
    if (!r.target) return nullptr;
    for (const Searched& s : searched_)
        if (s.strategy == r.strategy && s.linear == r.linear && s.isolated == r.isolated && s.target == *r.target &&
            same_regions(s.keep, r.keep))
            return &s.result;
    return nullptr;
}

Level PreparedDecimation::level(const LevelRequest& r, std::span<const double> tf_points, bool time_warm_run) {
    if (r.uses_local_fits()) need_neighbour_lists();
    const std::vector<DecimateOptions> options = options_for(r.keep);
    Level out;
    auto rule_of = [&](std::span<const double> b) {
        return r.linear ? linear_relaxed(b, *r.linear, r.isolated, options) : rule(b, options);
    };
    if (r.is_auto())
        throw Error("the automatic strategy renders its candidates: decimate it through a pipeline::Session");
    if (!r.is_local()) {
        const Strategy s = parse_strategy(r.strategy);
        if (r.target) {
            const auto t0 = std::chrono::steady_clock::now();
            const std::string strategy[1] = {r.strategy};
            const std::optional<double> linear[1] = {r.linear};
            if (const TargetResult* done = searched(r)) {
                out.target = *done;
                ++searches_reused_;
            } else {
                out.target = find_targets(r, strategy, linear).front().front();
            }
            out.boundaries = out.target->boundaries;
            out.n = out.target->n;
            out.search_seconds = seconds_since(t0);
        } else if (strategy_takes_count(s)) {
            out.boundaries = strategy_boundaries(s, histogram_, *r.buckets);
            out.n = *r.buckets;
        } else if (s == Strategy::transfer_function) {
            out.boundaries = transfer_function_boundaries(tf_points);
        } else {
            out.boundaries = user_boundaries(r.boundaries);
        }
        if (!r.use.empty()) out.boundaries = thin_boundaries(out.boundaries, r.use);
    }
    auto timed = [&] {
        const auto t0 = std::chrono::steady_clock::now();
        out.masks = r.is_local() ? local(r.local_tolerance(), r.isolated, options) : rule_of(out.boundaries);
        return seconds_since(t0);
    };
    out.seconds = out.seconds_first_run = timed();
    if (time_warm_run) out.seconds = timed();
    return out;
}

}  // namespace polyvol::pipeline
