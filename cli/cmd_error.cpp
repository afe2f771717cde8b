// SPDX-License-Identifier: MIT
// polyvol error: the paper's image-based error of one decimation (section 4): x-ray images
// of the full and the decimated scene from 16 hemisphere views, two ramps (below and above
// free stream), compared pixel by pixel; optionally the image pairs and differences.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include "bucket_choice.hpp"
#include "commands.hpp"
#include "polyvol/decimate.hpp"
#include "polyvol/render.hpp"
#include "polyvol/render/memory_estimate.hpp"
#include "scene_decimation.hpp"
#include "scene_options.hpp"
#include "xray_ramps.hpp"

namespace polyvol::cli {

namespace {

struct ErrorArgs {
    SceneOptions scene;
    BucketChoice buckets;  ///< .strategy is --strategy
    std::string tf;
    std::string field;
    double free_stream = 0.0;
    bool free_stream_given = false;
    int views = max_error_views;
    int size = 500;
    bool tetrahedra = false;
    std::string overlap = "average";
    std::string images;
    double difference_gain = 4.0;
    int threads = 0;
    bool json = false;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string view_file(const std::string& dir, std::size_t view, const std::string& ramp, const char* what) {
    char name[96];
    std::snprintf(name, sizeof name, "view%02zu_%s_%s.png", view + 1, ramp.c_str(), what);
    return (std::filesystem::path(dir) / name).string();
}

nlohmann::json psnr_json(const ImagePairError& p) {
    return std::isfinite(p.psnr()) ? nlohmann::json(p.psnr()) : nlohmann::json(nullptr);
}

void run(const ErrorArgs& a) {
    const auto t_start = std::chrono::steady_clock::now();
    a.buckets.check("--strategy", !a.tf.empty());
    if (a.buckets.strategy != "tf" && !a.tf.empty()) throw Error("--tf goes with --strategy tf");
    check_metric_size(a.views, a.size);
    if (!(a.difference_gain > 0.0)) throw Error("--difference-gain must be positive");
    std::optional<tbb::global_control> threads;
    if (a.threads > 0) threads.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(a.threads));

    std::optional<TransferFunction> tf;
    if (!a.tf.empty()) tf = read_transfer_function(a.tf);
    const std::string field = !a.field.empty() ? a.field : tf && !tf->field().empty() ? tf->field() : "density";

    Scene scene = a.scene.load_grids(a.tetrahedra);
    check_memory(estimate_render_bytes(scene, a.size, a.size, 4 * a.views),
                 "the error metric's " + std::to_string(a.views) + " views at " + std::to_string(a.size) + " x " +
                     std::to_string(a.size));

    const SceneDecimation prepared(scene, field, a.buckets.uses_local_fits(), a.buckets.regions());
    const SceneDecimationResult dec =
        prepared.run(a.buckets, tf ? control_point_values(*tf) : std::vector<double>{});
    const MetricRamps ramps =
        metric_ramps(scene, field, prepared.histogram(),
                     a.free_stream_given ? std::optional<double>(a.free_stream) : std::nullopt, a.scene.gamma);

    RenderSetup setup;
    setup.field = field;
    Renderer renderer(scene, setup);
    RenderOptions render;
    render.overlap = parse_overlap_rule(a.overlap);
    const XrayErrorOptions o = metric_options(ramps, a.views, a.size, render);
    XrayErrorMetric metric(renderer, scene.grid_bounds(), o);
    for (std::size_t g = 0; g < scene.size(); ++g) renderer.set_face_active(g, dec.masks[g].face_active);
    std::vector<XrayImage> decimated;
    const XrayError err = metric.measure(renderer, a.images.empty() ? nullptr : &decimated);

    if (!a.images.empty()) {
        std::filesystem::create_directories(a.images);
        const std::size_t nr = o.ramps.size();
        for (std::size_t v = 0; v < metric.directions().size(); ++v)
            for (std::size_t r = 0; r < nr; ++r) {
                const std::size_t i = v * nr + r;
                const double norm = metric.normalisation()[i];
                write_xray(view_file(a.images, v, o.ramp_names[r], "full"), metric.reference()[i], norm);
                write_xray(view_file(a.images, v, o.ramp_names[r], "decimated"), decimated[i], norm);
                write_xray(view_file(a.images, v, o.ramp_names[r], "difference"),
                           difference_image(metric.reference()[i], decimated[i], norm, a.difference_gain), 1.0);
            }
    }
    const double seconds = seconds_since(t_start);

