// SPDX-License-Identifier: MIT
#include "polyvol/pipeline/report.hpp"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>

#include "polyvol/mesh/cell_volume.hpp"
#include "polyvol/mesh/memory.hpp"

namespace polyvol::pipeline {

using nlohmann::json;

std::string overlap_rule_name(OverlapRule rule) {
    switch (rule) {
        case OverlapRule::average: return "average";
        case OverlapRule::sum: return "sum";
        case OverlapRule::priority: return "priority";
    }
    return "average";
}

namespace {

json describe(const Grid& g) {
    const Topology& t = g.topology;
    json cells = json::object();
    const auto counts = t.cell_type_counts();
    for (int c = 0; c < n_cell_types; ++c)
        if (counts[c]) cells[std::string(cell_type_name(static_cast<CellType>(c)))] = counts[c];
    json fields = json::object();
    // Cell fields render averaged to vertices unless `render --cell-data constant` asks
    // otherwise (render/README.md): say so where users look first.
    auto add_fields = [&](const PropertySet& set, const char* association) {
        for (const auto& [name, array] : set.all()) {
            std::optional<ValueRange> r;
            std::string type;
            std::size_t nonfinite = 0;
            if (auto* s = std::get_if<std::vector<double>>(&array)) {
                r = value_range(*s), type = "scalar";
                for (double v : *s) nonfinite += !std::isfinite(v);
            } else if (auto* v = std::get_if<std::vector<glm::dvec3>>(&array)) {
                r = magnitude_range(*v), type = "vector";
                for (const glm::dvec3& x : *v) nonfinite += !(std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z));
            } else if (auto* tu = std::get_if<TupleArray>(&array)) {
                // Tensors and other shapes: kept and written back whole; the range is over
                // every component. A field by one component only (NAME_0, ...: scalar_field).
                r = value_range(tu->values), type = "tuple";
                for (double c : tu->values) nonfinite += !std::isfinite(c);
            } else if (auto* l = std::get_if<std::vector<std::int32_t>>(&array)) {
                // Integer labels (iblank, Gmsh tags, Medit refs, global ids): listed with their
                // range, not fields to render or decimate by.
                type = "integer";
                if (!l->empty()) {
                    const auto [lo, hi] = std::minmax_element(l->begin(), l->end());
                    r = ValueRange{double(*lo), double(*hi)};
                }
            }
            json f = {{"type", type}, {"association", association}, {"nonfinite", nonfinite}};
            if (auto* tu = std::get_if<TupleArray>(&array)) f["components"] = tu->n_components;
            if (std::string_view(association) == "cell") f["rendered"] = "averaged to vertices (render --cell-data constant: per cell)";
            if (r) f["min"] = r->min, f["max"] = r->max;
            else f["min"] = nullptr, f["max"] = nullptr;
            // A name on both vertices and cells keeps both, the cell one suffixed.
            fields[fields.contains(name) ? name + " (cell)" : name] = f;
        }
    };
    add_fields(g.vertex_properties, "vertex");
    add_fields(g.cell_properties, "cell");
    const CellVolumeCheck volumes = check_cell_volumes(g);
    const Bounds b = g.bounds();
    json j = {{"name", g.name},
              {"kind", g.kind == GridKind::curvilinear ? "curvilinear" : "unstructured"},
              {"vertices", t.n_vertices()},
              {"faces", t.n_faces()},
              {"boundary_faces", t.n_boundary_faces()},
              {"cells", cells},
              {"fields", fields},
              {"bounds", {{"min", {b.min.x, b.min.y, b.min.z}}, {"max", {b.max.x, b.max.y, b.max.z}}}},
              {"cell_volumes",
               {{"positive", volumes.positive}, {"flat", volumes.flat}, {"inverted", volumes.inverted}, {"total", volumes.total}}},
              {"bytes", g.bytes()}};
    if (g.kind == GridKind::curvilinear) j["dims"] = g.dims;
    if (!g.attributes.empty()) j["attributes"] = g.attributes;
    if (!g.dataset_arrays.empty()) {
        json arrays = json::array();
        for (const DatasetArray& a : g.dataset_arrays)
            arrays.push_back({{"name", a.name},
                              {"type", a.is_string ? "string" : a.integer ? "integer" : "real"},
                              {"components", a.n_components},
                              {"tuples", a.n_tuples()}});
        j["dataset_arrays"] = arrays;
    }
    if (!g.read_counts.empty()) j["read_counts"] = g.read_counts;
    return j;
}

json describe(const Surface& s) {
    Bounds b;
    if (!s.positions.empty()) b.min = b.max = s.positions[0];
    for (const auto& p : s.positions) b.min = glm::min(b.min, p), b.max = glm::max(b.max, p);
    json j = {{"name", s.name},
              {"points", s.positions.size()},
              {"triangles", s.triangles.size()},
              {"area", s.area()},
              {"bounds", {{"min", {b.min.x, b.min.y, b.min.z}}, {"max", {b.max.x, b.max.y, b.max.z}}}}};
    if (!s.read_counts.empty()) j["read_counts"] = s.read_counts;
    return j;
}

}  // namespace

