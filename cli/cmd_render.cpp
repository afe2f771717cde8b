// SPDX-License-Identifier: MIT
// polyvol render: one image (or a turntable of frames) of a scene, colour through a transfer
// function or x-ray through a grey ramp, optionally decimated first; timings as JSON. The
// options become a pipeline::RenderRequest; the pipeline does the work.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "note_log.hpp"
#include "polyvol/mesh/atomic_file.hpp"
#include "level_options.hpp"
#include "option_checks.hpp"
#include "polyvol/pipeline.hpp"
#include "polyvol/pipeline/budget.hpp"
#include "polyvol/pipeline/report.hpp"
#include "progress.hpp"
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
    int pixel_lanes = 4;
    int frames = 1;
    double orbit = 360.0;
    bool tetrahedra = false;
    int threads = 0;
    std::string out;
    bool json = false;
    std::string budget;     ///< "30ms": the frame budget's level and resolution
    LevelOptions decimate;  ///< .strategy is --decimate; "" renders everything
};

glm::dvec3 vec3_of(const std::vector<double>& v, const char* what) {
    if (v.size() != 3) throw Error(std::string(what) + " needs three numbers x,y,z");
    return {v[0], v[1], v[2]};
}

std::optional<glm::dvec3> optional_vec3(const std::vector<double>& v, const char* what) {
    if (v.empty()) return std::nullopt;
    return vec3_of(v, what);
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

/// Options the rest of the command line would ignore, refused before any file is read.
void check_ignored_options(const RenderArgs& a, const CLI::App& cmd, bool xray, bool pfm) {
    refuse_if_given(cmd, "--bits", !xray, "sets the x-ray PNG's bit depth; colour images are 8-bit RGB");
    refuse_if_given(cmd, "--bits", xray && pfm, "sets a PNG's bit depth; a .pfm --out holds 32-bit floats");
    refuse_if_given(cmd, "--bits", a.out.empty(), "sets the bit depth of the --out image; without --out none is written");
    refuse_if_given(cmd, "--opacity-unit", xray, "scales a ParaView colour map's opacity; x-ray has no opacity");
    refuse_if_given(cmd, "--opacity-unit", !a.tf.empty() && !is_paraview_colour_map(a.tf),
                    "is for ParaView colour maps; " + a.tf +
                        " is polyvol JSON, which gives its own \"opacity_unit_length\" (edit that instead)");
    refuse_if_given(cmd, "--termination", xray, "stops a ray at an opacity; x-ray rays have none and go through");
    refuse_if_given(cmd, "--background", xray, "is the colour image's; an x-ray image has no background colour");
    refuse_if_given(cmd, "--priority", a.overlap != "priority", "goes with --overlap priority");
    refuse_if_given(cmd, "--orbit", a.frames == 1, "is the angle a turntable of --frames N (N > 1) covers");
    refuse_if_given(cmd, "--fov", !a.perspective, "is the perspective field of view; give --perspective");
    refuse_if_given(cmd, "--view", !a.eye.empty(), "orbits the scene's centre; --eye places the camera instead");
    refuse_if_given(cmd, "--zoom", !a.eye.empty() && a.perspective,
                    "with --eye in perspective does nothing: the eye's distance sets the view");
    for (double c : a.background)
        if (!(c >= 0.0 && c <= 1.0))
            throw Error("--background r,g,b: each in 0..1, got " + std::to_string(c));
}

/// An x-ray frame: a .pfm (any case) as 32-bit floats, else a PNG of `bits`.
void write_xray_file(const std::string& path, const XrayImage& image, double normalisation, int bits) {
    if (lower_extension(path) != ".pfm") return write_xray(path, image, normalisation, bits);
    std::vector<float> v(image.value.size());
    const double inv = normalisation > 0.0 ? 1.0 / normalisation : 1.0;
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>(image.value[i] * inv);
    write_pfm(path, image.width, image.height, 1, v);
}

void run(const RenderArgs& a, const CLI::App& cmd) {
    const auto t_start = std::chrono::steady_clock::now();
    const bool xray = !a.xray.empty();
    if (xray && a.xray.size() != 2) throw Error("--xray needs LO,HI in one word, e.g. --xray 0.2,2");
    if (xray && !(a.xray[1] > a.xray[0])) throw Error("--xray needs LO < HI");
    if (!xray && a.tf.empty()) throw Error("give --tf FILE (colour) or --xray LO,HI");
    if (xray && !a.tf.empty()) throw Error("--xray renders a grey ramp, --tf colour: give one, not both");
    if (a.frames < 1) throw Error("--frames must be at least 1");
    if (a.view.size() != 2) throw Error("--view needs AZIMUTH,ELEVATION in degrees");
    if (a.out.empty() && !a.json) throw Error("give --out image.png (or --json for timings only)");
    const auto [width, height] = naming_option("--size", [&] { return parse_image_size(a.size); });
    if (!std::isfinite(a.view[0]) || !std::isfinite(a.view[1])) throw Error("--view needs finite AZIMUTH,ELEVATION in degrees");
    if (!a.out.empty()) {
        // write_png / write_xray write what they are asked to whatever the name says.
        const std::string ext = lower_extension(a.out);
        if (ext != ".png" && !(xray && ext == ".pfm"))
            throw Error("--out " + a.out + ": the image is written as .png" + std::string(xray ? " or .pfm" : "") +
                        ", not '" + ext + "'");
        check_output_file(frame_path(a.out, 0, a.frames), "--out");
    }
    check_ignored_options(a, cmd, xray, lower_extension(a.out) == ".pfm");
    pipeline::LevelRequest level_request = a.decimate.request(cmd);
    std::optional<double> budget;
    if (!a.budget.empty()) {
        budget = naming_option("--budget", [&] { return pipeline::parse_duration_seconds(a.budget); });
        if (a.frames != 1) throw Error("--budget renders one frame: it cannot be given with --frames");
    }
    // auto with neither a target nor an error: the budget chooses its level.
    if (budget && level_request.is_auto() && !level_request.target && !level_request.max_error)
        level_request.frame_budget = budget;
    level_request.check("--decimate", !a.tf.empty());
    level_request.gamma = a.scene.gamma;
    const pipeline::ThreadLimit threads(a.threads);

    std::optional<TransferFunction> tf;
    if (!a.tf.empty()) {
        TransferFunctionReadOptions o;
        o.field = a.field;
        o.opacity_unit_length = a.opacity_unit;
        tf = read_transfer_function(a.tf, o);
    }
    const std::string field = pipeline::field_for(a.field, tf ? &*tf : nullptr);
    if (tf && !a.field.empty() && !tf->field().empty() && tf->field() != a.field)
        throw Error("--field " + a.field + " but the transfer function is for '" + tf->field() + "'");
    if (tf) tf->set_field(field);

    Scene scene = pipeline::load_grids(a.scene.request(a.tetrahedra));
    refuse_if_given(cmd, "--overlap", scene.size() < 2, "is the rule where grids overlap; the scene has one grid");
    const double load_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

    // Before the renderer's cache and buffers: a size or scene that cannot fit fails here.
    pipeline::check_render_memory(scene, width, height, xray && !a.out.empty() ? a.frames : 1,
                                  "rendering " + std::to_string(width) + " x " + std::to_string(height) +
                                      (xray && a.frames > 1 ? " x " + std::to_string(a.frames) + " frames" : ""));
    pipeline::SessionSetup setup;
    setup.field = field;
    setup.cell_data = a.cell_data == "constant" ? CellData::constant_per_cell : CellData::average_to_vertices;
    setup.walls = a.walls;
    pipeline::Session session(std::move(scene), setup);
    Renderer& built = session.renderer();  // walls and the field's values checked before the decimation's work
    if (setup.cell_data == CellData::constant_per_cell) {
        bool any_cell_field = false;
        for (std::size_t g = 0; g < session.scene().size(); ++g)
            any_cell_field |= built.field_association(g).starts_with("cell");
        if (!any_cell_field)
            throw Error("--cell-data constant is for cell fields; '" + field + "' is a vertex field in every grid");
    }

    pipeline::RenderRequest request;
    request.tf = tf ? &*tf : nullptr;
    if (xray) request.xray = XrayRamp{a.xray[0], a.xray[1]};
    request.camera.azimuth = a.view[0];
    request.camera.elevation = a.view[1];
    request.camera.zoom = a.zoom;
    request.camera.perspective = a.perspective;
    request.camera.fov = a.fov;
    request.camera.near = a.near;
    request.camera.eye = optional_vec3(a.eye, "--eye");
    request.camera.centre = optional_vec3(a.centre, "--centre");
    request.camera.up = optional_vec3(a.up, "--up");
    request.width = width;
    request.height = height;
    request.options.overlap = parse_overlap_rule(a.overlap);
    request.options.priority = a.priority;
    request.options.termination_opacity = a.termination;
    request.options.skip_empty = !a.no_skip_empty;
    request.options.pixel_lanes = a.pixel_lanes;
    if (!a.background.empty()) request.options.background = vec3_of(a.background, "--background");
    request.frames = a.frames;
    request.orbit = a.orbit;
    request.keep_xray = !a.out.empty();

    std::optional<pipeline::Level> level;
    pipeline::BudgetLadder ladder;
    std::optional<pipeline::AutoReport> auto_report;
    if (budget) {
        // auto's choice (a paper strategy, perhaps relaxed; none when the whole scene fits) is
        // the ladder's finest level.
        if (level_request.is_auto()) {
            auto_report.emplace();
            level_request = level_request.frame_budget
                                ? session.resolve_auto_within(level_request, request, &*auto_report)
                                : session.resolve_auto(level_request, &*auto_report);
        }
        ladder = pipeline::budget_ladder(session.decimation(), level_request,
                                         tf ? control_point_values(*tf) : std::vector<double>{});
    } else if (!level_request.strategy.empty()) {
        level = session.decimate(level_request, tf ? control_point_values(*tf) : std::vector<double>{}, true);
        session.show(*level);
    }

    const auto write_frame = [&](int f, const Image& image) {
        if (!a.out.empty()) write_png(frame_path(a.out, f, a.frames), image);
    };
    std::optional<pipeline::BudgetRender> budgeted;
    pipeline::RenderResult result;
    if (budget) {
        // Within a budget auto has probed this view already: its samples fit the model, and
        // each level's counts come from the frame's footprint.
        const bool probed = auto_report && auto_report->mode == "budget";
        budgeted = pipeline::render_within_budget(session, request, ladder.levels, *budget, write_frame,
                                                  probed ? std::span<const pipeline::CostSample>(auto_report->probes)
                                                         : std::span<const pipeline::CostSample>());
        result = budgeted->result;
        request.width = std::max(1, static_cast<int>(std::lround(width * budgeted->choice.scale)));
        request.height = std::max(1, static_cast<int>(std::lround(height * budgeted->choice.scale)));
    } else {
        Progress progress("rendering frame", static_cast<std::size_t>(a.frames));
        result = session.render(request, write_frame, [&](std::size_t done, std::size_t) { progress.step(done); });
    }
    for (std::size_t f = 0; f < result.xray.size(); ++f)
        write_xray_file(frame_path(a.out, static_cast<int>(f), a.frames), result.xray[f], result.xray_normalisation,
                        a.bits);

    if (a.json) {
        nlohmann::json j = pipeline::render_report(session, request, result, level ? &level_request : nullptr,
                                                   level ? &*level : nullptr, load_seconds);
        // The files written: one name, or each frame's (o_000.png, ...).
        if (!a.out.empty() && a.frames == 1) j["out"] = a.out;
        if (!a.out.empty() && a.frames > 1) {
            j["out"] = nlohmann::json::array();
            for (int f = 0; f < a.frames; ++f) j["out"].push_back(frame_path(a.out, f, a.frames));
        }
        if (a.threads > 0) j["threads"] = a.threads;
        if (a.pixel_lanes != 4) j["pixel_lanes"] = a.pixel_lanes;  // like --threads: said when chosen
        if (budgeted) j["budget"] = pipeline::budget_report(*budgeted, ladder.levels, *budget);
        if (auto_report) j["auto"] = pipeline::auto_json(*auto_report);
        j["notes"] = notes_json();
        std::cout << j.dump(2) << "\n";
        return;
    }
    const Scene& shown = session.scene();
    Renderer& renderer = session.renderer();
    for (std::size_t g = 0; g < shown.size(); ++g) {
        std::printf("%s: field %s (%s)", shown.grids()[g].name.c_str(), field.c_str(), renderer.field_association(g).c_str());
        if (const std::size_t n = renderer.nonfinite_values(g))
            std::printf(", %zu NaN or infinite values drawn as missing data (transparent)", n);
        std::printf("\n");
    }
    if (tf)
        for (const auto& n : tf->notes()) std::printf("transfer function: %s\n", n.c_str());
    if (level) std::printf("decimation %s: %.1f%% of faces removed\n", level_request.strategy.c_str(), 100.0 * level->decimation());
    if (auto_report && auto_report->mode == "budget") {
        const pipeline::AutoReport& r = *auto_report;
        if (r.none_chosen) {
            std::printf("auto within %.1f ms: the whole scene, predicted %.1f ms\n", 1e3 * *budget,
                        1e3 * r.full_predicted_seconds);
        } else {
            const pipeline::AutoCandidate& won = r.candidates.at(r.chosen);
            char judged[48] = "none fits: the fastest";
            if (r.fits) std::snprintf(judged, sizeof judged, "judged error %.4g", won.judged_error);
            // A paper strategy at its N, or the refinement's own boundaries (after its rounds).
            std::string what = won.request.label() + " N=" + std::to_string(won.buckets);
            const auto number = [](const char* f, double v) {
                char out[32];
                std::snprintf(out, sizeof out, f, v);
                return std::string(out);
            };
            if (won.refinement_round >= 0) {
                what = "refined boundaries (" + std::to_string(won.request.boundaries.size()) + ":";
                for (const double b : won.request.boundaries) what += " " + number("%.4g", b);
                what += ")";
                if (won.request.linear)
                    what += std::string(" + ") + (won.request.isolated ? "isolated " : "") + "linear " +
                            number("%g", *won.request.linear);
                what += ", round " + std::to_string(won.refinement_round);
            }
            char measured[48] = "";
            if (won.measured_seconds)
                std::snprintf(measured, sizeof measured, " (probed %.1f ms)", 1e3 * *won.measured_seconds);
            std::printf("auto within %.1f ms: %s (%.1f%% of faces removed), predicted %.1f ms%s, %s; %zu levels "
                        "predicted in %.2f s\n",
                        1e3 * *budget, what.c_str(), 100.0 * won.decimation, 1e3 * won.predicted_seconds, measured,
                        judged, r.candidates.size(), r.seconds);
        }
    }
    if (budgeted)
        std::printf("budget %.1f ms: level %zu of %zu (%.1f%% of faces removed) at %.0f%% resolution, predicted %.1f ms, "
                    "measured %.1f ms\n",
                    1e3 * *budget, budgeted->choice.level, ladder.levels.size(), 100.0 * budgeted->decimation,
                    100.0 * budgeted->choice.scale, 1e3 * budgeted->choice.predicted_seconds,
                    1e3 * result.frames.front().total_seconds);
    const FrameStats& st = result.frames.front();
    std::printf("%d x %d, %d frame%s: median %.2f ms a frame (setup %.2f ms)\n", request.width, request.height, a.frames,
                a.frames > 1 ? "s" : "", 1e3 * result.median_frame_seconds(), 1e3 * renderer.setup_seconds());
    std::printf("faces %zu: drawn %zu, culled empty %zu, inactive %zu, behind %zu, outside %zu, no pixel centre %zu\n",
                st.faces, st.faces_drawn, st.culled_empty, st.culled_inactive, st.culled_behind, st.culled_outside,
                st.culled_no_pixel);
    std::printf("fragments %zu, rays terminated %zu, tiles empty %zu of %zu\n", st.fragments, st.rays_terminated,
                st.tiles_empty, st.tiles);
    if (xray) std::printf("x-ray normalisation %.6g\n", result.xray_normalisation);
    if (!a.out.empty() && a.frames == 1) std::printf("wrote %s\n", a.out.c_str());
    if (!a.out.empty() && a.frames > 1)
        std::printf("wrote %s .. %s\n", frame_path(a.out, 0, a.frames).c_str(),
                    frame_path(a.out, a.frames - 1, a.frames).c_str());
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
    cmd->add_option("--pixel-lanes", a->pixel_lanes,
                    "Pixels the compositor walks at once: 4 (in AVX2 lanes, where the processor has them) or 1 "
                    "(the same image; for checking and timing)")
        ->check(CLI::IsMember({1, 4}));
    cmd->add_option("--frames", a->frames, "Render N frames of a turntable; reports the median frame time");
    cmd->add_option("--orbit", a->orbit, "Degrees of azimuth the turntable covers");
    cmd->add_flag("--tetrahedra", a->tetrahedra, "Split curvilinear blocks into 5 tetrahedra a hexahedron first");
    cmd->add_option("--threads", a->threads, "Threads (default: all cores)")->check(CLI::PositiveNumber);
    cmd->add_option("--out", a->out, "Image file (.png; x-ray also .pfm); frames get _000, _001, ...");
    cmd->add_flag("--json", a->json, "Print one JSON object with timings and statistics");
    cmd->add_option("--budget", a->budget,
                    "Frame time (e.g. 30ms): render the finest level (of --decimate's, then coarser ones) and "
                    "resolution predicted to fit, from probe frames; with --decimate auto and no --target or "
                    "--max-error, the level auto judges best among those predicted to fit");
    auto* d = cmd->add_option_group("Decimation", "Decimate before rendering (polyvol decimate's strategies)");
    d->add_option("--decimate", a->decimate.strategy,
                  "Strategy: uniform-range, uniform-histogram, curvature, features, tf, user, local (the "
                  "local-linearity baseline, with --tolerance) or auto (with --target or --max-error)")
        ->check(CLI::IsMember(std::vector<std::string>(pipeline::level_strategy_names().begin(),
                                                        pipeline::level_strategy_names().end())));
    a->decimate.add_to(*d);
    cmd->callback([a, cmd] { run(*a, *cmd); });
}

}  // namespace polyvol::cli
