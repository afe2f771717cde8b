// SPDX-License-Identifier: MIT
// polyvol bench: run time against error. Sweeps decimation strategies and their parameters;
// for each level records decimation, faces kept, decimation time, the median colour frame
// time and the x-ray error (the paper's metric), and writes a CSV, a plot of frame time
// against error and a Markdown table.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include "bucket_choice.hpp"
#include "commands.hpp"
#include "line_plot.hpp"
#include "polyvol/convert/file_io.hpp"
#include "polyvol/decimate.hpp"
#include "polyvol/render.hpp"
#include "polyvol/render/memory_estimate.hpp"
#include "progress.hpp"
#include "scene_decimation.hpp"
#include "scene_options.hpp"
#include "xray_ramps.hpp"

namespace polyvol::cli {

namespace {

struct BenchArgs {
    SceneOptions scene;
    std::string tf;
    std::string field;
    std::vector<std::string> strategies{"uniform-range", "uniform-histogram", "curvature",      "features", "tf",
                                        "local",         "features+linear",   "curvature+linear"};
    std::vector<int> buckets{2, 3, 4, 6, 8, 12, 16, 24};
    std::vector<double> tolerances{0.002, 0.005, 0.01, 0.02, 0.04};
    double linear_tolerance = 0.005;
    std::vector<double> targets;
    std::vector<int> tf_use;
    double free_stream = 0.0;
    bool free_stream_given = false;
    int views = max_error_views;
    int size = 500;
    std::string render_size = "500x500";
    std::vector<double> view{30.0, 20.0};
    int frames = 5;
    bool tetrahedra = false;
    bool no_skip_empty = false;
    std::string overlap = "average";
    std::string csv, markdown;
    std::vector<std::string> plots;
    std::vector<std::string> decimation_plots;
    int threads = 0;
    bool json = false;
};

/// One level of the sweep (strategy "none" is the undecimated scene).
struct Row {
    std::string strategy;
    std::string parameter;  ///< "N=8", "tol=0.01", "target=0.6", "" for none and tf
    std::size_t boundaries = 0;
    double decimation = 0.0;
    std::size_t faces = 0, faces_kept = 0;
    double decimation_seconds = 0.0;
    double frame_seconds = 0.0;
    double speedup = 1.0;
    double error = 0.0, max_view_error = 0.0, mean_ssim = 1.0, min_psnr = 0.0;
    double xray_seconds = 0.0;  ///< rendering the decimated x-ray images
};

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string format(const char* fmt, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, v);
    return buf;
}

std::string lower_extension(const std::string& path) {
    std::string e = std::filesystem::path(path).extension().string();
    for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
    return e;
}

void write_text(const std::string& path, const std::string& text) {
    write_file_atomically(path, [&](std::FILE* f) {
        if (std::fwrite(text.data(), 1, text.size(), f) != text.size()) throw Error("write failed", path);
    });
}

std::string csv_of(const std::vector<Row>& rows) {
    std::ostringstream o;
    o << "strategy,parameter,boundaries,decimation,faces,faces_kept,decimation_ms,frame_ms,speedup,error,"
         "max_view_error,mean_ssim,min_psnr,xray_seconds\n";
    for (const Row& r : rows)
        o << r.strategy << ',' << r.parameter << ',' << r.boundaries << ',' << format("%.6f", r.decimation) << ','
          << r.faces << ',' << r.faces_kept << ',' << format("%.4f", 1e3 * r.decimation_seconds) << ','
          << format("%.3f", 1e3 * r.frame_seconds) << ',' << format("%.4f", r.speedup) << ','
          << format("%.6f", r.error) << ',' << format("%.6f", r.max_view_error) << ',' << format("%.6f", r.mean_ssim)
          << ',' << (std::isfinite(r.min_psnr) ? format("%.3f", r.min_psnr) : std::string("inf")) << ','
          << format("%.4f", r.xray_seconds) << '\n';
    return o.str();
}

std::string markdown_of(const std::vector<Row>& rows) {
    std::ostringstream o;
    o << "| strategy | parameter | decimation | faces kept | decimation ms | frame ms | speed-up | error | max view "
         "error | mean SSIM |\n";
    o << "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
    for (const Row& r : rows)
        o << "| " << r.strategy << " | " << (r.parameter.empty() ? "-" : r.parameter) << " | "
          << format("%.1f%%", 100.0 * r.decimation) << " | " << r.faces_kept << " | "
          << format("%.2f", 1e3 * r.decimation_seconds) << " | " << format("%.1f", 1e3 * r.frame_seconds) << " | "
          << format("%.2fx", r.speedup) << " | " << format("%.4f", r.error) << " | "
          << format("%.4f", r.max_view_error) << " | " << format("%.4f", r.mean_ssim) << " |\n";
    return o.str();
}

/// Each strategy's levels as BucketChoice options (the sweep's plan, checked before loading).
struct Level {
    BucketChoice choice;
    std::string parameter;
};

std::vector<Level> plan(const BenchArgs& a) {
    std::vector<Level> levels;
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
        // "S+linear": strategy S with polyvol's linear relaxation at --linear-tolerance.
        const bool relaxed = name.ends_with("+linear");
        const std::string s = relaxed ? name.substr(0, name.size() - 7) : name;
        if (relaxed && s == "local") throw Error("--strategies: local+linear means nothing: local is all plane fits");
        const std::size_t first = levels.size();
        auto add = [&](std::string parameter, auto&& set) {
            Level l;
            l.choice.strategy = s;
            l.parameter = std::move(parameter);
            set(l.choice);
            if (relaxed) {
                l.choice.linear = a.linear_tolerance;
                l.choice.linear_given = true;
                l.parameter += (l.parameter.empty() ? "" : " ") + std::string("linear=") + format("%g", a.linear_tolerance);
            }
            levels.push_back(std::move(l));
        };
        if (s == "local") {
            for (double t : fixed ? std::vector<double>{*fixed} : a.tolerances) {
                if (!(t >= 0.0)) throw Error("--tolerances must be >= 0");
                add("tol=" + format("%g", t), [&](BucketChoice& c) { c.tolerance = t, c.tolerance_given = true; });
            }
            continue;
        }
        const Strategy st = naming_option("--strategies", [&] { return parse_strategy(s); });
        if (st == Strategy::user) throw Error("--strategies: 'user' needs its own boundaries; use polyvol error");
        if (st == Strategy::transfer_function) {
            if (fixed) throw Error("--strategies: '" + entry + "': tf takes no parameter (thin it with --tf-use)");
            add(a.tf_use.empty() ? "" : "use=" + std::to_string(a.tf_use.size()) + " of its boundaries",
                [&](BucketChoice& c) { c.use = a.tf_use; });
        } else if (fixed) {
            const int n = static_cast<int>(*fixed);
            if (n != *fixed || n < 1) throw Error("--strategies: '" + entry + "': N must be a whole number >= 1");
            add("N=" + std::to_string(n), [&](BucketChoice& c) { c.buckets = n, c.buckets_given = true; });
        } else if (!a.targets.empty()) {
            for (double t : a.targets)
                add("target=" + format("%g", t), [&](BucketChoice& c) { c.target = t, c.target_given = true; });
        } else {
            for (int n : a.buckets) {
                if (n < 1) throw Error("--buckets must be at least 1, got " + std::to_string(n));
                add("N=" + std::to_string(n), [&](BucketChoice& c) { c.buckets = n, c.buckets_given = true; });
            }
        }
        for (std::size_t i = first; i < levels.size(); ++i) levels[i].choice.check("--strategies", true);
    }
    return levels;
}

