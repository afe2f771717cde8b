// SPDX-License-Identifier: MIT
// polyvol error: the paper's image-based error of one decimation (section 4): x-ray images
// of the full and the decimated scene from 16 hemisphere views, two ramps (below and above
// free stream), compared pixel by pixel; optionally the image pairs and differences.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "note_log.hpp"
#include "polyvol/mesh/atomic_file.hpp"
#include "level_options.hpp"
#include "metric_options.hpp"
#include "option_checks.hpp"
#include "polyvol/pipeline.hpp"
#include "polyvol/pipeline/report.hpp"
#include "scene_options.hpp"

namespace polyvol::cli {

namespace {

struct ErrorArgs {
    SceneOptions scene;
    LevelOptions buckets;  ///< .strategy is --strategy
    std::string tf;
    std::string field;
    MetricOptions metric;
    bool tetrahedra = false;
    std::string images;
    double difference_gain = 4.0;
    int threads = 0;
    bool json = false;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void run(const ErrorArgs& a, const CLI::App& cmd) {
    const auto t_start = std::chrono::steady_clock::now();
    pipeline::LevelRequest request = a.buckets.request(cmd);
    request.check("--strategy", !a.tf.empty());
    // auto judges by the metric's ramps: the same free stream (given, or the Q file's)
    request.free_stream = a.metric.request(cmd, a.scene.gamma).free_stream;
    request.gamma = a.scene.gamma;
    pipeline::check_metric_size(a.metric.views, a.metric.size);
    if (!(a.difference_gain > 0.0)) throw Error("--difference-gain must be positive");
    if (!a.images.empty()) check_output_directory(a.images, "--images");
    refuse_if_given(cmd, "--difference-gain", a.images.empty(), "scales the difference images of --images DIR");
    const pipeline::ThreadLimit threads(a.threads);

    std::optional<TransferFunction> tf;
    if (!a.tf.empty()) tf = read_transfer_function(a.tf);
    const std::string field = pipeline::field_for(a.field, tf ? &*tf : nullptr);

    Scene scene = pipeline::load_grids(a.scene.request(a.tetrahedra));
    pipeline::check_render_memory(scene, a.metric.size, a.metric.size, 4 * a.metric.views,
                                  "the error metric's " + std::to_string(a.metric.views) + " views at " +
                                      std::to_string(a.metric.size) + " x " + std::to_string(a.metric.size));
    refuse_if_given(cmd, "--overlap", scene.size() < 2, "is the rule where grids overlap; the scene has one grid");
    pipeline::Session session(std::move(scene), pipeline::SessionSetup(field));
    const pipeline::Level level = session.decimate(request, tf ? control_point_values(*tf) : std::vector<double>{}, true);

    const pipeline::MetricRequest metric = a.metric.request(cmd, a.scene.gamma);
    std::vector<XrayImage> decimated;
    const XrayError err = session.error(level, metric, a.images.empty() ? nullptr : &decimated);
    std::optional<pipeline::ColourError> colour;
    if (tf) {
        pipeline::ColourErrorRequest c;
        c.tf = &*tf;
        c.views = metric.views;
        c.size = metric.size;
        c.render = metric.render;
        colour = session.colour_error(level, c);
    }
    std::size_t images_written = 0;
    if (!a.images.empty())
        images_written = pipeline::write_error_images(a.images, session.metric(), decimated, a.difference_gain);
    const double seconds = seconds_since(t_start);

    if (a.json) {
        nlohmann::json j = pipeline::error_report(session, request, level, metric, err, seconds);
        if (colour) j["colour_error"] = pipeline::colour_error_json(*colour, a.tf);
        if (!a.images.empty()) j["images"] = a.images;
        if (a.threads > 0) j["threads"] = a.threads;
        j["notes"] = notes_json();
        std::cout << j.dump(2) << "\n";
        return;
    }
    const pipeline::MetricRamps& ramps = session.metric_ramps();
    const XrayErrorMetric& m = session.metric();
    std::printf("decimation %s", request.strategy.c_str());
    if (level.n) std::printf(" %d", *level.n);
    std::printf(": %.1f%% of faces removed (%zu of %zu kept) in %.2f ms\n", 100.0 * level.decimation(),
                level.faces_kept(), level.faces(), 1e3 * level.seconds);
    if (ramps.free_stream)
        std::printf("free stream %s = %.6g (%s)\n", field.c_str(), *ramps.free_stream, ramps.free_stream_source.c_str());
    std::printf("x-ray error %.4f over %zu image pairs (%zu views x %zu ramps, %d x %d), max view error %.4f\n",
                err.error, err.views.size(), m.directions().size(), ramps.ramps.size(), a.metric.size, a.metric.size,
                err.max_view_error);
    std::printf("view ramp    error    psnr    ssim  direction\n");
    for (std::size_t i = 0; i < err.views.size(); ++i) {
        const ViewError& v = err.views[i];
        std::printf("%4zu %-5s %7.4f %7.2f %7.4f  (%.3f, %.3f, %.3f)\n", i / ramps.ramps.size() + 1,
                    ramps.names[v.ramp].c_str(), v.pair.error(), std::isfinite(v.pair.psnr()) ? v.pair.psnr() : 999.99,
                    v.pair.ssim, v.direction.x, v.direction.y, v.direction.z);
    }
    if (colour)
        std::printf("colour error %.4f (rms of rgb over %zu views with %s), max view error %.4f\n", colour->error,
                    colour->view_errors.size(), a.tf.c_str(), colour->max_view_error);
    std::printf("x-ray images: reference %.3f s, decimated %.3f s, compare %.3f s; total %.2f s\n",
                m.reference_seconds(), err.render_seconds, err.compare_seconds, seconds);
    if (!a.images.empty()) std::printf("wrote %zu images to %s\n", images_written, a.images.c_str());
}

}  // namespace

void add_error_command(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "error", "The paper's image-based error of a decimation: x-ray images from 16 views, full against decimated");
    auto a = std::make_shared<ErrorArgs>();
    a->scene.add_to(*cmd);
    cmd->add_option("--strategy", a->buckets.strategy,
                    "uniform-range, uniform-histogram (N buckets), curvature, features (N boundaries), tf, user, "
                    "local (the paper's local-linearity baseline) or auto (with --target: the strategy and relaxation "
                    "that err least here; with --max-error: that remove the most within it); --linear relaxes a bucket strategy")
        ->required()
        ->check(CLI::IsMember(std::vector<std::string>(pipeline::level_strategy_names().begin(),
                                                        pipeline::level_strategy_names().end())));
    a->buckets.add_to(*cmd);
    cmd->add_option("--tf", a->tf,
                    "Transfer function file: also measure the colour error with it (rms of colour images from "
                    "the same views), and the boundaries of --strategy tf");
    cmd->add_option("--field", a->field, "Vertex field (default: the transfer function's, else density)");
    cmd->add_option("--free-stream", a->metric.free_stream,
                    "Free-stream value splitting the two ramps (default: from the PLOT3D Q file; without either, "
                    "one ramp over the range)");
    cmd->add_option("--views", a->metric.views, "Viewpoints on the hemisphere, 1 to 16 (two ramps each for CFD data)");
    cmd->add_option("--size", a->metric.size, "Image side in pixels");
    cmd->add_flag("--tetrahedra", a->tetrahedra, "Split curvilinear blocks into 5 tetrahedra a hexahedron first");
    cmd->add_option("--overlap", a->metric.overlap, "Where grids overlap: average, sum or priority")
        ->check(CLI::IsMember({"average", "sum", "priority"}));
    cmd->add_option("--images", a->images,
                    "Directory for each pair's full, decimated and difference images (PNG, each pair on its reference's scale)");
    cmd->add_option("--difference-gain", a->difference_gain, "Difference images show |full - decimated| times this");
    cmd->add_option("--threads", a->threads, "Threads (default: all cores)")->check(CLI::PositiveNumber);
    cmd->add_flag("--json", a->json, "Print one JSON object");
    cmd->callback([a, cmd] { run(*a, *cmd); });
}

}  // namespace polyvol::cli
