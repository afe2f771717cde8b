// SPDX-License-Identifier: MIT
// polyvol decimate: bucket boundaries by a strategy, the decimation rule per grid, and what
// it kept (text or JSON), optionally the kept faces as polydata and a histogram plot.
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "note_log.hpp"
#include "polyvol/mesh/atomic_file.hpp"
#include "histogram_plot.hpp"
#include "level_options.hpp"
#include "polyvol/pipeline.hpp"
#include "polyvol/pipeline/report.hpp"
#include "scene_options.hpp"

namespace polyvol::cli {

namespace {

struct DecimateArgs {
    SceneOptions scene;
    LevelOptions buckets;  ///< .strategy is --strategy
    std::string tf;
    std::string field;
    bool split_tets = false;
    bool json = false;
    std::string out;
    std::string plot;
};

/// Option combinations, checked before any file is read.
void check_args(const DecimateArgs& a, const pipeline::LevelRequest& request) {
    request.check("--strategy", !a.tf.empty());
    if (a.buckets.strategy != "tf" && !a.tf.empty()) throw Error("--tf goes with --strategy tf");
    auto ext = [](const std::string& path) {
        std::string e = std::filesystem::path(path).extension().string();
        for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
        return e;
    };
    if (!a.plot.empty() && ext(a.plot) != ".png" && ext(a.plot) != ".svg")
        throw Error("--plot: the file must end in .png or .svg", a.plot);
    if (!a.out.empty() && ext(a.out) != ".vtk" && ext(a.out) != ".vtp")
        throw Error("--out: the file must end in .vtk (legacy) or .vtp (XML polydata)", a.out);
    if (!a.out.empty()) check_output_file(a.out, "--out");
    if (!a.plot.empty()) check_output_file(a.plot, "--plot");
}

double percent(double fraction) { return 100.0 * fraction; }

void run(const DecimateArgs& a, const CLI::App& cmd) {
    pipeline::LevelRequest request = a.buckets.request(cmd);
    check_args(a, request);

    std::optional<TransferFunction> tf;
    if (!a.tf.empty()) tf = read_transfer_function(a.tf);
    request.gamma = a.scene.gamma;
    const std::string field = pipeline::field_for(a.field, tf ? &*tf : nullptr);

    pipeline::Session session(pipeline::load_grids(a.scene.request(a.split_tets)), pipeline::SessionSetup(field));
    const pipeline::Level level = session.decimate(request, tf ? control_point_values(*tf) : std::vector<double>{}, true);
    const Histogram& hist = session.decimation().histogram();

    if (!a.out.empty()) pipeline::write_kept_faces(a.out, session.decimation(), level);
    if (!a.plot.empty()) {
        // With a transfer function, its opacity (extinction normalised to its largest) too.
        std::vector<std::pair<double, double>> curve;
        if (tf) {
            double top = 0.0;
            for (const auto& p : tf->opacity_points()) top = std::max(top, p.extinction);
            for (const auto& p : tf->opacity_points()) curve.emplace_back(p.value, top > 0 ? p.extinction / top : 0.0);
        }
        write_histogram_plot(a.plot, hist, level.boundaries, field + ", " + request.strategy, curve);
    }

    if (a.json) {
        nlohmann::json j = pipeline::decimate_report(session, request, level);
        j["notes"] = notes_json();
        std::cout << j.dump(2) << "\n";
        return;
    }
    const Scene& scene = session.scene();
    for (std::size_t g = 0; g < scene.size(); ++g) {
        const Mask& m = level.masks[g];
        std::printf("%s: vertices %zu kept %zu (%.1f%% decimated), faces %zu kept %zu (%.1f%% decimated)\n",
                    scene.grids()[g].name.c_str(), m.n_vertices(), m.vertices_kept, percent(m.vertex_decimation()),
                    m.n_faces(), m.faces_kept, percent(m.decimation()));
    }
    if (level.automatic) {
        const pipeline::AutoReport& r = *level.automatic;
        const pipeline::AutoCandidate& won = r.candidates.at(r.chosen);
        std::size_t judged = 0;
        for (const pipeline::AutoCandidate& c : r.candidates) judged += c.eligible;
        char how[64], linear[32] = "";
        if (r.max_error) std::snprintf(how, sizeof how, "error at most %g", *r.max_error);
        else std::snprintf(how, sizeof how, "target %.1f%%", percent(*request.target));
        if (won.request.linear) std::snprintf(linear, sizeof linear, " + linear %g", *won.request.linear);
        std::printf("auto (%s): %s%s N=%d, judged error %.4g (%d x %d, %d views); %zu candidates judged in %.2f s\n",
                    how, won.request.strategy.c_str(), linear, won.buckets, won.judged_error, r.judge_size,
                    r.judge_size, r.judge_views, judged, r.seconds);
    }
    if (level.target)
        std::printf("target %.1f%%: reached %.1f%% with %s %d\n", percent(*request.target),
                    percent(level.target->reached),
                    (level.automatic ? level.automatic->candidates.at(level.automatic->chosen).request.label()
                                     : request.strategy)
                        .c_str(),
                    level.target->n);
    std::printf("decimation %.1f%% of faces, %.1f%% of vertices, in %.3f ms", percent(level.decimation()),
                percent(level.vertex_decimation()), level.seconds * 1e3);
    if (!request.is_local()) {
        std::printf("\n%zu boundaries:", level.boundaries.size());
        for (double b : level.boundaries) std::printf(" %.6g", b);
    }
    std::printf("\n");
}

}  // namespace

void add_decimate_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("decimate", "Decimate a scene by bucket boundaries (or the local baseline)");
    auto a = std::make_shared<DecimateArgs>();
    a->scene.add_to(*cmd);
    cmd->add_option("--strategy", a->buckets.strategy,
                    "uniform-range, uniform-histogram (N buckets), curvature, features (N boundaries), "
                    "tf (a boundary per transfer-function control point), user (--boundaries), local "
                    "(the paper's local-linearity baseline), auto (with --target: the paper strategy and linear "
                    "relaxation that err least on this field, judged by a small error metric; with --max-error: "
                    "the one that removes the most within that error); --linear relaxes "
                    "a bucket strategy")
        ->required()
        ->check(CLI::IsMember(std::vector<std::string>(pipeline::level_strategy_names().begin(),
                                                        pipeline::level_strategy_names().end())));
    a->buckets.add_to(*cmd);
    cmd->add_option("--tf", a->tf, "Transfer function file (polyvol or ParaView JSON) for --strategy tf");
    cmd->add_option("--field", a->field, "Vertex field (default: the transfer function's, else density)");
    cmd->add_flag("--tetrahedra", a->split_tets, "Split curvilinear blocks into 5 tetrahedra a hexahedron first");
    cmd->add_flag("--json", a->json, "Print one JSON object");
    cmd->add_option("--out", a->out, "Write the kept faces with the field as polydata (.vtk or .vtp)");
    cmd->add_option("--plot", a->plot, "Plot the raw and smoothed histogram with the boundaries (.png or .svg)");
    cmd->callback([a, cmd] { run(*a, *cmd); });
}

}  // namespace polyvol::cli