    if (a.json) {
        using nlohmann::json;
        json views = json::array();
        for (const ViewError& v : err.views)
            views.push_back({{"direction", {v.direction.x, v.direction.y, v.direction.z}},
                             {"ramp", o.ramp_names[v.ramp]},
                             {"error", v.pair.error()},
                             {"mse", v.pair.mse},
                             {"psnr", psnr_json(v.pair)},
                             {"ssim", v.pair.ssim},
                             {"normalisation", metric.normalisation()[&v - err.views.data()]},
                             {"observed_pixels", v.pair.observed}});
        json rj = json::array();
        for (std::size_t r = 0; r < o.ramps.size(); ++r)
            rj.push_back({{"name", o.ramp_names[r]}, {"lo", o.ramps[r].lo}, {"hi", o.ramps[r].hi}});
        json j = {{"error", err.error},
                  {"max_view_error", err.max_view_error},
                  {"decimation", dec.decimation()},
                  {"faces", dec.faces()},
                  {"faces_kept", dec.faces_kept()},
                  {"strategy", a.buckets.strategy},
                  {"field", field},
                  {"boundaries", dec.boundaries},
                  {"free_stream", ramps.free_stream ? json(*ramps.free_stream) : json(nullptr)},
                  {"free_stream_source", ramps.free_stream_source},
                  {"ramps", rj},
                  {"size", a.size},
                  {"image_pairs", err.views.size()},
                  {"views", views},
                  {"decimation_seconds", dec.seconds},
                  {"reference_seconds", metric.reference_seconds()},
                  {"decimated_seconds", err.render_seconds},
                  {"compare_seconds", err.compare_seconds},
                  {"seconds", seconds}};
        if (dec.n) j["buckets"] = *dec.n;
        if (a.buckets.strategy == "local") j["tolerance"] = a.buckets.tolerance;
        if (a.buckets.linear_given) j["linear"] = a.buckets.linear;
        if (!a.images.empty()) j["images"] = a.images;
        std::cout << j.dump(2) << "\n";
        return;
    }
    std::printf("decimation %s", a.buckets.strategy.c_str());
    if (dec.n) std::printf(" %d", *dec.n);
    std::printf(": %.1f%% of faces removed (%zu of %zu kept) in %.2f ms\n", 100.0 * dec.decimation(), dec.faces_kept(),
                dec.faces(), 1e3 * dec.seconds);
    if (ramps.free_stream)
        std::printf("free stream %s = %.6g (%s)\n", field.c_str(), *ramps.free_stream, ramps.free_stream_source.c_str());
    std::printf("x-ray error %.4f over %zu image pairs (%zu views x %zu ramps, %d x %d), max view error %.4f\n",
                err.error, err.views.size(), metric.directions().size(), o.ramps.size(), a.size, a.size,
                err.max_view_error);
    std::printf("view ramp    error    psnr    ssim  direction\n");
    for (std::size_t i = 0; i < err.views.size(); ++i) {
        const ViewError& v = err.views[i];
        std::printf("%4zu %-5s %7.4f %7.2f %7.4f  (%.3f, %.3f, %.3f)\n", i / o.ramps.size() + 1,
                    o.ramp_names[v.ramp].c_str(), v.pair.error(), std::isfinite(v.pair.psnr()) ? v.pair.psnr() : 999.99,
                    v.pair.ssim, v.direction.x, v.direction.y, v.direction.z);
    }
    std::printf("x-ray images: reference %.3f s, decimated %.3f s, compare %.3f s; total %.2f s\n",
                metric.reference_seconds(), err.render_seconds, err.compare_seconds, seconds);
    if (!a.images.empty()) std::printf("wrote %zu images to %s\n", 3 * err.views.size(), a.images.c_str());
}

}  // namespace

void add_error_command(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "error", "The paper's image-based error of a decimation: x-ray images from 16 views, full against decimated");
    auto a = std::make_shared<ErrorArgs>();
    a->scene.add_to(*cmd);
    cmd->add_option("--strategy", a->buckets.strategy,
                    "uniform-range, uniform-histogram (N buckets), curvature, features (N boundaries), tf, user, "
                    "or local (the paper's local-linearity baseline); --linear relaxes a bucket strategy")
        ->required()
        ->check(CLI::IsMember({"uniform-range", "uniform-histogram", "curvature", "features", "tf", "user", "local"}));
    a->buckets.add_to(*cmd);
    cmd->add_option("--tf", a->tf, "Transfer function file for --strategy tf");
    cmd->add_option("--field", a->field, "Vertex field (default: the transfer function's, else density)");
    cmd->add_option("--free-stream", a->free_stream,
                    "Free-stream value splitting the two ramps (default: from the PLOT3D Q file; without either, "
                    "one ramp over the range)");
    cmd->add_option("--views", a->views, "Viewpoints on the hemisphere, 1 to 16 (two ramps each for CFD data)");
    cmd->add_option("--size", a->size, "Image side in pixels");
    cmd->add_flag("--tetrahedra", a->tetrahedra, "Split curvilinear blocks into 5 tetrahedra a hexahedron first");
    cmd->add_option("--overlap", a->overlap, "Where grids overlap: average, sum or priority")
        ->check(CLI::IsMember({"average", "sum", "priority"}));
    cmd->add_option("--images", a->images,
                    "Directory for each pair's full, decimated and difference images (PNG, each pair on its reference's scale)");
    cmd->add_option("--difference-gain", a->difference_gain, "Difference images show |full - decimated| times this");
    cmd->add_option("--threads", a->threads, "Threads (default: all cores)")->check(CLI::PositiveNumber);
    cmd->add_flag("--json", a->json, "Print one JSON object");
    cmd->callback([a, cmd] {
        a->buckets.note_given(*cmd);
        a->free_stream_given = cmd->count("--free-stream") > 0;
        run(*a);
    });
}

}  // namespace polyvol::cli
