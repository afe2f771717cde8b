// SPDX-License-Identifier: MIT
// The sweep: strategy entries ("features", "features+linear", "features:4", "local:0.01")
// planned into levels, then each level decimated, timed in colour and measured in x-ray.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "format.hpp"
#include "polyvol/pipeline.hpp"

namespace polyvol::pipeline {

using detail::format;

std::vector<SweepLevel> plan_sweep(const SweepRequest& a) {
    std::vector<SweepLevel> levels;
    for (const std::string& entry : a.strategies) {
        // "S:P" fixes S's parameter to P (its N, or local's tolerance) instead of the lists.
        const std::size_t colon = entry.find(':');
        const std::string name = entry.substr(0, colon);
        std::optional<double> fixed;
        if (colon != std::string::npos) {
            const std::string p = entry.substr(colon + 1);
            char* end = nullptr;
            const double v = std::strtod(p.c_str(), &end);
            if (p.empty() || *end != '\0' || !std::isfinite(v))
                throw Error("--strategies: '" + entry + "': the parameter after ':' is not a number");
            fixed = v;
        }
        // "S+linear": strategy S with polyvol's linear relaxation at the linear tolerance;
        // "S+isolated" the same with isolated removals (local+isolated: the local baseline's).
        const bool isolated = name.ends_with("+isolated");
        const bool plus_linear = name.ends_with("+linear");
        const std::string s = name.substr(0, name.size() - (isolated ? 9 : plus_linear ? 7 : 0));
        if (plus_linear && s == "local") throw Error("--strategies: local+linear means nothing: local is all plane fits");
        const bool relaxed = plus_linear || (isolated && s != "local");
        const std::size_t first = levels.size();
        auto add = [&](std::string parameter, auto&& set) {
            SweepLevel l;
            l.request.strategy = s;
            l.parameter = std::move(parameter);
            set(l.request);
            if (relaxed) {
                l.request.linear = a.linear_tolerance;
                l.parameter += (l.parameter.empty() ? "" : " ") + std::string("linear=") + format("%g", a.linear_tolerance);
            }
            if (isolated) {
                l.request.isolated = true;
                l.parameter += (l.parameter.empty() ? "" : " ") + std::string("isolated");
            }
            levels.push_back(std::move(l));
        };
        if (s == "auto") {
            // auto takes targets: the sweep's (--targets), a fixed one ("auto:0.6"), or a ladder.
            if (relaxed) throw Error("--strategies: " + name + " means nothing: auto weighs linear regions itself");
            const std::vector<double> targets =
                fixed ? std::vector<double>{*fixed}
                      : !a.targets.empty() ? a.targets : std::vector<double>{0.2, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};
            for (double t : targets) add("target=" + format("%g", t), [&](LevelRequest& c) { c.target = t; });
            for (std::size_t i = first; i < levels.size(); ++i) levels[i].request.check("--strategies", true);
            continue;
        }
        if (s == "auto-error") {
            // auto with a maximum error ("auto-error:0.05", or a ladder of errors).
            if (relaxed) throw Error("--strategies: " + name + " means nothing: auto weighs linear regions itself");
            const std::vector<double> errors = fixed ? std::vector<double>{*fixed} : a.max_errors;
            for (double e : errors)
                add("max-error=" + format("%g", e), [&](LevelRequest& c) {
                    c.strategy = "auto";
                    c.max_error = e;
                });
            for (std::size_t i = first; i < levels.size(); ++i) levels[i].request.check("--strategies", true);
            continue;
        }
        if (s == "local") {
            for (double t : fixed ? std::vector<double>{*fixed} : a.tolerances) {
                if (!(t >= 0.0)) throw Error("--tolerances must be >= 0");
                add("tol=" + format("%g", t), [&](LevelRequest& c) { c.tolerance = t; });
            }
            continue;
        }
        static constexpr std::string_view sweepable[] = {"uniform-range", "uniform-histogram", "curvature",
                                                         "features",      "tf",                "local"};
        if (s != "user" && std::find(std::begin(sweepable), std::end(sweepable), s) == std::end(sweepable))
            throw Error("--strategies: unknown strategy '" + entry +
                        "' (there are: uniform-range, uniform-histogram, curvature, features, tf, local, auto, auto-error; "
                        "S+linear relaxes S (not local or auto), S+isolated with isolated removals; S:P fixes S's N, "
                        "local's tolerance, auto's target or "
                        "auto-error's maximum error, to P)");
        const Strategy st = naming_option("--strategies", [&] { return parse_strategy(s); });
        if (st == Strategy::user) throw Error("--strategies: 'user' needs its own boundaries; use polyvol error");
        if (st == Strategy::transfer_function) {
            if (fixed) throw Error("--strategies: '" + entry + "': tf takes no parameter (thin it with --tf-use)");
            add(a.tf_use.empty() ? "" : "use=" + std::to_string(a.tf_use.size()) + " of its boundaries",
                [&](LevelRequest& c) { c.use = a.tf_use; });
        } else if (fixed) {
            const int n = static_cast<int>(*fixed);
            if (n != *fixed || n < 1) throw Error("--strategies: '" + entry + "': N must be a whole number >= 1");
            add("N=" + std::to_string(n), [&](LevelRequest& c) { c.buckets = n; });
        } else if (!a.targets.empty()) {
            for (double t : a.targets) add("target=" + format("%g", t), [&](LevelRequest& c) { c.target = t; });
        } else {
            for (int n : a.buckets) {
                if (n < 1) throw Error("--buckets must be at least 1, got " + std::to_string(n));
                add("N=" + std::to_string(n), [&](LevelRequest& c) { c.buckets = n; });
            }
        }
        for (std::size_t i = first; i < levels.size(); ++i) levels[i].request.check("--strategies", true);
    }
    return levels;
}

std::vector<SweepRow> Session::sweep(std::span<const SweepLevel> levels, const SweepTiming& timing,
                                     const MetricRequest& metric_request, std::span<const double> tf_points,
                                     const Progress& progress) {
    if (!timing.tf) throw Error("a sweep times colour frames: it needs a transfer function");
    RenderRequest colour;
    colour.tf = timing.tf;
    colour.camera = timing.camera;
    colour.width = timing.width;
    colour.height = timing.height;
    colour.options = metric_request.render;
    colour.options.skip_empty = timing.skip_empty;
    auto frame_time = [&] {
        const Camera cam = make_camera(scene_->grid_bounds(), colour.camera, colour.width, colour.height);
        Image image;
        renderer().render(cam, *timing.tf, colour.options, image);  // warm-up: caches, pages, pool
        RenderResult r;
        for (int f = 0; f < timing.frames; ++f) r.frames.push_back(renderer().render(cam, *timing.tf, colour.options, image));
        return r.median_frame_seconds();
    };

    const std::size_t steps = levels.size() + 1;
    if (progress) progress(1, steps);
    prepare_metric(metric_request);

    std::vector<SweepRow> rows;
    SweepRow none;
    none.strategy = "none";
    std::size_t total_faces = 0;
    for (const Grid& g : scene_->grids()) total_faces += g.topology.n_faces();
    none.faces = none.faces_kept = total_faces;
    none.frame_seconds = frame_time();
    none.xray_seconds = metric_->measure(renderer()).render_seconds;  // the full set again, warm
    rows.push_back(none);

    for (std::size_t i = 0; i < levels.size(); ++i) {
        if (progress) progress(i + 2, steps);
        const SweepLevel& l = levels[i];
        LevelRequest request = l.request;
        if (request.is_auto()) {  // judged by the metric's ramps
            request.free_stream = metric_request.free_stream;
            request.gamma = metric_request.gamma;
        }
        const Level d = decimate(request, tf_points, true);
        show(d);
        SweepRow r;
        r.strategy = l.request.label();
        r.parameter = l.parameter;
        if (d.target) r.parameter += " (N=" + std::to_string(d.target->n) + ")";
        r.boundaries = d.boundaries.size();
        r.decimation = d.decimation();
        r.faces = d.faces();
        r.faces_kept = d.faces_kept();
        r.decimation_seconds = d.seconds;
        r.frame_seconds = frame_time();
        r.speedup = none.frame_seconds / r.frame_seconds;
        const XrayError e = metric_->measure(renderer());
        r.error = e.error;
        r.max_view_error = e.max_view_error;
        r.xray_seconds = e.render_seconds;
        double ssim = 0.0, psnr = std::numeric_limits<double>::infinity();
        for (const ViewError& v : e.views) ssim += v.pair.ssim, psnr = std::min(psnr, v.pair.psnr());
        r.mean_ssim = ssim / double(e.views.size());
        r.min_psnr = psnr;
        ColourErrorRequest c;
        c.tf = timing.tf;
        c.views = metric_request.views;
        c.size = metric_request.size;
        c.render = metric_request.render;
        r.colour_error = colour_error(d, c).error;
        rows.push_back(r);
    }
    show_all();
    return rows;
}

}  // namespace polyvol::pipeline