json info_report(Scene& scene) {
    json grids = json::array();
    for (Grid& g : scene.grids()) {
        // Counted in "bytes": unstructured decimation needs them (whole blocks could do without).
        g.topology.build_vertex_neighbours();
        grids.push_back(describe(g));
    }
    json surfaces = json::array();
    for (const Surface& s : scene.surfaces()) surfaces.push_back(describe(s));
    return {{"grids", grids}, {"surfaces", surfaces}};
}

json psnr_json(double psnr) { return std::isfinite(psnr) ? json(psnr) : json(nullptr); }

json colour_error_json(const ColourError& e, const std::string& tf_file) {
    return {{"error", e.error},
            {"max_view_error", e.max_view_error},
            {"views", e.view_errors},
            {"tf", tf_file},
            {"reference_seconds", e.reference_seconds},
            {"decimated_seconds", e.render_seconds}};
}

json auto_json(const AutoReport& r) {
    json candidates = json::array();
    for (const AutoCandidate& c : r.candidates) {
        json cj = {{"strategy", c.request.strategy},
                   {"linear", c.request.linear ? json(*c.request.linear) : json(nullptr)},
                   {"searched_for", c.searched_for},
                   {"buckets", c.buckets},
                   {"decimation", c.decimation},
                   {"eligible", c.eligible}};
        if (c.refinement_round >= 0) {  // the boundary refinement's: its own boundaries
            cj["boundaries"] = c.request.boundaries;
            cj["isolated"] = c.request.isolated;
            cj["refinement_round"] = c.refinement_round;
        }
        if (c.eligible) {
            cj["judged_error"] = c.judged_error;  // a lower bound when not judged whole
            cj["judged_whole"] = c.judged_whole;
        }
        if (r.mode == "budget") {
            cj["faces_drawn"] = c.faces_drawn;
            cj["fragments"] = c.fragments;
            cj["predicted_seconds"] = c.predicted_seconds;
            if (c.measured_seconds) cj["measured_seconds"] = *c.measured_seconds;
            cj["fits"] = c.fits;
        }
        candidates.push_back(cj);
    }
    json j = {{"mode", r.mode},
              {"max_error", r.max_error ? json(*r.max_error) : json(nullptr)},
              {"targets", r.targets},
              {"window", r.window},
              {"judge", {{"size", r.judge_size}, {"views", r.judge_views}, {"kept_view_bytes", r.kept_view_bytes}}},
              {"seconds", r.seconds},
              {"search_seconds", r.search_seconds},
              {"judge_seconds", r.judge_seconds},
              {"candidates", candidates}};
    if (r.none_chosen) {  // within a budget the whole scene fits
        j["chosen"] = "none";
        j["linear"] = nullptr;
    } else {
        const AutoCandidate& won = r.candidates.at(r.chosen);
        j["chosen"] = won.request.label();
        j["linear"] = won.request.linear ? json(*won.request.linear) : json(nullptr);
        j["chosen_buckets"] = won.buckets;
        j["chosen_judged_error"] = won.judged_error;
        j["isolated"] = won.request.isolated;
        if (won.refinement_round >= 0) j["chosen_boundaries"] = won.request.boundaries;
    }
    if (r.mode == "budget") {
        j["budget_seconds"] = *r.frame_budget;
        j["cost"] = {{"seconds_per_face", r.cost[0]}, {"seconds_per_fragment", r.cost[1]}, {"seconds_per_frame", r.cost[2]}};
        j["probe_frames"] = r.probe_frames;
        j["full_predicted_seconds"] = r.full_predicted_seconds;
        j["fits"] = r.fits;
        j["refinement_rounds"] = r.refinement_rounds;
        j["refinement_capped"] = r.refinement_capped;
        j["prediction_scale"] = r.prediction_scale;
    }
    return j;
}