void run(const BenchArgs& a) {
    if (a.tf.empty()) throw Error("polyvol bench needs --tf FILE: the colour frames are timed with it");
    if (a.strategies.empty()) throw Error("--strategies needs at least one strategy");
    if (!(a.linear_tolerance >= 0.0)) throw Error("--linear-tolerance must be >= 0");
    check_metric_size(a.views, a.size);
    if (a.frames < 1) throw Error("--frames must be at least 1");
    if (a.view.size() != 2 || !std::isfinite(a.view[0]) || !std::isfinite(a.view[1]))
        throw Error("--view needs AZIMUTH,ELEVATION in degrees");
    const auto [width, height] = naming_option("--render-size", [&] { return parse_image_size(a.render_size); });
    for (const auto* list : {&a.plots, &a.decimation_plots})
        for (const std::string& plot : *list)
            if (lower_extension(plot) != ".png" && lower_extension(plot) != ".svg")
                throw Error("--plot: the file must end in .png or .svg", plot);
    for (double t : a.targets) naming_option("--targets", [&] { check_target(t); });
    const std::vector<Level> levels = plan(a);
    const bool any_local =
        std::any_of(levels.begin(), levels.end(), [](const Level& l) { return l.choice.uses_local_fits(); });
    std::optional<tbb::global_control> threads;
    if (a.threads > 0) threads.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(a.threads));

    TransferFunction tf = read_transfer_function(a.tf);
    const std::string field = !a.field.empty() ? a.field : !tf.field().empty() ? tf.field() : "density";
    tf.set_field(field);
    const std::vector<double> tf_points = control_point_values(tf);

    Scene scene = a.scene.load_grids(a.tetrahedra);
    check_memory(estimate_render_bytes(scene, std::max(a.size, width), std::max(a.size, height), 4 * a.views),
                 "the bench's images");
    const SceneDecimation prepared(scene, field, any_local);
    const MetricRamps ramps =
        metric_ramps(scene, field, prepared.histogram(),
                     a.free_stream_given ? std::optional<double>(a.free_stream) : std::nullopt, a.scene.gamma);

    RenderSetup setup;
    setup.field = field;
    Renderer renderer(scene, setup);
    RenderOptions ropt;
    ropt.overlap = parse_overlap_rule(a.overlap);
    const Bounds bounds = scene.grid_bounds();
    RenderOptions colour_options = ropt;
    colour_options.skip_empty = !a.no_skip_empty;
    const Camera colour_camera = orbit_camera(bounds, a.view[0], a.view[1], 1.0, width, height);
    Image image;
    auto frame_time = [&] {
        renderer.render(colour_camera, tf, colour_options, image);  // warm-up: caches, pages, pool
        std::vector<double> t;
        for (int f = 0; f < a.frames; ++f)
            t.push_back(renderer.render(colour_camera, tf, colour_options, image).total_seconds);
        return median(t);
    };

    const XrayErrorOptions xo = metric_options(ramps, a.views, a.size, ropt);
    Progress progress("bench level", levels.size() + 1);
    progress.step(1);
    XrayErrorMetric metric(renderer, bounds, xo);

    std::vector<Row> rows;
    Row none;
    none.strategy = "none";
    std::size_t total_faces = 0;
    for (const Grid& g : scene.grids()) total_faces += g.topology.n_faces();
    none.faces = none.faces_kept = total_faces;
    none.frame_seconds = frame_time();
    none.xray_seconds = metric.measure(renderer).render_seconds;  // the full set again, warm
    rows.push_back(none);

    for (std::size_t i = 0; i < levels.size(); ++i) {
        progress.step(i + 2);
        const Level& l = levels[i];
        const SceneDecimationResult d = prepared.run(l.choice, tf_points);
        for (std::size_t g = 0; g < scene.size(); ++g) renderer.set_face_active(g, d.masks[g].face_active);
        Row r;
        r.strategy = l.choice.label();
        r.parameter = l.parameter;
        if (d.target) r.parameter += " (N=" + std::to_string(d.target->n) + ")";
        r.boundaries = d.boundaries.size();
        r.decimation = d.decimation();
        r.faces = d.faces();
        r.faces_kept = d.faces_kept();
        r.decimation_seconds = d.seconds;
        r.frame_seconds = frame_time();
        r.speedup = none.frame_seconds / r.frame_seconds;
        const XrayError e = metric.measure(renderer);
        r.error = e.error;
        r.max_view_error = e.max_view_error;
        r.xray_seconds = e.render_seconds;
        double ssim = 0.0, psnr = std::numeric_limits<double>::infinity();
        for (const ViewError& v : e.views) ssim += v.pair.ssim, psnr = std::min(psnr, v.pair.psnr());
        r.mean_ssim = ssim / double(e.views.size());
        r.min_psnr = psnr;
        rows.push_back(r);
    }
    for (std::size_t g = 0; g < scene.size(); ++g) renderer.set_face_active(g, {});

    if (!a.csv.empty()) write_text(a.csv, csv_of(rows));
    if (!a.markdown.empty()) write_text(a.markdown, markdown_of(rows));
    // One curve per strategy, its levels in order of error; the undecimated scene a point.
    auto plot_of = [&](const std::string& title, const std::string& y_label, double none_y, auto&& y_of) {
        LinePlot p;
        p.title = title;
        p.x_label = "x-ray error, " + std::to_string(metric.directions().size() * xo.ramps.size()) + " image pairs of " +
                    std::to_string(a.size) + " x " + std::to_string(a.size);
        p.y_label = y_label;
        p.series.push_back({"undecimated", {{0.0, none_y}}, false});
        for (const Row& r : rows) {
            if (r.strategy == "none") continue;
            auto it = std::find_if(p.series.begin(), p.series.end(), [&](const PlotSeries& s) { return s.name == r.strategy; });
            if (it == p.series.end()) {
                p.series.push_back({r.strategy, {}, true});
                it = std::prev(p.series.end());
            }
            it->points.emplace_back(r.error, y_of(r));
        }
        for (PlotSeries& s : p.series) std::sort(s.points.begin(), s.points.end());
        return p;
    };
    if (!a.plots.empty()) {
        const LinePlot p = plot_of("Frame time against x-ray error",
                                   "median frame time, ms (" + std::to_string(width) + " x " + std::to_string(height) + ")",
                                   1e3 * none.frame_seconds, [](const Row& r) { return 1e3 * r.frame_seconds; });
        for (const std::string& plot : a.plots) write_line_plot(plot, p);
    }
    if (!a.decimation_plots.empty()) {
        const LinePlot p = plot_of("Decimation against x-ray error", "faces removed, %", 0.0,
                                   [](const Row& r) { return 100.0 * r.decimation; });
        for (const std::string& plot : a.decimation_plots) write_line_plot(plot, p);
    }

    if (a.json) {
        using nlohmann::json;
        json jr = json::array();
        for (const Row& r : rows)
            jr.push_back({{"strategy", r.strategy},
                          {"parameter", r.parameter},
                          {"boundaries", r.boundaries},
                          {"decimation", r.decimation},
                          {"faces", r.faces},
                          {"faces_kept", r.faces_kept},
                          {"decimation_seconds", r.decimation_seconds},
                          {"frame_seconds", r.frame_seconds},
                          {"speedup", r.speedup},
                          {"error", r.error},
                          {"max_view_error", r.max_view_error},
                          {"mean_ssim", r.mean_ssim},
                          {"min_psnr", std::isfinite(r.min_psnr) ? json(r.min_psnr) : json(nullptr)},
                          {"xray_seconds", r.xray_seconds}});
        json rj = json::array();
        for (std::size_t r = 0; r < xo.ramps.size(); ++r)
            rj.push_back({{"name", xo.ramp_names[r]}, {"lo", xo.ramps[r].lo}, {"hi", xo.ramps[r].hi}});
        std::cout << json{{"field", field},
                          {"free_stream", ramps.free_stream ? json(*ramps.free_stream) : json(nullptr)},
                          {"ramps", rj},
                          {"views", metric.directions().size()},
                          {"size", a.size},
                          {"render_size", {width, height}},
                          {"frames", a.frames},
                          {"skip_empty", !a.no_skip_empty},
                          {"rows", jr}}
                         .dump(2)
                  << "\n";
        return;
    }
    std::printf("%s", markdown_of(rows).c_str());
    for (const std::string* f : {&a.csv, &a.markdown})
        if (!f->empty()) std::printf("wrote %s\n", f->c_str());
    for (const auto* list : {&a.plots, &a.decimation_plots})
        for (const std::string& plot : *list) std::printf("wrote %s\n", plot.c_str());
}

}  // namespace

