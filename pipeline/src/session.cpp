// SPDX-License-Identifier: MIT
// A session: one scene and field, its prepared decimation, its renderer and its metric,
// each built on first use and kept.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "format.hpp"
#include "polyvol/pipeline.hpp"
#include "polyvol/pipeline/budget.hpp"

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
    if (request.frame_budget)
        throw Error("the automatic strategy within a frame budget chooses for a frame: Session::resolve_auto_within");
    const auto t0 = std::chrono::steady_clock::now();
    AutoReport report;
    const LevelRequest chosen = resolve_auto(request, &report);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Level level = decimation().level(chosen, tf_points, time_warm_run);
    level.search_seconds = seconds;
    level.automatic = std::move(report);
    return level;
}

namespace {

// The automatic strategy's candidates: every strategy with a bucket count, plain and relaxed.
const std::string auto_strategies[] = {"uniform-range", "uniform-histogram", "curvature", "features"};
const std::optional<double> auto_linears[] = {std::nullopt, 0.002, 0.005, 0.01, 0.02};

/// The judge's kept views are let go once it has judged, so a session holds no more than it
/// did; a later search keeps them again.
struct DropKeptViews {
    Renderer& renderer;
    ~DropKeptViews() { renderer.keep_views({}, 0); }
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::vector<AutoCandidate> Session::auto_candidates(const LevelRequest& request, double target) {
    // Every strategy's five variants searched together (one bucket rule per boundary set).
    LevelRequest base;
    base.target = target;
    base.keep = request.keep;
    const std::vector<std::vector<TargetResult>> found = decimation().find_targets(base, auto_strategies, auto_linears);
    std::vector<AutoCandidate> out;
    for (std::size_t k = 0; k < found.size(); ++k)
        for (std::size_t i = 0; i < found[k].size(); ++i) {
            AutoCandidate c;
            c.request = base;
            c.request.strategy = auto_strategies[k];
            c.request.linear = auto_linears[i];
            c.searched_for = target;
            c.buckets = found[k][i].n;
            c.decimation = found[k][i].reached;
            out.push_back(std::move(c));
        }
    return out;
}

void Session::prepare_judge(const LevelRequest& request, AutoReport& r) {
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
    if (!judge_->views_kept_in(renderer())) judge_->keep_views(renderer(), judge_kept_view_bytes);
    r.kept_view_bytes = renderer().kept_view_bytes();
}

void Session::judge(AutoCandidate& c, double give_up_at) {
    show(decimation().level(c.at_n()));
    judge_shown(c, give_up_at);
}

void Session::judge_shown(AutoCandidate& c, double give_up_at) {
    const XrayError judged = judge_->measure(renderer(), nullptr, give_up_at);
    c.judged_error = judged.error;
    c.judged_whole = judged.complete;
}

LevelRequest Session::resolve_auto(const LevelRequest& request, AutoReport* report) {
    if (!request.is_auto() || (!request.target && !request.max_error))
        throw Error("the automatic strategy needs --target FRACTION or --max-error E");
    if (request.target && request.max_error) throw Error("give --target or --max-error, not both");
    AutoReport r;
    const auto t0 = std::chrono::steady_clock::now();
    const DropKeptViews drop{renderer()};
    if (request.target) {
        r.targets = {*request.target};
        r.candidates = auto_candidates(request, *request.target);
        r.search_seconds = seconds_since(t0);
        // Only candidates near the target compete: a level that removes less errs less.
        double nearest = 1.0;
        for (const AutoCandidate& c : r.candidates) nearest = std::min(nearest, std::abs(c.decimation - *request.target));
        for (AutoCandidate& c : r.candidates)
            c.eligible = std::abs(c.decimation - *request.target) <= std::max(r.window, nearest + 1e-12);
        prepare_judge(request, r);
        bool have = false;
        for (std::size_t i = 0; i < r.candidates.size(); ++i) {
            AutoCandidate& c = r.candidates[i];
            if (!c.eligible) continue;
            // A candidate stops being rendered once it cannot beat the best so far.
            judge(c, have ? r.candidates[r.chosen].judged_error : std::numeric_limits<double>::infinity());
            if (c.judged_whole && (!have || c.judged_error < r.candidates[r.chosen].judged_error)) r.chosen = i, have = true;
        }
    } else {
        const double limit = *request.max_error;
        r.mode = "max-error";
        r.max_error = limit;
        prepare_judge(request, r);
        auto ok = [&](const AutoCandidate& c) { return c.judged_whole && c.judged_error <= limit; };
        bool have = false;
        bisect_targets(
            request, r,
            [&](AutoCandidate& c) {
                // Past the limit it cannot be chosen: judging stops there.
                judge(c, std::nextafter(limit, std::numeric_limits<double>::infinity()));
            },
            [&](double t) {  // up while a level judged so far removes about t or more within the limit
                return std::any_of(r.candidates.begin(), r.candidates.end(), [&](const AutoCandidate& c) {
                    return c.decimation >= t - r.window && ok(c);
                });
            });
        for (std::size_t i = 0; i < r.candidates.size(); ++i) {
            const AutoCandidate& c = r.candidates[i];
            if (ok(c) && (!have || c.decimation > r.candidates[r.chosen].decimation ||
                          (c.decimation == r.candidates[r.chosen].decimation &&
                           c.judged_error < r.candidates[r.chosen].judged_error)))
                r.chosen = i, have = true;
        }
        if (!have) {
            double least = std::numeric_limits<double>::infinity();
            for (const AutoCandidate& c : r.candidates) least = std::min(least, c.judged_error);
            show_all();
            using detail::format;
            throw Error("--max-error " + format("%g", limit) + ": no candidate level errs that little (the least " +
                        "judged error was at least " + format("%.3g", least) + ", down to a target of " +
                        format("%.4g", r.targets.back()) + "); give a larger error or --target FRACTION");
        }
    }
    show_all();
    r.seconds = seconds_since(t0);
    r.judge_seconds = r.seconds - r.search_seconds;
    // With a maximum error its level at the N found: no target to search again.
    const LevelRequest chosen = r.mode == "max-error" ? r.candidates[r.chosen].at_n() : r.candidates[r.chosen].request;
    if (report) *report = std::move(r);
    return chosen;
}

void Session::search_step(const LevelRequest& request, AutoReport& r, double t,
                          const std::function<void(AutoCandidate&)>& evaluate) {
    const auto ts = std::chrono::steady_clock::now();
    std::vector<AutoCandidate> step = auto_candidates(request, t);
    r.search_seconds += seconds_since(ts);
    r.targets.push_back(t);
    for (AutoCandidate& c : step) {
        // A level met at an earlier step (the same strategy, relaxation and N) is not evaluated again.
        const bool met = std::any_of(r.candidates.begin(), r.candidates.end(), [&](const AutoCandidate& o) {
            return o.request.strategy == c.request.strategy && o.request.linear == c.request.linear &&
                   o.buckets == c.buckets;
        });
        if (met) continue;
        c.eligible = true;
        evaluate(c);
        r.candidates.push_back(std::move(c));
    }
}

double Session::bisect_targets(const LevelRequest& request, AutoReport& r,
                               const std::function<void(AutoCandidate&)>& evaluate,
                               const std::function<bool(double)>& up) {
    double lo = 0.0, hi = 0.99;
    for (double t = 0.5; hi - lo > r.window; t = 0.5 * (lo + hi)) {
        search_step(request, r, t, evaluate);
        (up(t) ? lo : hi) = t;
    }
    return hi;
}

LevelRequest Session::resolve_auto_within(const LevelRequest& request, const RenderRequest& frame, AutoReport* report) {
    if (!request.is_auto() || !request.frame_budget) throw Error("the automatic strategy within a budget needs --budget");
    const double budget = *request.frame_budget;  // positive: LevelRequest::check
    if (!frame.tf || frame.xray)
        throw Error("--decimate auto within --budget weighs what a transfer function makes visible: give --tf (colour)");
    AutoReport r;
    r.mode = "budget";
    r.frame_budget = budget;
    const auto t0 = std::chrono::steady_clock::now();
    const DropKeptViews drop{renderer()};
    Renderer& rd = renderer();
    const Camera camera = make_camera(scene_->grid_bounds(), frame.camera, frame.width, frame.height);
    // What each level draws is counted from the frame's footprint (first: a view it cannot
    // count is refused before the probes).
    const FaceFootprint footprint =
        naming_option("--decimate auto within --budget", [&] { return rd.face_footprint(camera); });
    // The cost model from probes that vary faces and fragments apart (render_within_budget's):
    // the undecimated scene and a coarse level, at full and half size.
    LevelRequest coarse;
    coarse.strategy = "features";
    coarse.target = 0.9;
    coarse.keep = request.keep;
    const Level coarse_level = decimation().level(coarse);
    FrameCostModel model;
    show_all();
    RenderRequest warm_up = frame;
    warm_up.frames = probe_warm_up_frames;
    warm_up.orbit = 0.0;
    (void)render(warm_up);
    r.probe_frames = static_cast<std::size_t>(probe_warm_up_frames);
    for (const bool decimated : {false, true}) {
        if (decimated) show(coarse_level);
        for (const double scale : {1.0, 0.5}) {
            const CostSample sample = probe_frame(*this, frame, scale, &r.probe_frames);
            model.add(sample.faces_drawn, sample.fragments, sample.seconds);
            r.probes.push_back(sample);
        }
    }
    r.cost = model.coefficients();
    show_all();
    auto predict = [&](AutoCandidate& c) {
        const FrameCounts n = rd.count_frame(footprint, *frame.tf, frame.options);
        c.faces_drawn = n.faces_drawn;
        c.fragments = n.fragments;
        c.predicted_seconds = model.predict(static_cast<double>(n.faces_drawn), static_cast<double>(n.fragments));
        c.fits = c.predicted_seconds <= budget;
    };
    AutoCandidate none;  // the undecimated scene
    predict(none);
    r.full_predicted_seconds = none.predicted_seconds;
    if (none.fits) {
        r.none_chosen = true;
        r.seconds = seconds_since(t0);
        r.judge_seconds = r.seconds - r.search_seconds;
        if (report) *report = std::move(r);
        return LevelRequest{};
    }
    const auto predict_level = [&](AutoCandidate& c) {
        show(decimation().level(c.at_n()));
        predict(c);
    };
    const double least_fitting = bisect_targets(request, r, predict_level, [&](double t) {
        // up while no level that removes about t or less fits
        return !std::any_of(r.candidates.begin(), r.candidates.end(), [&](const AutoCandidate& c) {
            return c.decimation <= t + r.window && c.fits;
        });
    });
    // Levels that remove more also fit, and one of another strategy may err less (on the blunt
    // fin features + linear at 65% errs less than features at 62%): a few targets above too.
    for (const double above : AutoReport::budget_targets_above)
        if (least_fitting + above < 0.99) search_step(request, r, least_fitting + above, predict_level);
    // Of the levels that fit, the least judged error (those that remove least first: they
    // tend to err least, so the others give up early); none fits: the fastest.
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < r.candidates.size(); ++i)
        if (r.candidates[i].fits) order.push_back(i);
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return r.candidates[a].decimation < r.candidates[b].decimation; });
    for (AutoCandidate& c : r.candidates) c.eligible = c.fits;  // judged
    if (order.empty()) {
        r.fits = false;
        r.chosen = 0;
        for (std::size_t i = 1; i < r.candidates.size(); ++i)
            if (r.candidates[i].predicted_seconds < r.candidates[r.chosen].predicted_seconds) r.chosen = i;
    } else {
        prepare_judge(request, r);
        bool have = false;
        for (const std::size_t i : order) {
            AutoCandidate& c = r.candidates[i];
            judge(c, have ? r.candidates[r.chosen].judged_error : std::numeric_limits<double>::infinity());
            if (c.judged_whole && (!have || c.judged_error < r.candidates[r.chosen].judged_error)) r.chosen = i, have = true;
        }
        refine_within(request, r, predict);
        check_within(frame, r, model, budget);
    }
    show_all();
    r.seconds = seconds_since(t0);
    r.judge_seconds = r.seconds - r.search_seconds;
    const LevelRequest chosen = r.candidates.at(r.chosen).at_n();
    if (report) *report = std::move(r);
    return chosen;
}