namespace {
/// What every report says of how a level was reached: its N, tolerance, relaxation, target
/// search and the automatic strategy's choice.
void add_level_origin(json& j, const LevelRequest& request, const Level& level) {
    if (level.n) j["buckets"] = *level.n;
    if (request.is_local()) j["tolerance"] = request.local_tolerance();
    if (request.linear) j["linear"] = *request.linear;
    if (request.isolated) j["isolated"] = true;
    if (level.automatic) j["auto"] = auto_json(*level.automatic);
}
}  // namespace

json level_summary(const Scene& scene, const LevelRequest& request, const Level& level) {
    json grids = json::array();
    for (std::size_t g = 0; g < scene.size(); ++g)
        grids.push_back({{"name", scene.grids()[g].name}, {"faces", level.masks[g].n_faces()},
                         {"faces_kept", level.masks[g].faces_kept}, {"decimation", level.masks[g].decimation()}});
    json j = {{"strategy", request.strategy},
              {"fraction", level.decimation()},
              {"boundaries", level.boundaries},
              {"seconds", level.seconds},
              {"seconds_first_run", level.seconds_first_run},
              {"grids", grids}};
    add_level_origin(j, request, level);
    return j;
}

json render_report(Session& session, const RenderRequest& request, const RenderResult& result,
                   const LevelRequest* level_request, const Level* level, double load_seconds) {
    const Scene& scene = session.scene();
    Renderer& renderer = session.renderer();
    const std::string& field = session.field();
    json assoc = json::array();
    for (std::size_t g = 0; g < scene.size(); ++g)
        assoc.push_back({{"grid", scene.grids()[g].name},
                         {"field", field},
                         {"association", renderer.field_association(g)},
                         {"nonfinite_values", renderer.nonfinite_values(g)}});
    const FrameStats& st = result.frames.front();
    const bool xray = request.xray.has_value();
    json j = {{"width", request.width},
              {"height", request.height},
              {"mode", xray ? "xray" : "colour"},
              {"projection", request.camera.perspective ? "perspective" : "orthographic"},
              {"field", field},
              {"fields", assoc},
              {"grids", scene.size()},
              {"faces", st.faces},
              {"load_seconds", load_seconds},
              {"setup_seconds", renderer.setup_seconds()},
              {"frame_seconds", result.median_frame_seconds()},
              {"frame_seconds_all", result.frame_seconds()},
              {"frames", request.frames},
              {"orbit_degrees", request.frames > 1 ? request.orbit : 0.0},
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
              {"fragments_all_frames", result.fragments_all_frames()},
              {"fragments_per_pixel",
               {{"mean", double(st.fragments) / (double(request.width) * double(request.height))},
                {"max", st.max_pixel_fragments}}},
              {"setups_stored", st.setups_stored},
              {"peak_memory_bytes", peak_resident_bytes()},
              {"tiles", st.tiles},
              {"tiles_empty", st.tiles_empty},
              {"rays_terminated", st.rays_terminated},
              {"segments", st.segments},
              {"segments_transparent", st.segments_transparent},
              {"phase_seconds", {{"project_cull", st.project_seconds}, {"bin", st.bin_seconds}, {"tiles", st.tile_seconds}}},
              {"overlap", overlap_rule_name(request.options.overlap)},
              {"decimation", nullptr}};
    if (request.tf && !request.tf->notes().empty()) j["transfer_function_notes"] = request.tf->notes();
    if (xray) j["xray"] = {{"lo", request.xray->lo}, {"hi", request.xray->hi}, {"normalisation", result.xray_normalisation}};
    if (level && level_request) j["decimation"] = level_summary(scene, *level_request, *level);
    return j;
}

json decimate_report(Session& session, const LevelRequest& request, const Level& level) {
    const Scene& scene = session.scene();
    const Histogram& hist = session.decimation().histogram();
    json gj = json::array();
    for (std::size_t g = 0; g < scene.size(); ++g)
        gj.push_back({{"name", scene.grids()[g].name},
                      {"vertices", level.masks[g].n_vertices()},
                      {"vertices_kept", level.masks[g].vertices_kept},
                      {"faces", level.masks[g].n_faces()},
                      {"faces_kept", level.masks[g].faces_kept},
                      {"decimation", level.masks[g].decimation()}});
    json j = {{"strategy", request.strategy},
              {"field", session.field()},
              {"decimation", level.decimation()},
              {"vertex_decimation", level.vertex_decimation()},
              {"seconds", level.seconds},
              {"seconds_first_run", level.seconds_first_run},
              {"boundaries", level.boundaries},
              {"range", {hist.min, hist.max}},
              {"grids", gj}};
    add_level_origin(j, request, level);
    if (level.target)
        j["target"] = {{"wanted", *request.target},       {"reached", level.target->reached},
                       {"buckets", level.target->n},      {"evaluations", level.target->evaluations},
                       {"seconds", level.search_seconds}};
    return j;
}

