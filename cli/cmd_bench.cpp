// SPDX-License-Identifier: MIT
// polyvol bench: run time against error. Sweeps decimation strategies and their parameters
// (the pipeline's sweep); for each level records decimation, faces kept, decimation time, the
// median colour frame time and the x-ray error (the paper's metric), and writes a CSV, a plot
// of frame time against error and a Markdown table.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "note_log.hpp"
#include "line_plot.hpp"
#include "metric_options.hpp"
#include "option_checks.hpp"
#include "polyvol/convert/file_io.hpp"
#include "polyvol/pipeline.hpp"
#include "polyvol/pipeline/report.hpp"
#include "progress.hpp"
#include "scene_options.hpp"

namespace polyvol::cli {

namespace {

struct BenchArgs {
    SceneOptions scene;
    std::string tf;
    std::string field;
    pipeline::SweepRequest sweep;
    MetricOptions metric;
    std::string render_size = "500x500";
    std::vector<double> view{30.0, 20.0};
    int frames = 5;
    bool tetrahedra = false;
    bool no_skip_empty = false;
    std::string csv, markdown;
    std::vector<std::string> plots;
    std::vector<std::string> decimation_plots;
    int threads = 0;
    bool json = false;
};

std::string format(const char* fmt, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, v);
    return buf;
}

void write_text(const std::string& path, const std::string& text) {
    write_file_atomically(path, [&](std::FILE* f) {
        if (std::fwrite(text.data(), 1, text.size(), f) != text.size()) throw Error("write failed", path);
    });
}

std::string csv_of(std::span<const pipeline::SweepRow> rows) {
    std::ostringstream o;
    o << "strategy,parameter,boundaries,decimation,faces,faces_kept,decimation_ms,frame_ms,speedup,error,"
         "max_view_error,mean_ssim,min_psnr,xray_seconds,colour_error\n";
    for (const pipeline::SweepRow& r : rows)
        o << r.strategy << ',' << r.parameter << ',' << r.boundaries << ',' << format("%.6f", r.decimation) << ','
          << r.faces << ',' << r.faces_kept << ',' << format("%.4f", 1e3 * r.decimation_seconds) << ','
          << format("%.3f", 1e3 * r.frame_seconds) << ',' << format("%.4f", r.speedup) << ','
          << format("%.6f", r.error) << ',' << format("%.6f", r.max_view_error) << ',' << format("%.6f", r.mean_ssim)
          << ',' << (std::isfinite(r.min_psnr) ? format("%.3f", r.min_psnr) : std::string("inf")) << ','
          << format("%.4f", r.xray_seconds) << ',' << format("%.6f", r.colour_error) << '\n';
    return o.str();
}

std::string markdown_of(std::span<const pipeline::SweepRow> rows) {
    std::ostringstream o;
    o << "| strategy | parameter | decimation | faces kept | decimation ms | frame ms | speed-up | error | max view "
         "error | mean SSIM | colour error |\n";
    o << "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
    for (const pipeline::SweepRow& r : rows)
        o << "| " << r.strategy << " | " << (r.parameter.empty() ? "-" : r.parameter) << " | "
          << format("%.1f%%", 100.0 * r.decimation) << " | " << r.faces_kept << " | "
          << format("%.2f", 1e3 * r.decimation_seconds) << " | " << format("%.1f", 1e3 * r.frame_seconds) << " | "
          << format("%.2fx", r.speedup) << " | " << format("%.4f", r.error) << " | "
          << format("%.4f", r.max_view_error) << " | " << format("%.4f", r.mean_ssim) << " | "
          << format("%.4f", r.colour_error) << " |\n";
    return o.str();
}

/// The sweep's parameter lists apply to some entries of --strategies only: one that no
/// entry takes is refused, naming it.
void check_parameter_lists(const BenchArgs& a, const CLI::App& cmd) {
    bool local = false, counted = false, tf = false, relaxed = false, automatic = false;
    for (const std::string& entry : a.sweep.strategies) {
        const bool fixed = entry.find(':') != std::string::npos;
        std::string name = entry.substr(0, entry.find(':'));
        if (name.ends_with("+linear")) {
            relaxed = true;
            name.resize(name.size() - 7);
        } else if (name.ends_with("+isolated")) {
            name.resize(name.size() - 9);
            relaxed = relaxed || name != "local";
        }
        if (name == "tf") tf = true;
        if (fixed) continue;  // S:P takes its parameter from the entry
        if (name == "local") local = true;
        if (name == "auto") automatic = true;
        if (name == "uniform-range" || name == "uniform-histogram" || name == "curvature" || name == "features")
            counted = true;
    }
    if (given(cmd, "--buckets") && given(cmd, "--targets"))
        throw Error("--targets replaces --buckets (N is searched for each target): give one");
    const std::string counted_entries =
        "uniform-range, uniform-histogram, curvature or features entry without ':N' in --strategies";
    refuse_if_given(cmd, "--buckets", !counted, "are the N values of each " + counted_entries + "; there is none");
    refuse_if_given(cmd, "--targets", !counted && !automatic,
                    "are searched for by each " + counted_entries + " or auto; there is none");
    refuse_if_given(cmd, "--tolerances", !local,
                    "are the local baseline's; --strategies has no 'local' entry (local:P fixes its own)");
    refuse_if_given(cmd, "--tf-use", !tf, "thins the tf strategy's boundaries; --strategies has no 'tf' entry");
    refuse_if_given(cmd, "--linear-tolerance", !relaxed,
                    "is the tolerance of the S+linear and S+isolated entries; --strategies has none");
}

void run(const BenchArgs& a, const CLI::App& cmd) {
    if (a.tf.empty()) throw Error("polyvol bench needs --tf FILE: the colour frames are timed with it");
    if (a.sweep.strategies.empty()) throw Error("--strategies needs at least one strategy");
    if (!(a.sweep.linear_tolerance >= 0.0)) throw Error("--linear-tolerance must be >= 0");
    check_parameter_lists(a, cmd);
    pipeline::check_metric_size(a.metric.views, a.metric.size);
    if (a.frames < 1) throw Error("--frames must be at least 1");
    if (a.view.size() != 2 || !std::isfinite(a.view[0]) || !std::isfinite(a.view[1]))
        throw Error("--view needs AZIMUTH,ELEVATION in degrees");
    const auto [width, height] = naming_option("--render-size", [&] { return parse_image_size(a.render_size); });
    for (const auto* list : {&a.plots, &a.decimation_plots})
        for (const std::string& plot : *list)
            if (lower_extension(plot) != ".png" && lower_extension(plot) != ".svg")
                throw Error("--plot: the file must end in .png or .svg", plot);
    for (double t : a.sweep.targets) naming_option("--targets", [&] { check_target(t); });
    // Every output before the sweep: a long run must not fail at its end.
    if (!a.csv.empty()) check_output_file(a.csv, "--csv");
    if (!a.markdown.empty()) check_output_file(a.markdown, "--markdown");
    for (const std::string& plot : a.plots) check_output_file(plot, "--plot");
    for (const std::string& plot : a.decimation_plots) check_output_file(plot, "--decimation-plot");
    const std::vector<pipeline::SweepLevel> levels = pipeline::plan_sweep(a.sweep);
    const pipeline::ThreadLimit threads(a.threads);

    TransferFunction tf = read_transfer_function(a.tf);
    const std::string field = pipeline::field_for(a.field, &tf);
    tf.set_field(field);

    Scene scene = pipeline::load_grids(a.scene.request(a.tetrahedra));
    pipeline::check_render_memory(scene, std::max(a.metric.size, width), std::max(a.metric.size, height), 4 * a.metric.views,
                                  "the bench's images");
    refuse_if_given(cmd, "--overlap", scene.size() < 2, "is the rule where grids overlap; the scene has one grid");
    pipeline::Session session(std::move(scene), pipeline::SessionSetup(field));

    const pipeline::MetricRequest metric = a.metric.request(cmd, a.scene.gamma);
    pipeline::SweepTiming timing;
    timing.tf = &tf;
    timing.camera.azimuth = a.view[0];
    timing.camera.elevation = a.view[1];
    timing.width = width;
    timing.height = height;
    timing.frames = a.frames;
    timing.skip_empty = !a.no_skip_empty;
    Progress progress("bench level", levels.size() + 1);
    const std::vector<pipeline::SweepRow> rows = session.sweep(
        levels, timing, metric, control_point_values(tf), [&](std::size_t done, std::size_t) { progress.step(done); });
    const pipeline::SweepRow& none = rows.front();
    const XrayErrorMetric& m = session.metric();

    if (!a.csv.empty()) write_text(a.csv, csv_of(rows));
    if (!a.markdown.empty()) write_text(a.markdown, markdown_of(rows));
    // One curve per strategy, its levels in order of error; the undecimated scene a point.
    auto plot_of = [&](const std::string& title, const std::string& y_label, double none_y, auto&& y_of) {
        LinePlot p;
        p.title = title;
        p.x_label = "x-ray error, " + std::to_string(m.directions().size() * m.options().ramps.size()) + " image pairs of " +
                    std::to_string(a.metric.size) + " x " + std::to_string(a.metric.size);
        p.y_label = y_label;
        p.series.push_back({"undecimated", {{0.0, none_y}}, false});
        for (const pipeline::SweepRow& r : rows) {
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
        LinePlot p = plot_of("Frame time against x-ray error",
                             "median frame time, ms (" + std::to_string(width) + " x " + std::to_string(height) + ")",
                             1e3 * none.frame_seconds, [](const pipeline::SweepRow& r) { return 1e3 * r.frame_seconds; });
        // The frontier: the levels no other level beats in both error and frame time, that is
        // the best error at each speed.
        PlotSeries frontier{"frontier", {}, true};
        for (const pipeline::SweepRow& r : rows) {
            const bool beaten = std::any_of(rows.begin(), rows.end(), [&](const pipeline::SweepRow& o) {
                return o.error <= r.error && o.frame_seconds <= r.frame_seconds &&
                       (o.error < r.error || o.frame_seconds < r.frame_seconds);
            });
            if (!beaten) frontier.points.emplace_back(r.error, 1e3 * r.frame_seconds);
        }
        std::sort(frontier.points.begin(), frontier.points.end());
        p.series.push_back(std::move(frontier));
        for (const std::string& plot : a.plots) write_line_plot(plot, p);
    }
    if (!a.decimation_plots.empty()) {
        const LinePlot p = plot_of("Decimation against x-ray error", "faces removed, %", 0.0,
                                   [](const pipeline::SweepRow& r) { return 100.0 * r.decimation; });
        for (const std::string& plot : a.decimation_plots) write_line_plot(plot, p);
    }

    if (a.json) {
        nlohmann::json j = pipeline::sweep_report(session, timing, metric, rows);
        j["view"] = a.view;  // the colour frames' view, as "render_size" their size
        if (a.threads > 0) j["threads"] = a.threads;
        j["notes"] = notes_json();
        std::cout << j.dump(2) << "\n";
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
    cmd->add_option("--strategies", a->sweep.strategies,
                    "Comma-separated: uniform-range, uniform-histogram, curvature, features, tf, local, auto (at each "
                    "target), auto-error (auto at maximum errors 0.02, 0.03, 0.05, 0.08); S+linear for strategy S "
                    "relaxed by plane fits (polyvol's own), S+isolated with isolated removals (--isolated); S:P "
                    "fixes S's N (or local's tolerance, auto's target, auto-error's error) to P")
        ->delimiter(',');
    cmd->add_option("--buckets", a->sweep.buckets, "The counted strategies' N values, comma-separated")->delimiter(',');
    cmd->add_option("--targets", a->sweep.targets, "Instead of --buckets: wanted decimations (0..1), N searched")
        ->delimiter(',');
    cmd->add_option("--tf-use", a->sweep.tf_use, "Thin the tf strategy's boundaries to these indices (as decimate --use)")
        ->delimiter(',');
    cmd->add_option("--tolerances", a->sweep.tolerances, "The local baseline's tolerances, comma-separated")->delimiter(',');
    cmd->add_option("--linear-tolerance", a->sweep.linear_tolerance, "The plane-fit tolerance of the S+linear strategies");
    cmd->add_option("--free-stream", a->metric.free_stream, "Free-stream value splitting the two x-ray ramps");
    cmd->add_option("--views", a->metric.views, "Error-metric viewpoints, 1 to 16");
    cmd->add_option("--size", a->metric.size, "Error-metric image side in pixels");
    cmd->add_option("--render-size", a->render_size, "Colour frame size WxH");
    cmd->add_option("--view", a->view, "Colour frame AZIMUTH,ELEVATION in degrees")->delimiter(',');
    cmd->add_option("--frames", a->frames, "Colour frames timed per level (median reported)");
    cmd->add_flag("--tetrahedra", a->tetrahedra, "Split curvilinear blocks into 5 tetrahedra a hexahedron first");
    cmd->add_flag("--no-skip-empty", a->no_skip_empty,
                  "Time the colour frames without empty-space skipping (as the paper's renderer, which had none)");
    cmd->add_option("--overlap", a->metric.overlap, "Where grids overlap: average, sum or priority")
        ->check(CLI::IsMember({"average", "sum", "priority"}));
    cmd->add_option("--csv", a->csv, "Write the rows as CSV");
    cmd->add_option("--plot", a->plots, "Plot frame time against error (.png or .svg; repeatable)");
    cmd->add_option("--decimation-plot", a->decimation_plots,
                    "Plot the fraction of faces removed against error (.png or .svg; repeatable)");
    cmd->add_option("--markdown", a->markdown, "Write the rows as a Markdown table");
    cmd->add_option("--threads", a->threads, "Threads (default: all cores)")->check(CLI::PositiveNumber);
    cmd->add_flag("--json", a->json, "Print one JSON object");
    cmd->callback([a, cmd] { run(*a, *cmd); });
}

}  // namespace polyvol::cli