void Session::check_within(const RenderRequest& frame, AutoReport& r, FrameCostModel& model, double budget) {
    for (int check = 0; check < AutoReport::budget_checks; ++check) {
        AutoCandidate& won = r.candidates[r.chosen];
        show(decimation().level(won.at_n()));
        const CostSample sample = probe_frame(*this, frame, 1.0, &r.probe_frames);
        r.probes.push_back(sample);
        won.measured_seconds = sample.seconds;
        if (sample.seconds <= budget) break;
        // Over: the model learns this frame, and what fits is decided again (by the frame
        // measured where there is one); the least judged error that fits, else the fastest.
        model.add(sample.faces_drawn, sample.fragments, sample.seconds);
        r.cost = model.coefficients();
        // One sample among several moves a least-squares fit little near the levels at the
        // budget's edge (many alike, after the refinement): their predictions are also scaled
        // by how far the refitted model still misses the frames measured.
        for (const AutoCandidate& c : r.candidates)
            if (c.measured_seconds) {
                const double predicted =
                    model.predict(static_cast<double>(c.faces_drawn), static_cast<double>(c.fragments));
                r.prediction_scale = std::max(r.prediction_scale, *c.measured_seconds / predicted);
            }
        const std::optional<std::size_t> best = choose_again_within(r.candidates, model, budget, r.prediction_scale);
        if (!best) {
            r.fits = false;
            const auto seconds = [&](const AutoCandidate& c) {
                return c.measured_seconds.value_or(r.prediction_scale * c.predicted_seconds);
            };
            for (std::size_t i = 0; i < r.candidates.size(); ++i)
                if (seconds(r.candidates[i]) < seconds(r.candidates[r.chosen])) r.chosen = i;
            break;
        }
        r.chosen = *best;
    }
}