namespace {
json ramps_json(const XrayErrorOptions& o) {
    json rj = json::array();
    for (std::size_t r = 0; r < o.ramps.size(); ++r)
        rj.push_back({{"name", o.ramp_names[r]}, {"lo", o.ramps[r].lo}, {"hi", o.ramps[r].hi}});
    return rj;
}
json free_stream_json(const MetricRamps& ramps) {
    return ramps.free_stream ? json(*ramps.free_stream) : json(nullptr);
}
}  // namespace

json error_report(Session& session, const LevelRequest& request, const Level& level, const MetricRequest& metric,
                  const XrayError& err, double seconds) {
    const XrayErrorMetric& m = session.metric();
    const MetricRamps& ramps = session.metric_ramps();
    const XrayErrorOptions& o = m.options();
    json views = json::array();
    for (std::size_t i = 0; i < err.views.size(); ++i) {
        const ViewError& v = err.views[i];
        views.push_back({{"direction", {v.direction.x, v.direction.y, v.direction.z}},
                         {"ramp", o.ramp_names[v.ramp]},
                         {"error", v.pair.error()},
                         {"mse", v.pair.mse},
                         {"psnr", psnr_json(v.pair.psnr())},
                         {"ssim", v.pair.ssim},
                         {"normalisation", m.normalisation()[i]},
                         {"observed_pixels", v.pair.observed}});
    }
    json j = {{"error", err.error},
              {"max_view_error", err.max_view_error},
              {"decimation", level.decimation()},
              {"faces", level.faces()},
              {"faces_kept", level.faces_kept()},
              {"strategy", request.strategy},
              {"field", session.field()},
              {"boundaries", level.boundaries},
              {"free_stream", free_stream_json(ramps)},
              {"free_stream_source", ramps.free_stream_source},
              {"ramps", ramps_json(o)},
              {"size", metric.size},
              {"image_pairs", err.views.size()},
              {"views", views},
              {"decimation_seconds", level.seconds},
              {"reference_seconds", m.reference_seconds()},
              {"decimated_seconds", err.render_seconds},
              {"compare_seconds", err.compare_seconds},
              {"seconds", seconds}};
    add_level_origin(j, request, level);
    return j;
}

json sweep_report(Session& session, const SweepTiming& timing, const MetricRequest& metric,
                  std::span<const SweepRow> rows) {
    json jr = json::array();
    for (const SweepRow& r : rows)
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
                      {"colour_error", r.colour_error},
                      {"mean_ssim", r.mean_ssim},
                      {"min_psnr", psnr_json(r.min_psnr)},
                      {"xray_seconds", r.xray_seconds}});
    const XrayErrorMetric& m = session.metric();
    return json{{"field", session.field()},
                {"free_stream", free_stream_json(session.metric_ramps())},
                {"ramps", ramps_json(m.options())},
                {"views", m.directions().size()},
                {"size", metric.size},
                {"render_size", {timing.width, timing.height}},
                {"frames", timing.frames},
                {"skip_empty", timing.skip_empty},
                {"rows", jr}};
}

nlohmann::json budget_report(const BudgetRender& render, std::span<const Level> ladder, double budget_seconds) {
    nlohmann::json levels = nlohmann::json::array();
    for (const Level& l : ladder) levels.push_back({{"decimation", l.decimation()}, {"faces_kept", l.faces_kept()}});
    nlohmann::json probes = nlohmann::json::array();
    for (const BudgetProbe& p : render.probes)
        probes.push_back({{"level", p.level}, {"scale", p.scale}, {"seconds", p.seconds}});
    const auto& c = render.coefficients;
    return {{"budget_seconds", budget_seconds},
            {"ladder", levels},
            {"probes", probes},
            {"level", render.choice.level},
            {"decimation", render.decimation},
            {"scale", render.choice.scale},
            {"fits", render.choice.fits},
            {"predicted_seconds", render.choice.predicted_seconds},
            {"measured_seconds", render.result.frames.empty() ? 0.0 : render.result.frames.front().total_seconds},
            {"cost_model_seconds", {{"per_face", c[0]}, {"per_fragment", c[1]}, {"per_frame", c[2]}}}};
}

}  // namespace polyvol::pipeline