void add_bench_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("bench", "Run time against error: sweep decimation strategies and parameters");
    auto a = std::make_shared<BenchArgs>();
    a->scene.add_to(*cmd);
    cmd->add_option("--tf", a->tf, "Transfer function for the timed colour frames and the tf strategy")->required();
    cmd->add_option("--field", a->field, "Vertex field (default: the transfer function's, else density)");
    cmd->add_option("--strategies", a->strategies,
                    "Comma-separated: uniform-range, uniform-histogram, curvature, features, tf, local; S+linear for "
                    "strategy S relaxed by plane fits (polyvol's own); S:P fixes S's N (or local's tolerance) to P")
        ->delimiter(',');
    cmd->add_option("--buckets", a->buckets, "The counted strategies' N values, comma-separated")->delimiter(',');
    cmd->add_option("--targets", a->targets, "Instead of --buckets: wanted decimations (0..1), N searched")
        ->delimiter(',');
    cmd->add_option("--tf-use", a->tf_use, "Thin the tf strategy's boundaries to these indices (as decimate --use)")
        ->delimiter(',');
    cmd->add_option("--tolerances", a->tolerances, "The local baseline's tolerances, comma-separated")->delimiter(',');
    cmd->add_option("--linear-tolerance", a->linear_tolerance, "The plane-fit tolerance of the S+linear strategies");
    cmd->add_option("--free-stream", a->free_stream, "Free-stream value splitting the two x-ray ramps");
    cmd->add_option("--views", a->views, "Error-metric viewpoints, 1 to 16");
    cmd->add_option("--size", a->size, "Error-metric image side in pixels");
    cmd->add_option("--render-size", a->render_size, "Colour frame size WxH");
    cmd->add_option("--view", a->view, "Colour frame AZIMUTH,ELEVATION in degrees")->delimiter(',');
    cmd->add_option("--frames", a->frames, "Colour frames timed per level (median reported)");
    cmd->add_flag("--tetrahedra", a->tetrahedra, "Split curvilinear blocks into 5 tetrahedra a hexahedron first");
    cmd->add_flag("--no-skip-empty", a->no_skip_empty,
                  "Time the colour frames without empty-space skipping (as the paper's renderer, which had none)");
    cmd->add_option("--overlap", a->overlap, "Where grids overlap: average, sum or priority")
        ->check(CLI::IsMember({"average", "sum", "priority"}));
    cmd->add_option("--csv", a->csv, "Write the rows as CSV");
    cmd->add_option("--plot", a->plots, "Plot frame time against error (.png or .svg; repeatable)");
    cmd->add_option("--decimation-plot", a->decimation_plots,
                    "Plot the fraction of faces removed against error (.png or .svg; repeatable)");
    cmd->add_option("--markdown", a->markdown, "Write the rows as a Markdown table");
    cmd->add_option("--threads", a->threads, "Threads (default: all cores)")->check(CLI::PositiveNumber);
    cmd->add_flag("--json", a->json, "Print one JSON object");
    cmd->callback([a, cmd] {
        a->free_stream_given = cmd->count("--free-stream") > 0;
        run(*a);
    });
}

}  // namespace polyvol::cli