void Session::refine_within(const LevelRequest& request, AutoReport& r,
                            const std::function<void(AutoCandidate&)>& predict) {
    const Histogram& range = decimation().histogram();
    std::vector<double> positions;
    for (int k = 1; k < AutoReport::refine_positions; ++k)
        positions.push_back(range.min + (range.max - range.min) * k / AutoReport::refine_positions);
    // A level of these boundaries: counted, and judged when it fits (giving up past give_up_at);
    // the least judged error of all that fit is chosen (a last round's best that gained too
    // little too). `relaxed`: the relaxation of the start (its linear and isolated).
    auto evaluate = [&](std::vector<double> boundaries, int round, double give_up_at, const LevelRequest& relaxed) {
        std::sort(boundaries.begin(), boundaries.end());
        AutoCandidate c;
        c.request.strategy = "user";
        c.request.boundaries = std::move(boundaries);
        c.request.linear = relaxed.linear;
        c.request.isolated = relaxed.isolated;
        c.request.keep = request.keep;
        c.refinement_round = round;
        const Level level = decimation().level(c.request);
        c.decimation = level.decimation();
        show(level);
        predict(c);
        c.eligible = c.fits;
        if (c.fits) judge_shown(c, give_up_at);
        r.candidates.push_back(c);
        const std::size_t i = r.candidates.size() - 1;
        if (c.fits && c.judged_whole && c.judged_error < r.candidates[r.chosen].judged_error) r.chosen = i;
        return i;
    };
    std::size_t faces = 0;
    for (const Grid& g : scene_->grids()) faces += g.topology.n_faces();
    const auto max_evaluations =
        static_cast<std::size_t>(AutoReport::refine_face_work / double(std::max<std::size_t>(faces, 1)));
    std::size_t evaluations = 1;
    constexpr double inf = std::numeric_limits<double>::infinity();
    // Isolated removals may cost time where they join empty cells to visible ones (the frame
    // then draws faces it culled): when the start does not fit so, the chosen level's own
    // relaxation instead (it fits).
    const LevelRequest chosen = r.candidates[r.chosen].at_n();
    const std::vector<double> boundaries = decimation().level(chosen).boundaries;
    LevelRequest isolated;
    isolated.linear = AutoReport::refine_linear;
    isolated.isolated = true;
    std::size_t start = evaluate(boundaries, 0, inf, isolated);
    if (!r.candidates[start].fits && evaluations++ < max_evaluations) start = evaluate(boundaries, 0, inf, chosen);
    if (!r.candidates[start].fits) return;
    const LevelRequest relaxed = r.candidates[start].request;
    std::size_t best = start;
    for (int round = 1; round <= AutoReport::refine_rounds; ++round) {
        const std::vector<double> from = r.candidates[best].request.boundaries;
        std::optional<std::size_t> round_best;
        // A round's moves: each position added, each boundary taken out (which makes room).
        std::vector<std::vector<double>> moves;
        for (const double p : positions) {
            if (std::find(from.begin(), from.end(), p) != from.end()) continue;
            moves.push_back(from);
            moves.back().push_back(p);
        }
        for (std::size_t k = 0; from.size() > 1 && k < from.size(); ++k) {
            moves.push_back(from);
            moves.back().erase(moves.back().begin() + static_cast<std::ptrdiff_t>(k));
        }
        for (std::vector<double>& b : moves) {
            if (evaluations++ >= max_evaluations) {
                r.refinement_capped = true;
                break;
            }
            const double bar = round_best ? r.candidates[*round_best].judged_error : r.candidates[best].judged_error;
            const std::size_t i = evaluate(std::move(b), round, bar, relaxed);
            const AutoCandidate& c = r.candidates[i];
            if (c.fits && c.judged_whole && c.judged_error < bar) round_best = i;
        }
        const bool better = round_best && r.candidates[*round_best].judged_error <
                                              (1.0 - AutoReport::refine_gain) * r.candidates[best].judged_error;
        if (better) {
            best = *round_best;
            ++r.refinement_rounds;
        }
        if (!better || r.refinement_capped) break;
    }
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
