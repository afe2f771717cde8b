// SPDX-License-Identifier: MIT
// A session: one scene and field, its prepared decimation, its renderer and its metric,
// each built on first use and kept.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "polyvol/pipeline.hpp"

namespace polyvol::pipeline {

Session::Session(Scene scene, SessionSetup setup)
    : scene_(std::make_shared<Scene>(std::move(scene))), setup_(std::move(setup)) {}

Session::Session(std::shared_ptr<Scene> scene, SessionSetup setup) : scene_(std::move(scene)), setup_(std::move(setup)) {
    if (!scene_) throw Error("a session needs a scene");
}

Session::~Session() = default;

PreparedDecimation& Session::decimation() {
    if (!decimation_) decimation_ = std::make_unique<PreparedDecimation>(*scene_, setup_.field);
    return *decimation_;
}

Level Session::decimate(const LevelRequest& request, std::span<const double> tf_points, bool time_warm_run) {
    if (!request.is_auto()) return decimation().level(request, tf_points, time_warm_run);
    const auto t0 = std::chrono::steady_clock::now();
    AutoReport report;
    const LevelRequest chosen = resolve_auto(request, &report);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Level level = decimation().level(chosen, tf_points, time_warm_run);
    level.search_seconds = seconds;
    level.automatic = std::move(report);
    return level;
}

LevelRequest Session::resolve_auto(const LevelRequest& request, AutoReport* report) {
    if (!request.is_auto() || !request.target) throw Error("the automatic strategy needs --target FRACTION");
    AutoReport r;
    const auto t0 = std::chrono::steady_clock::now();
    // Every strategy's five variants searched together (one bucket rule per boundary set).
    const std::string strategies[] = {"uniform-range", "uniform-histogram", "curvature", "features"};
    const std::optional<double> linears[] = {std::nullopt, 0.002, 0.005, 0.01, 0.02};
    LevelRequest base;
    base.target = request.target;
    base.keep = request.keep;
    const std::vector<std::vector<TargetResult>> found = decimation().find_targets(base, strategies, linears);
    for (std::size_t k = 0; k < found.size(); ++k)
        for (std::size_t i = 0; i < found[k].size(); ++i) {
            AutoCandidate c;
            c.request = base;
            c.request.strategy = strategies[k];
            c.request.linear = linears[i];
            c.buckets = found[k][i].n;
            c.decimation = found[k][i].reached;
            r.candidates.push_back(std::move(c));
        }
    r.search_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // Only candidates near the target compete: a level that removes less errs less.
    double nearest = 1.0;
    for (const AutoCandidate& c : r.candidates) nearest = std::min(nearest, std::abs(c.decimation - *request.target));
    for (AutoCandidate& c : r.candidates)
        c.eligible = std::abs(c.decimation - *request.target) <= std::max(r.window, nearest + 1e-12);

    MetricRequest judge;
    judge.free_stream = request.free_stream;
    judge.gamma = request.gamma;
    judge.size = r.judge_size;
    judge.views = r.judge_views;
    if (!judge_ || !(judge_request_.free_stream == judge.free_stream && judge_request_.gamma == judge.gamma)) {
        const MetricRamps ramps =
            pipeline::metric_ramps(*scene_, setup_.field, decimation().histogram(), judge.free_stream, judge.gamma);
        XrayErrorOptions o;
        o.ramps = ramps.ramps;
        o.ramp_names = ramps.names;
        o.views = judge.views;
        o.size = judge.size;
        o.ssim = false;  // the judge ranks by the error alone
        // Its views rasterised once, for the reference and all the candidates, each of which
        // then walks the fragments of the faces it keeps (the same images as rendering it).
        o.keep_view_bytes = judge_kept_view_bytes;
        show_all();
        judge_ = std::make_unique<XrayErrorMetric>(renderer(), scene_->grid_bounds(), std::move(o));
        judge_request_ = judge;
    }
    // The kept views are let go once judged, so a session holds no more than it did; a
    // later search keeps them again.
    struct DropKeptViews {
        Renderer& renderer;
        ~DropKeptViews() { renderer.keep_views({}, 0); }
    } drop{renderer()};
    if (!judge_->views_kept_in(renderer())) judge_->keep_views(renderer(), judge_kept_view_bytes);
    r.kept_view_bytes = renderer().kept_view_bytes();
    bool have = false;
    for (std::size_t i = 0; i < r.candidates.size(); ++i) {
        AutoCandidate& c = r.candidates[i];
        if (!c.eligible) continue;
        // Its level at the N found: the same masks as the target request's, without its search.
        LevelRequest at_n = c.request;
        at_n.target.reset();
        at_n.buckets = c.buckets;
        show(decimation().level(at_n));
        // A candidate stops being rendered once it cannot beat the best so far.
        const XrayError judged = judge_->measure(renderer(), nullptr,
                                                 have ? r.candidates[r.chosen].judged_error
                                                      : std::numeric_limits<double>::infinity());
        c.judged_error = judged.error;
        c.judged_whole = judged.complete;
        if (judged.complete && (!have || c.judged_error < r.candidates[r.chosen].judged_error)) r.chosen = i, have = true;
    }
    show_all();
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.judge_seconds = r.seconds - r.search_seconds;
    LevelRequest chosen = r.candidates[r.chosen].request;
    if (report) *report = std::move(r);
    return chosen;
}

Renderer& Session::renderer() {
    if (!renderer_) {
        RenderSetup rs;
        rs.field = setup_.field;
        rs.cell_data = setup_.cell_data;
        rs.walls = naming_option("--wall", [&] { return wall_flags(*scene_, setup_.walls); });
        renderer_ = std::make_unique<Renderer>(*scene_, std::move(rs));
    }
    return *renderer_;
}

void Session::show(const Level& level) {
    if (level.masks.size() != scene_->size())
        throw Error("the level has " + std::to_string(level.masks.size()) + " masks for " +
                    std::to_string(scene_->size()) + " grids");
    Renderer& r = renderer();
    for (std::size_t g = 0; g < scene_->size(); ++g) r.set_face_active(g, level.masks[g].face_active);
}

void Session::show_all() {
    Renderer& r = renderer();
    for (std::size_t g = 0; g < scene_->size(); ++g) r.set_face_active(g, {});
}

namespace {
bool same_request(const MetricRequest& a, const MetricRequest& b) {
    return a.free_stream == b.free_stream && a.gamma == b.gamma && a.views == b.views && a.size == b.size &&
           a.render.overlap == b.render.overlap && a.render.priority == b.render.priority &&
           a.render.termination_opacity == b.render.termination_opacity;
}
}  // namespace

void Session::prepare_metric(const MetricRequest& request) {
    if (metric_ && same_request(metric_request_, request)) return;
    check_metric_size(request.views, request.size);
    auto ramps = std::make_unique<MetricRamps>(
        pipeline::metric_ramps(*scene_, setup_.field, decimation().histogram(), request.free_stream, request.gamma));
    XrayErrorOptions o;
    o.ramps = ramps->ramps;
    o.ramp_names = ramps->names;
    o.views = request.views;
    o.size = request.size;
    o.render = request.render;
    Renderer& r = renderer();
    show_all();  // the reference is the whole scene
    metric_ = std::make_unique<XrayErrorMetric>(r, scene_->grid_bounds(), std::move(o));
    ramps_ = std::move(ramps);
    metric_request_ = request;
}

XrayError Session::error(const Level& level, const MetricRequest& request, std::vector<XrayImage>* images) {
    prepare_metric(request);
    show(level);
    return metric_->measure(renderer(), images);
}

ColourError Session::colour_error(const Level& level, const ColourErrorRequest& request) {
    if (!request.tf) throw Error("the colour error needs a transfer function (--tf)");
    check_metric_size(request.views, request.size);
    const Bounds bounds = scene_->grid_bounds();
    const std::vector<glm::dvec3> directions = hemisphere_view_directions();
    auto render_all = [&](std::vector<Image>& out) {
        const auto t0 = std::chrono::steady_clock::now();
        out.resize(std::size_t(request.views));
        for (int v = 0; v < request.views; ++v)
            renderer().render(error_view_camera(bounds, directions[std::size_t(v)], request.size), *request.tf,
                              request.render, out[std::size_t(v)]);
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    ColourError e;
    const ColourErrorRequest& k = colour_request_;
    const bool same = !colour_reference_.empty() && k.tf == request.tf && k.views == request.views &&
                      k.size == request.size && k.render.overlap == request.render.overlap &&
                      k.render.priority == request.render.priority &&
                      k.render.termination_opacity == request.render.termination_opacity &&
                      k.render.skip_empty == request.render.skip_empty;
    if (!same) {
        show_all();
        e.reference_seconds = render_all(colour_reference_);
        colour_request_ = request;
    }
    std::vector<Image> images;
    show(level);
    e.render_seconds = render_all(images);
    double mse = 0.0;
    for (int v = 0; v < request.views; ++v) {
        const double rms = rms_difference(colour_reference_[std::size_t(v)], images[std::size_t(v)]);
        e.view_errors.push_back(rms);
        e.max_view_error = std::max(e.max_view_error, rms);
        mse += rms * rms;
    }
    e.error = std::sqrt(mse / request.views);
    return e;
}

const XrayErrorMetric& Session::metric() const {
    if (!metric_) throw Error("no error has been measured in this session");
    return *metric_;
}

const MetricRamps& Session::metric_ramps() const {
    if (!ramps_) throw Error("no error has been measured in this session");
    return *ramps_;
}

}  // namespace polyvol::pipeline
