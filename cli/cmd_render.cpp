// SPDX-License-Identifier: MIT
// polyvol render: one image (or a turntable of frames) of a scene, colour through a transfer
// function or x-ray through a grey ramp, optionally decimated first; timings as JSON.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include "bucket_choice.hpp"
#include "scene_decimation.hpp"
#include "commands.hpp"
#include "progress.hpp"
#include "polyvol/decimate.hpp"
#include "polyvol/render.hpp"
#include "polyvol/render/memory_estimate.hpp"
#include "scene_options.hpp"

namespace polyvol::cli {

namespace {

struct RenderArgs {
    SceneOptions scene;
    std::string tf;
    std::string field;
    double opacity_unit = 1.0;
    std::string cell_data = "average";
    std::vector<double> xray;
    int bits = 8;
    std::vector<double> view{30.0, 20.0};
    double zoom = 1.0;
    bool perspective = false;
    double fov = 30.0;
    double near = 0.0;
    std::vector<double> eye, centre, up;
    std::string size = "500x500";
    std::vector<double> background;
    std::string overlap = "average";
    std::vector<int> priority;
    std::vector<std::string> walls;
    double termination = 0.998;
    bool no_skip_empty = false;
    int frames = 1;
    double orbit = 360.0;
    bool tetrahedra = false;
    int threads = 0;
    std::string out;
    bool json = false;
    BucketChoice decimate;  ///< .strategy is --decimate; "" renders everything
};

glm::dvec3 vec3_of(const std::vector<double>& v, const char* what) {
    if (v.size() != 3) throw Error(std::string(what) + " needs three numbers x,y,z");
    return {v[0], v[1], v[2]};
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// "frame.png" -> "frame_007.png" for frame 7 of several.
std::string frame_path(const std::string& out, int frame, int frames) {
    if (frames <= 1) return out;
    const auto dot = out.find_last_of('.');
    char num[16];
    std::snprintf(num, sizeof num, "_%03d", frame);
    if (dot == std::string::npos || out.find('/', dot) != std::string::npos) return out + num;
    return out.substr(0, dot) + num + out.substr(dot);
}

/// Walls: "k=1" for every curvilinear grid, or "N:k=1" for grid N (from 1).
std::vector<std::vector<std::uint8_t>> wall_flags(const Scene& scene, const std::vector<std::string>& specs) {
    std::vector<std::vector<std::uint8_t>> walls(scene.size());
    for (const auto& spec : specs) {
        std::string face = spec;
        std::optional<std::size_t> only;
        if (const auto colon = spec.find(':'); colon != std::string::npos) {
            try {
                only = std::stoul(spec.substr(0, colon)) - 1;
            } catch (...) {
                throw Error("--wall '" + spec + "': the grid number before ':' is not a number");
            }
            if (*only >= scene.size()) throw Error("--wall '" + spec + "': the scene has " + std::to_string(scene.size()) + " grids");
            face = spec.substr(colon + 1);
        }
        for (std::size_t g = 0; g < scene.size(); ++g) {
            if (only && *only != g) continue;
            const Grid& grid = scene.grids()[g];
            if (grid.kind != GridKind::curvilinear) {
                if (only) throw Error("--wall '" + spec + "': grid '" + grid.name + "' is not a curvilinear block");
                continue;
            }
            auto f = block_wall_faces(grid, face);
            if (walls[g].empty()) walls[g].assign(f.size(), 0);
            for (std::size_t i = 0; i < f.size(); ++i) walls[g][i] |= f[i];
        }
    }
    return walls;
}

void run(const RenderArgs& a) {
    const auto t_start = std::chrono::steady_clock::now();
    const bool xray = !a.xray.empty();
    if (xray && a.xray.size() != 2) throw Error("--xray needs LO,HI");
    if (xray && !(a.xray[1] > a.xray[0])) throw Error("--xray needs LO < HI");
    if (!xray && a.tf.empty()) throw Error("give --tf FILE (colour) or --xray LO,HI");
    if (a.frames < 1) throw Error("--frames must be at least 1");
    if (a.view.size() != 2) throw Error("--view needs AZIMUTH,ELEVATION in degrees");
    if (a.out.empty() && !a.json) throw Error("give --out image.png (or --json for timings only)");
    const auto [width, height] = naming_option("--size", [&] { return parse_image_size(a.size); });
    if (!std::isfinite(a.view[0]) || !std::isfinite(a.view[1])) throw Error("--view needs finite AZIMUTH,ELEVATION in degrees");
    if (!a.out.empty()) {
        // write_png / write_xray write what they are asked to whatever the name says.
        const std::string ext = std::filesystem::path(a.out).extension().string();
        if (ext != ".png" && !(xray && ext == ".pfm"))
            throw Error("--out " + a.out + ": the image is written as .png" + std::string(xray ? " or .pfm" : "") +
                        ", not '" + ext + "'");
    }
    a.decimate.check("--decimate", !a.tf.empty());
    std::optional<tbb::global_control> threads;
    if (a.threads > 0) threads.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(a.threads));

    std::optional<TransferFunction> tf;
    if (!a.tf.empty()) {
        TransferFunctionReadOptions o;
        o.field = a.field;
        o.opacity_unit_length = a.opacity_unit;
        tf = read_transfer_function(a.tf, o);
    }
    const std::string field = !a.field.empty() ? a.field : tf && !tf->field().empty() ? tf->field() : "density";
    if (tf && !a.field.empty() && !tf->field().empty() && tf->field() != a.field)
        throw Error("--field " + a.field + " but the transfer function is for '" + tf->field() + "'");
    if (tf) tf->set_field(field);

    Scene scene = a.scene.load_grids(a.tetrahedra);
    const double load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

    // Before the renderer's cache and buffers: a size or scene that cannot fit fails here.
    check_memory(estimate_render_bytes(scene, width, height, xray && !a.out.empty() ? a.frames : 1),
                 "rendering " + std::to_string(width) + " x " + std::to_string(height) +
                     (xray && a.frames > 1 ? " x " + std::to_string(a.frames) + " frames" : ""));
    RenderSetup setup;
    setup.field = field;
    setup.cell_data = a.cell_data == "constant" ? CellData::constant_per_cell : CellData::average_to_vertices;
    setup.walls = naming_option("--wall", [&] { return wall_flags(scene, a.walls); });
    Renderer renderer(scene, setup);

    std::optional<SceneDecimationResult> dec;
    if (!a.decimate.strategy.empty()) {
        const SceneDecimation prepared(scene, field, a.decimate.uses_local_fits(), a.decimate.regions());
        dec = prepared.run(a.decimate, tf ? control_point_values(*tf) : std::vector<double>{});
        for (std::size_t g = 0; g < scene.size(); ++g) renderer.set_face_active(g, dec->masks[g].face_active);
    }

    RenderOptions opt;
    opt.overlap = parse_overlap_rule(a.overlap);
    opt.priority = a.priority;
    opt.termination_opacity = a.termination;
    opt.skip_empty = !a.no_skip_empty;
    if (!a.background.empty()) opt.background = vec3_of(a.background, "--background");

    const Bounds bounds = scene.grid_bounds();
    const Projection proj = a.perspective ? Projection::perspective : Projection::orthographic;
    auto camera_for = [&](int frame) {
        const double az = a.view[0] + (a.frames > 1 ? a.orbit * frame / a.frames : 0.0);
        Camera c = orbit_camera(bounds, az, a.view[1], a.zoom, width, height, proj, a.fov);
        if (!a.eye.empty() || !a.centre.empty() || !a.up.empty()) {
            if (a.eye.empty()) throw Error("--centre and --up need --eye");
            c.eye = vec3_of(a.eye, "--eye");
            if (!a.centre.empty()) c.centre = vec3_of(a.centre, "--centre");
            c.up = a.up.empty() ? glm::dvec3(0, 1, 0) : vec3_of(a.up, "--up");
            if (proj == Projection::orthographic) c.ortho_height = 2.0 * 0.5 * glm::length(bounds.max - bounds.min) / a.zoom;
        }
        c.near_distance = a.near;
        return c;
    };

    std::vector<double> frame_seconds;
    std::vector<FrameStats> stats;
    std::vector<XrayImage> xrays;
    Image image;
    Progress progress("rendering frame", static_cast<std::size_t>(a.frames));
    for (int f = 0; f < a.frames; ++f) {
        progress.step(static_cast<std::size_t>(f) + 1);
        const Camera cam = camera_for(f);
        FrameStats st;
        if (xray) {
            XrayImage x;
            st = renderer.render_xray(cam, XrayRamp{a.xray[0], a.xray[1]}, opt, x);
            if (!a.out.empty()) xrays.push_back(std::move(x));
        } else {
            st = renderer.render(cam, *tf, opt, image);
            if (!a.out.empty()) write_png(frame_path(a.out, f, a.frames), image);
        }
        frame_seconds.push_back(st.total_seconds);
        stats.push_back(st);
    }
    // X-ray frames share one normalisation: the largest value of the set.
    double norm = 1.0;
    if (xray && !xrays.empty()) {
        norm = xray_normalisation(xrays);
        for (std::size_t f = 0; f < xrays.size(); ++f) write_xray(frame_path(a.out, static_cast<int>(f), a.frames), xrays[f], norm, a.bits);
    }
    const FrameStats& st = stats.front();
    std::size_t fragments = 0;
    for (const auto& s : stats) fragments += s.fragments;

    if (a.json) {
        using nlohmann::json;
        json assoc = json::array();
        for (std::size_t g = 0; g < scene.size(); ++g)
            assoc.push_back({{"grid", scene.grids()[g].name},
                             {"field", field},
                             {"association", renderer.field_association(g)},
                             {"nonfinite_values", renderer.nonfinite_values(g)}});
        json j = {{"width", width},
                  {"height", height},
                  {"mode", xray ? "xray" : "colour"},
                  {"projection", a.perspective ? "perspective" : "orthographic"},
                  {"field", field},
                  {"fields", assoc},
                  {"grids", scene.size()},
                  {"faces", st.faces},
                  {"load_seconds", load_seconds},
                  {"setup_seconds", renderer.setup_seconds()},
                  {"frame_seconds", median(frame_seconds)},
                  {"frame_seconds_all", frame_seconds},
                  {"frames", a.frames},
                  {"orbit_degrees", a.frames > 1 ? a.orbit : 0.0},
                  {"faces_drawn", st.faces_drawn},
                  {"faces_culled",
                   {{"empty", st.culled_empty},
                    {"inactive", st.culled_inactive},
                    {"behind", st.culled_behind},
                    {"outside", st.culled_outside},
                    {"no_pixel_centre", st.culled_no_pixel}}},
                  {"faces_clipped", st.faces_clipped},
                  {"cap_triangles", st.cap_triangles},
                  {"triangles_drawn", st.triangles_drawn},
                  {"fragments", st.fragments},
                  {"fragments_all_frames", fragments},
                  {"tiles", st.tiles},
                  {"tiles_empty", st.tiles_empty},
                  {"rays_terminated", st.rays_terminated},
                  {"segments", st.segments},
                  {"segments_transparent", st.segments_transparent},
                  {"phase_seconds", {{"project_cull", st.project_seconds}, {"bin", st.bin_seconds}, {"tiles", st.tile_seconds}}},
                  {"overlap", a.overlap},
                  {"decimation", nullptr}};
        if (tf && !tf->notes().empty()) j["transfer_function_notes"] = tf->notes();
        if (xray) j["xray"] = {{"lo", a.xray[0]}, {"hi", a.xray[1]}, {"normalisation", norm}};
        if (!a.out.empty()) j["out"] = a.out;
        if (dec) {
            json grids = json::array();
            for (std::size_t g = 0; g < scene.size(); ++g)
                grids.push_back({{"name", scene.grids()[g].name}, {"faces", dec->masks[g].n_faces()},
                                 {"faces_kept", dec->masks[g].faces_kept}, {"decimation", dec->masks[g].decimation()}});
            j["decimation"] = {{"strategy", a.decimate.strategy},
                               {"fraction", decimation(dec->masks)},
                               {"boundaries", dec->boundaries},
                               {"seconds", dec->seconds},
                               {"seconds_first_run", dec->seconds_first_run},
                               {"grids", grids}};
            if (dec->n) j["decimation"]["buckets"] = *dec->n;
        }
        std::cout << j.dump(2) << "\n";
        return;
    }
    for (std::size_t g = 0; g < scene.size(); ++g) {
        std::printf("%s: field %s (%s)", scene.grids()[g].name.c_str(), field.c_str(), renderer.field_association(g).c_str());
        if (const std::size_t n = renderer.nonfinite_values(g))
            std::printf(", %zu NaN or infinite values drawn as missing data (transparent)", n);
        std::printf("\n");
    }
    if (tf)
        for (const auto& n : tf->notes()) std::printf("transfer function: %s\n", n.c_str());
    if (dec) std::printf("decimation %s: %.1f%% of faces removed\n", a.decimate.strategy.c_str(), 100.0 * decimation(dec->masks));
    std::printf("%d x %d, %d frame%s: median %.2f ms a frame (setup %.2f ms)\n", width, height, a.frames,
                a.frames > 1 ? "s" : "", 1e3 * median(frame_seconds), 1e3 * renderer.setup_seconds());
    std::printf("faces %zu: drawn %zu, culled empty %zu, inactive %zu, behind %zu, outside %zu, no pixel centre %zu\n",
                st.faces, st.faces_drawn, st.culled_empty, st.culled_inactive, st.culled_behind, st.culled_outside,
                st.culled_no_pixel);
    std::printf("fragments %zu, rays terminated %zu, tiles empty %zu of %zu\n", st.fragments, st.rays_terminated,
                st.tiles_empty, st.tiles);
    if (xray) std::printf("x-ray normalisation %.6g\n", norm);
    if (!a.out.empty()) std::printf("wrote %s\n", a.frames > 1 ? frame_path(a.out, 0, a.frames).c_str() : a.out.c_str());
}

}  // namespace

void add_render_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("render", "Render a scene: colour through a transfer function, or x-ray");
    auto a = std::make_shared<RenderArgs>();
    a->scene.add_to(*cmd);
    cmd->add_option("--tf", a->tf, "Transfer function: polyvol JSON or ParaView colour map JSON");
    cmd->add_option("--field", a->field, "Field to render (default: the transfer function's, else density)");
    cmd->add_option("--opacity-unit", a->opacity_unit, "Grid units over which a ParaView opacity is reached")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--cell-data", a->cell_data, "Cell fields: average to vertices, or constant per cell")
        ->check(CLI::IsMember({"average", "constant"}));
    cmd->add_option("--xray", a->xray, "X-ray mode: linear grey ramp over LO,HI, no absorption")->delimiter(',');
    cmd->add_option("--bits", a->bits, "X-ray PNG bit depth (8 or 16); a .pfm --out writes floats")
        ->check(CLI::IsMember({8, 16}));
    cmd->add_option("--view", a->view, "AZIMUTH,ELEVATION in degrees around the scene's centre (y up)")
        ->delimiter(',');
    cmd->add_option("--zoom", a->zoom, "1 fits the bounding sphere; 2 shows half as much")->check(CLI::PositiveNumber);
    cmd->add_flag("--perspective", a->perspective, "Perspective projection (default orthographic)");
    cmd->add_option("--fov", a->fov, "Perspective vertical field of view, degrees")->check(CLI::Range(1.0, 170.0));
    cmd->add_option("--near", a->near,
                    "Near plane, grid units in front of the eye: rays start there and faces crossing it are clipped "
                    "(default: 1e-3 of the eye-centre distance in perspective, the eye plane in orthographic)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--eye", a->eye, "Camera position x,y,z (replaces --view)")->delimiter(',');
    cmd->add_option("--centre", a->centre, "Point looked at x,y,z (default: the scene's centre)")->delimiter(',');
    cmd->add_option("--up", a->up, "Up direction x,y,z (default 0,1,0)")->delimiter(',');
    cmd->add_option("--size", a->size, "Image size WxH");
    cmd->add_option("--background", a->background, "Background r,g,b in 0..1")->delimiter(',');
    cmd->add_option("--overlap", a->overlap, "Where grids overlap: average the field, sum the media, or priority")
        ->check(CLI::IsMember({"average", "sum", "priority"}));
    cmd->add_option("--priority", a->priority, "Per grid priorities for --overlap priority (highest wins)")->delimiter(',');
    cmd->add_option("--wall", a->walls, "Opaque block face, e.g. k=1 or kmax (all blocks) or 2:j=1 (grid 2); repeatable");
    cmd->add_option("--termination", a->termination, "Stop a ray at this opacity (>= 1: never)")->check(CLI::Range(0.0, 2.0));
    cmd->add_flag("--no-skip-empty", a->no_skip_empty,
                  "Draw the faces between cells of zero extinction too (same image, slower; for checking)");
    cmd->add_option("--frames", a->frames, "Render N frames of a turntable; reports the median frame time");
    cmd->add_option("--orbit", a->orbit, "Degrees of azimuth the turntable covers");
    cmd->add_flag("--tetrahedra", a->tetrahedra, "Split curvilinear blocks into 5 tetrahedra a hexahedron first");
    cmd->add_option("--threads", a->threads, "Threads (default: all cores)")->check(CLI::PositiveNumber);
    cmd->add_option("--out", a->out, "Image file (.png; x-ray also .pfm); frames get _000, _001, ...");
    cmd->add_flag("--json", a->json, "Print one JSON object with timings and statistics");
    auto* d = cmd->add_option_group("Decimation", "Decimate before rendering (polyvol decimate's strategies)");
    d->add_option("--decimate", a->decimate.strategy, "Strategy: uniform-range, uniform-histogram, curvature, features, tf, user")
        ->check(CLI::IsMember({"uniform-range", "uniform-histogram", "curvature", "features", "tf", "user"}));
    a->decimate.add_to(*d);
    cmd->callback([a, cmd] {
        a->decimate.note_given(*cmd);
        run(*a);
    });
}

}  // namespace polyvol::cli
