// SPDX-License-Identifier: MIT
// polyvol decimate: bucket boundaries by a strategy, the decimation rule per grid, and what
// it kept (text or JSON), optionally the kept faces as polydata and a histogram plot.
#include <chrono>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "bucket_choice.hpp"
#include "scene_decimation.hpp"
#include "commands.hpp"
#include "histogram_plot.hpp"
#include "polyvol/convert/polydata.hpp"
#include "polyvol/decimate.hpp"
#include "polyvol/render/transfer_function.hpp"
#include "scene_options.hpp"

namespace polyvol::cli {

namespace {

struct DecimateArgs {
    SceneOptions scene;
    BucketChoice buckets;  ///< .strategy is --strategy
    std::string tf;
    std::string field;
    bool split_tets = false;
    bool json = false;
    std::string out;
    std::string plot;
};

/// Option combinations, checked before any file is read.
void check_args(const DecimateArgs& a) {
    a.buckets.check("--strategy", !a.tf.empty());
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
}

/// The kept faces of every grid as one polygon set over all grids' points, with the field.
void write_kept_faces(const std::string& path, const SceneDecimation& prepared, const std::vector<Mask>& masks,
                      const std::string& field) {
    std::vector<glm::dvec3> points;
    std::vector<double> values;
    RaggedArray polygons;
    std::vector<Index> row;
    for (std::size_t g = 0; g < prepared.scene().size(); ++g) {
        const Grid& grid = prepared.scene().grids()[g];
        const Index base = static_cast<Index>(points.size());
        points.insert(points.end(), grid.positions.begin(), grid.positions.end());
        values.insert(values.end(), prepared.values(g).begin(), prepared.values(g).end());
        for (Index f = 0; f < grid.topology.n_faces(); ++f) {
            if (!masks[g].face_active[f]) continue;
            row.clear();
            for (Index v : grid.topology.face_vertices(FaceHandle(f))) row.push_back(base + v);
            polygons.push_back(row);
        }
    }
    const PointScalars scalars[1] = {{field, values}};
    write_polydata(path, points, polygons, scalars);
}

double percent(double fraction) { return 100.0 * fraction; }

void run(const DecimateArgs& a) {
    const bool local = a.buckets.strategy == "local";
    check_args(a);
    const std::vector<ImportanceRegion> regions = a.buckets.regions();

    std::optional<TransferFunction> tf;
    if (!a.tf.empty()) tf = read_transfer_function(a.tf);
    const std::string field = !a.field.empty() ? a.field : tf && !tf->field().empty() ? tf->field() : "density";

    Scene scene = a.scene.load_grids(a.split_tets);
    const SceneDecimation prepared(scene, field, a.buckets.uses_local_fits(), regions);
    const Histogram& hist = prepared.histogram();
    const SceneDecimationResult result =
        prepared.run(a.buckets, tf ? control_point_values(*tf) : std::vector<double>{});
    const std::vector<double>& boundaries = result.boundaries;
    const std::vector<Mask>& masks = result.masks;
    const std::optional<int>& n_used = result.n;
    const std::optional<TargetResult>& target = result.target;
    const double search_seconds = result.search_seconds;
    const double seconds = result.seconds;
    const double seconds_cold = result.seconds_first_run;

    if (!a.out.empty()) write_kept_faces(a.out, prepared, masks, field);
    if (!a.plot.empty()) {
        // With a transfer function, its opacity (extinction normalised to its largest) too.
        std::vector<std::pair<double, double>> curve;
        if (tf) {
            double top = 0.0;
            for (const auto& p : tf->opacity_points()) top = std::max(top, p.extinction);
            for (const auto& p : tf->opacity_points()) curve.emplace_back(p.value, top > 0 ? p.extinction / top : 0.0);
        }
        write_histogram_plot(a.plot, hist, boundaries, field + ", " + a.buckets.strategy, curve);
    }

    std::size_t nv = 0, nv_kept = 0;
    for (const auto& m : masks) nv += m.n_vertices(), nv_kept += m.vertices_kept;
    const double dec = decimation(masks);
    const double vdec = nv ? 1.0 - double(nv_kept) / double(nv) : 0.0;
    if (a.json) {
        using nlohmann::json;
        json gj = json::array();
        for (std::size_t g = 0; g < scene.size(); ++g)
            gj.push_back({{"name", scene.grids()[g].name},
                          {"vertices", masks[g].n_vertices()},
                          {"vertices_kept", masks[g].vertices_kept},
                          {"faces", masks[g].n_faces()},
                          {"faces_kept", masks[g].faces_kept},
                          {"decimation", masks[g].decimation()}});
        json j = {{"strategy", a.buckets.strategy},
                  {"field", field},
                  {"decimation", dec},
                  {"vertex_decimation", vdec},
                  {"seconds", seconds},
                  {"seconds_first_run", seconds_cold},
                  {"boundaries", boundaries},
                  {"range", {hist.min, hist.max}},
                  {"grids", gj}};
        if (n_used) j["buckets"] = *n_used;
        if (a.buckets.strategy == "local") j["tolerance"] = a.buckets.tolerance;
        if (a.buckets.linear_given) j["linear"] = a.buckets.linear;
        if (target)
            j["target"] = {{"wanted", a.buckets.target}, {"reached", target->reached}, {"buckets", target->n},
                           {"evaluations", target->evaluations}, {"seconds", search_seconds}};
        std::cout << j.dump(2) << "\n";
        return;
    }
    for (std::size_t g = 0; g < scene.size(); ++g) {
        const Mask& m = masks[g];
        std::printf("%s: vertices %zu kept %zu (%.1f%% decimated), faces %zu kept %zu (%.1f%% decimated)\n",
                    scene.grids()[g].name.c_str(), m.n_vertices(), m.vertices_kept, percent(m.vertex_decimation()),
                    m.n_faces(), m.faces_kept, percent(m.decimation()));
    }
    if (target)
        std::printf("target %.1f%%: reached %.1f%% with %s %d\n", percent(a.buckets.target), percent(target->reached),
                    a.buckets.strategy.c_str(), target->n);
    std::printf("decimation %.1f%% of faces, %.1f%% of vertices, in %.3f ms", percent(dec), percent(vdec),
                seconds * 1e3);
    if (!local) {
        std::printf("\n%zu boundaries:", boundaries.size());
        for (double b : boundaries) std::printf(" %.6g", b);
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
                    "(the paper's local-linearity baseline); --linear relaxes a bucket strategy")
        ->required()
        ->check(CLI::IsMember({"uniform-range", "uniform-histogram", "curvature", "features", "tf", "user", "local"}));
    a->buckets.add_to(*cmd);
    cmd->add_option("--tf", a->tf, "Transfer function file (polyvol or ParaView JSON) for --strategy tf");
    cmd->add_option("--field", a->field, "Vertex field (default: the transfer function's, else density)");
    cmd->add_flag("--tetrahedra", a->split_tets, "Split curvilinear blocks into 5 tetrahedra a hexahedron first");
    cmd->add_flag("--json", a->json, "Print one JSON object");
    cmd->add_option("--out", a->out, "Write the kept faces with the field as polydata (.vtk or .vtp)");
    cmd->add_option("--plot", a->plot, "Plot the raw and smoothed histogram with the boundaries (.png or .svg)");
    cmd->callback([a, cmd] {
        a->buckets.note_given(*cmd);
        run(*a);
    });
}

}  // namespace polyvol::cli
