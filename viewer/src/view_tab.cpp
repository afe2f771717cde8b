// SPDX-License-Identifier: MIT
// One tab: the protocol's messages, the settings they change, and the render thread.
#include "view_tab.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include "encode.hpp"
#include "polyvol/mesh/error.hpp"
#include "polyvol/pipeline/report.hpp"

namespace polyvol::viewer {

using nlohmann::json;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

/// A number of a message: finite, within [lo, hi], else an Error naming it.
double number(const json& body, const char* key, double fallback, double lo, double hi) {
    const auto it = body.find(key);
    if (it == body.end() || it->is_null()) return fallback;
    if (!it->is_number()) throw Error(std::string("'") + key + "' must be a number");
    const double v = it->get<double>();
    if (!std::isfinite(v) || v < lo || v > hi)
        throw Error(std::string("'") + key + "' must be a finite number in [" + std::to_string(lo) + ", " +
                    std::to_string(hi) + "]");
    return v;
}

bool boolean(const json& body, const char* key, bool fallback) {
    const auto it = body.find(key);
    if (it == body.end() || it->is_null()) return fallback;
    if (!it->is_boolean()) throw Error(std::string("'") + key + "' must be true or false");
    return it->get<bool>();
}

std::string text(const json& body, const char* key, const std::string& fallback) {
    const auto it = body.find(key);
    if (it == body.end() || it->is_null()) return fallback;
    if (!it->is_string()) throw Error(std::string("'") + key + "' must be a string");
    return it->get<std::string>();
}

std::string g17(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

std::string vec_arg(const glm::dvec3& v) { return g17(v.x) + "," + g17(v.y) + "," + g17(v.z); }

/// The default transfer function over a range: blue through white to red, transparent at
/// the low end and opaque towards the high end (opacity over a tenth of the scene's size).
std::string default_tf_json(const std::string& field, double lo, double hi) {
    if (!(hi > lo)) hi = lo + 1.0;
    const double w = hi - lo;
    json j;
    j["field"] = field;
    j["opacity_unit_length"] = 1.0;
    j["color"] = json::array({{{"value", lo}, {"rgb", {0.1, 0.25, 0.9}}},
                              {{"value", lo + 0.5 * w}, {"rgb", {0.9, 0.9, 0.9}}},
                              {{"value", hi}, {"rgb", {0.9, 0.15, 0.1}}}});
    j["opacity"] = json::array({{{"value", lo}, {"alpha", 0.0}},
                                {{"value", lo + 0.25 * w}, {"alpha", 0.05}},
                                {{"value", hi}, {"alpha", 0.6}}});
    return j.dump();
}

json tf_points_json(const TransferFunction& tf, double opacity_unit) {
    json color = json::array(), opacity = json::array();
    for (const ColorPoint& p : tf.color_points()) color.push_back({{"value", p.value}, {"rgb", {p.rgb.x, p.rgb.y, p.rgb.z}}});
    for (const OpacityPoint& p : tf.opacity_points())
        opacity.push_back({{"value", p.value}, {"alpha", 1.0 - std::exp(-p.extinction * opacity_unit)}});
    return {{"color", color}, {"opacity", opacity}};
}

const char* strategies[] = {"", "uniform-range", "uniform-histogram", "curvature", "features", "tf", "local", "auto"};

}  // namespace

pipeline::CameraRequest camera_of(const Bounds& bounds, const ViewRequest& v) {
    const Projection proj = v.perspective ? Projection::perspective : Projection::orthographic;
    const Camera c = orbit_camera(bounds, v.azimuth, v.elevation, v.zoom, v.width, v.height, proj, v.fov);
    const glm::dvec3 forward = glm::normalize(c.centre - c.eye);
    const glm::dvec3 right = glm::normalize(glm::cross(forward, c.up));
    const glm::dvec3 up = glm::cross(right, forward);
    // Pan in view heights: the orthographic height, or the perspective one at the centre.
    const double view_height = v.perspective ? 2.0 * glm::length(c.centre - c.eye) * std::tan(glm::radians(v.fov) / 2.0)
                                             : 0.5 * glm::length(bounds.max - bounds.min) * 2.0 / v.zoom;
    const glm::dvec3 offset = view_height * (v.pan_x * right + v.pan_y * up);
    pipeline::CameraRequest r;
    r.eye = c.eye + offset;
    r.centre = c.centre + offset;
    r.up = c.up;
    r.zoom = v.zoom;
    r.perspective = v.perspective;
    r.fov = v.fov;
    return r;
}

ViewTab::ViewTab(std::shared_ptr<SharedScene> shared, Send send) : shared_(std::move(shared)), send_(std::move(send)) {
    const ServeOptions& o = shared_->options;
    settings_.budget_seconds = o.budget_seconds;
    settings_.walls = o.walls;
    settings_.opacity_unit = o.opacity_unit;
    settings_.hidden.assign(shared_->scene->size(), 0);
    std::string tf_field;
    if (!o.tf_json.empty()) {
        TransferFunctionReadOptions ro;
        ro.field = o.field;
        ro.opacity_unit_length = o.opacity_unit;
        tf_field = parse_transfer_function(o.tf_json, "--tf", ro).field();
    }
    settings_.field = !o.field.empty() ? o.field : !tf_field.empty() ? tf_field : "density";
    const auto& fields = shared_->fields;
    if (std::find(fields.begin(), fields.end(), settings_.field) == fields.end()) {
        // The default field may be missing; a named one may not.
        if (o.field.empty() && tf_field.empty() && !fields.empty()) {
            settings_.field = fields.front();
        } else {
            std::string have;
            for (const std::string& f : fields) have += (have.empty() ? "" : ", ") + f;
            throw Error("no field '" + settings_.field + "' in every grid (they have: " + (have.empty() ? "none" : have) + ")");
        }
    }
    settings_.tf_json = o.tf_json;
}

ViewTab::~ViewTab() { stop(); }

void ViewTab::stop() {
    {
        std::lock_guard lk(mutex_);
        stopping_ = true;
    }
    wake_.notify_all();
    if (thread_.joinable()) thread_.join();
}

void ViewTab::send_json(const json& j) { send_(Outgoing{j.dump(), false, false}); }

void ViewTab::error_reply(const std::string& message, const std::string& request, std::optional<std::int64_t> id) {
    json j{{"type", "error"}, {"message", message}, {"request", request}};
    if (id) j["id"] = *id;
    send_json(j);
}

void ViewTab::start() {
    // The hello needs the session (histogram, level); the render thread builds it first.
    {
        std::lock_guard lk(mutex_);
        commands_.push_back({"hello", json::object()});
    }
    thread_ = std::thread([this] { run(); });
}

void ViewTab::on_message(std::string_view text) {
    if (text.size() > shared_->options.max_message_bytes) {
        error_reply("message of " + std::to_string(text.size()) + " bytes; the limit is " +
                        std::to_string(shared_->options.max_message_bytes),
                    "", std::nullopt);
        return;
    }
    json msg = json::parse(text, nullptr, false);
    if (msg.is_discarded()) {
        error_reply("not JSON", "", std::nullopt);
        return;
    }
    if (!msg.is_object() || !msg.contains("type") || !msg["type"].is_string()) {
        error_reply("a message is a JSON object with a string 'type'", "", std::nullopt);
        return;
    }
    const std::string type = msg["type"].get<std::string>();
    std::optional<std::int64_t> id;
    if (msg.contains("id")) {
        if (!msg["id"].is_number_integer()) {
            error_reply("'id' must be an integer", type, std::nullopt);
            return;
        }
        id = msg["id"].get<std::int64_t>();
    }
    try {
        if (type == "view") {
            if (!id) throw Error("a view needs an integer 'id', increasing");
            ViewRequest v;
            v.id = *id;
            v.azimuth = number(msg, "azimuth", 30.0, -1e6, 1e6);
            v.elevation = number(msg, "elevation", 20.0, -90.0, 90.0);
            v.zoom = number(msg, "zoom", 1.0, 1e-3, 1e4);
            v.perspective = boolean(msg, "perspective", false);
            v.fov = number(msg, "fov", 30.0, 1.0, 170.0);
            const int side = shared_->options.max_image_side;
            v.width = static_cast<int>(number(msg, "width", 500, 1, side));
            v.height = static_cast<int>(number(msg, "height", 500, 1, side));
            if (msg.contains("pan")) {
                const json& p = msg["pan"];
                if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number() ||
                    !std::isfinite(p[0].get<double>()) || !std::isfinite(p[1].get<double>()) ||
                    std::abs(p[0].get<double>()) > 1e3 || std::abs(p[1].get<double>()) > 1e3)
                    throw Error("'pan' must be [x, y], finite view heights within 1000");
                v.pan_x = p[0].get<double>();
                v.pan_y = p[1].get<double>();
            }
            v.moving = boolean(msg, "moving", false);
            v.received = std::chrono::steady_clock::now();
            std::optional<std::int64_t> dropped;
            {
                std::lock_guard lk(mutex_);
                if (v.id <= last_view_id_)
                    throw Error("out of order: view " + std::to_string(v.id) + " after view " + std::to_string(last_view_id_));
                last_view_id_ = v.id;
                if (pending_view_) dropped = pending_view_->id;  // the newest camera wins
                pending_view_ = v;
            }
            wake_.notify_all();
            if (dropped) send_json({{"type", "dropped"}, {"id", *dropped}});
            return;
        }
        if (type == "settings" || type == "screenshot" || type == "error_metric" || type == "state") {
            {
                std::lock_guard lk(mutex_);
                if (commands_.size() >= 64) throw Error("too many requests waiting; try again");
                commands_.push_back({type, std::move(msg)});
            }
            wake_.notify_all();
            return;
        }
        throw Error("unknown message type '" + type + "'");
    } catch (const Error& e) {
        error_reply(e.what(), type, id);
    }
}

void ViewTab::run() {
    const double still_after = shared_->options.still_after_seconds;
    while (true) {
        std::optional<Command> command;
        std::optional<ViewRequest> view;
        bool redraw_still = false;
        {
            std::unique_lock lk(mutex_);
            const auto ready = [&] { return stopping_ || !commands_.empty() || pending_view_.has_value(); };
            if (last_was_moving_ && still_after > 0.0) {
                if (!wake_.wait_for(lk, std::chrono::duration<double>(still_after), ready)) redraw_still = true;
            } else {
                wake_.wait(lk, ready);
            }
            if (stopping_) return;
            if (!commands_.empty()) {
                command = std::move(commands_.front());
                commands_.pop_front();
            } else if (pending_view_) {
                view = pending_view_;
                pending_view_.reset();
            }
        }
        try {
            if (command) {
                run_command(*command);
            } else if (view) {
                render_view(*view, !view->moving, "view");
                last_view_ = *view;
                last_was_moving_ = view->moving;
            } else if (redraw_still && last_view_) {
                last_was_moving_ = false;
                ViewRequest v = *last_view_;
                v.moving = false;
                v.received = std::chrono::steady_clock::now();
                render_view(v, true, "view");
            }
        } catch (const std::exception& e) {
            std::optional<std::int64_t> id;
            std::string what = command ? command->type : "view";
            if (command && command->body.contains("id") && command->body["id"].is_number_integer())
                id = command->body["id"].get<std::int64_t>();
            if (view) id = view->id;
            error_reply(e.what(), what, id);
        }
    }
}

void ViewTab::run_command(const Command& c) {
    std::optional<std::int64_t> id;
    if (c.body.contains("id")) id = c.body["id"].get<std::int64_t>();
    if (c.type == "hello") {
        rebuild_session();
        json grids = json::array();
        for (const Grid& g : shared_->scene->grids())
            grids.push_back({{"name", g.name},
                             {"kind", g.kind == GridKind::curvilinear ? "curvilinear" : "unstructured"},
                             {"vertices", g.n_vertices()},
                             {"faces", g.topology.n_faces()}});
        json presets = json::array();
        for (const glm::dvec3& d : hemisphere_view_directions())
            presets.push_back({{"azimuth", glm::degrees(std::atan2(d.x, d.z))},
                               {"elevation", glm::degrees(std::asin(std::clamp(d.y, -1.0, 1.0)))}});
        const Bounds b = shared_->scene->grid_bounds();
        json hello{{"type", "hello"},
                   {"grids", grids},
                   {"fields", shared_->fields},
                   {"bounds", {{"min", {b.min.x, b.min.y, b.min.z}}, {"max", {b.max.x, b.max.y, b.max.z}}}},
                   {"presets", presets},
                   {"strategies", json::array()},
                   {"limits",
                    {{"max_message_bytes", shared_->options.max_message_bytes},
                     {"max_image_side", shared_->options.max_image_side}}},
                   {"inputs", shared_->options.inputs},
                   {"state", state_json()}};
        for (const char* s : strategies) hello["strategies"].push_back(s);
        send_json(hello);
        return;
    }
    if (c.type == "settings") {
        apply_settings(c.body);
        json j = state_json();
        j["type"] = "state";
        if (id) j["id"] = *id;
        send_json(j);
        // Redraw the last view with the new settings unless a newer view is on its way.
        bool newer;
        {
            std::lock_guard lk(mutex_);
            newer = pending_view_.has_value();
        }
        if (last_view_ && !newer) {
            ViewRequest v = *last_view_;
            v.received = std::chrono::steady_clock::now();
            render_view(v, !v.moving, "view");
        }
        return;
    }
    if (c.type == "state") {
        json j = state_json();
        j["type"] = "state";
        if (id) j["id"] = *id;
        send_json(j);
        return;
    }
    if (c.type == "screenshot") {
        if (!last_view_) throw Error("no view yet: send a view first");
        ViewRequest v = *last_view_;
        const int side = shared_->options.max_image_side;
        v.width = static_cast<int>(number(c.body, "width", v.width, 1, side));
        v.height = static_cast<int>(number(c.body, "height", v.height, 1, side));
        v.moving = false;
        v.received = std::chrono::steady_clock::now();
        if (id) v.id = *id;
        render_view(v, true, "screenshot");
        return;
    }
    if (c.type == "error_metric") {
        measure_error(c.body);
        return;
    }
}

void ViewTab::rebuild_session() {
    pipeline::SessionSetup setup;
    setup.field = settings_.field;
    setup.walls = settings_.walls;
    auto session = std::make_unique<pipeline::Session>(shared_->scene, setup);
    session->renderer();  // field and walls checked now
    {
        std::lock_guard lk(shared_->decimate_mutex);
        session->decimation();
    }
    // The transfer function: the tab's, else a default over the field's range.
    const Histogram& h = session->decimation().histogram();
    if (settings_.tf_json.empty()) settings_.tf_json = default_tf_json(settings_.field, h.min, h.max);
    TransferFunctionReadOptions ro;
    ro.field = settings_.field;
    ro.opacity_unit_length = settings_.opacity_unit;
    TransferFunction tf = parse_transfer_function(settings_.tf_json, "transfer function", ro);
    if (!tf.field().empty() && tf.field() != settings_.field)
        throw Error("the transfer function is for '" + tf.field() + "', the view shows '" + settings_.field + "'");
    tf.set_field(settings_.field);
    session_ = std::move(session);
    tf_ = std::move(tf);
    hidden_masks_.clear();
    for (const Grid& g : shared_->scene->grids()) hidden_masks_.emplace_back(static_cast<std::size_t>(g.topology.n_faces()), 0);
    rebuild_ladder();
}

void ViewTab::rebuild_ladder() {
    settings_.level.check("strategy", true);
    std::lock_guard lk(shared_->decimate_mutex);
    // auto's choice (judged once per change of the settings) is the ladder's finest level.
    const pipeline::LevelRequest finest =
        settings_.level.is_auto() ? session_->resolve_auto(settings_.level) : settings_.level;
    ladder_ = pipeline::budget_ladder(session_->decimation(), finest, control_point_values(*tf_));
    budget_ = std::make_unique<pipeline::BudgetController>(pipeline::faces_kept(ladder_.levels));
}

void ViewTab::apply_settings(const json& body) {
    // Validate into a copy; the tab keeps its old settings when anything is refused.
    Settings s = settings_;
    bool new_session = false, new_ladder = false;
    const std::string field = text(body, "field", s.field);
    if (field != s.field) {
        if (std::find(shared_->fields.begin(), shared_->fields.end(), field) == shared_->fields.end())
            throw Error("no field '" + field + "' in every grid");
        s.field = field;
        new_session = true;
        if (!body.contains("tf")) s.tf_json.clear();  // the old one is for the old field
    }
    s.xray = boolean(body, "xray", s.xray);
    if (body.contains("xray_range")) {
        const json& r = body["xray_range"];
        if (r.is_null()) s.xray_range.reset();
        else if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number() ||
                 !(r[1].get<double>() > r[0].get<double>()) || !std::isfinite(r[0].get<double>()) ||
                 !std::isfinite(r[1].get<double>()))
            throw Error("'xray_range' must be [lo, hi], finite, lo < hi");
        else s.xray_range = std::array<double, 2>{r[0].get<double>(), r[1].get<double>()};
    }
    if (body.contains("overlap")) s.overlap = parse_overlap_rule(text(body, "overlap", "average"));
    if (body.contains("walls")) {
        const json& w = body["walls"];
        if (!w.is_array() || w.size() > 64) throw Error("'walls' must be a list of wall specs such as \"k=1\"");
        std::vector<std::string> walls;
        for (const json& x : w) {
            if (!x.is_string() || x.get<std::string>().size() > 64) throw Error("'walls' must be a list of wall specs such as \"k=1\"");
            walls.push_back(x.get<std::string>());
        }
        (void)pipeline::wall_flags(*shared_->scene, walls);  // refused here, before anything changes
        if (walls != s.walls) new_session = true;
        s.walls = std::move(walls);
    }
    if (body.contains("hidden")) {
        const json& h = body["hidden"];
        if (!h.is_array()) throw Error("'hidden' must be a list of grid indices");
        s.hidden.assign(shared_->scene->size(), 0);
        for (const json& g : h) {
            if (!g.is_number_integer() || g.get<std::int64_t>() < 0 ||
                g.get<std::int64_t>() >= static_cast<std::int64_t>(shared_->scene->size()))
                throw Error("'hidden': no grid " + g.dump() + " (the scene has " + std::to_string(shared_->scene->size()) + ")");
            s.hidden[g.get<std::size_t>()] = 1;
        }
    }
    s.opacity_unit = number(body, "opacity_unit", s.opacity_unit, 1e-12, 1e12);
    if (body.contains("tf")) {
        const json& t = body["tf"];
        // Content only: a polyvol or ParaView JSON document (object or array), or its text.
        std::string tf_text = t.is_string() ? t.get<std::string>() : t.dump();
        TransferFunctionReadOptions ro;
        ro.field = s.field;
        ro.opacity_unit_length = s.opacity_unit;
        const TransferFunction parsed = parse_transfer_function(tf_text, "transfer function", ro);
        if (!parsed.field().empty() && parsed.field() != s.field)
            throw Error("the transfer function is for '" + parsed.field() + "', the view shows '" + s.field + "'");
        s.tf_json = std::move(tf_text);
        new_ladder = true;  // the tf strategy follows its control points
    } else if (body.contains("opacity_unit")) {
        new_ladder = true;
    }
    if (body.contains("decimation")) {
        const json& d = body["decimation"];
        if (!d.is_object()) throw Error("'decimation' must be an object");
        pipeline::LevelRequest r;
        r.strategy = text(d, "strategy", "");
        if (std::find(std::begin(strategies), std::end(strategies), r.strategy) == std::end(strategies))
            throw Error("unknown strategy '" + r.strategy + "'");
        if (d.contains("buckets") && !d["buckets"].is_null()) r.buckets = static_cast<int>(number(d, "buckets", 4, 1, 255));
        if (d.contains("target") && !d["target"].is_null()) r.target = number(d, "target", 0.5, 0.0, 1.0);
        if (d.contains("linear") && !d["linear"].is_null()) r.linear = number(d, "linear", 0.005, 0.0, 1.0);
        if (d.contains("tolerance") && !d["tolerance"].is_null()) r.tolerance = number(d, "tolerance", 0.01, 0.0, 1.0);
        if (d.contains("keep")) {
            const json& k = d["keep"];
            if (!k.is_array() || k.size() > 16) throw Error("'keep' must be a list of boxes {min: [x,y,z], max: [x,y,z]}");
            for (const json& box : k) {
                const auto vec = [&](const char* key) {
                    if (!box.is_object() || !box.contains(key) || !box[key].is_array() || box[key].size() != 3)
                        throw Error("'keep' must be a list of boxes {min: [x,y,z], max: [x,y,z]}");
                    glm::dvec3 v;
                    for (int i = 0; i < 3; ++i) {
                        if (!box[key][i].is_number() || !std::isfinite(box[key][i].get<double>()))
                            throw Error("'keep': box corners must be finite numbers");
                        v[i] = box[key][i].get<double>();
                    }
                    return v;
                };
                const glm::dvec3 lo = vec("min"), hi = vec("max");
                r.keep.push_back(ImportanceRegion::box(glm::min(lo, hi), glm::max(lo, hi)));
            }
        }
        r.check("strategy", true);
        s.level = std::move(r);
        new_ladder = true;
    }
    if (body.contains("budget_ms")) s.budget_seconds = 1e-3 * number(body, "budget_ms", 50.0, 1.0, 60000.0);
    s.budget = boolean(body, "budget", s.budget);
    if (body.contains("background")) {
        const json& b = body["background"];
        if (!b.is_array() || b.size() != 3) throw Error("'background' must be [r, g, b] in 0..1");
        for (int i = 0; i < 3; ++i) {
            if (!b[i].is_number() || !(b[i].get<double>() >= 0.0 && b[i].get<double>() <= 1.0))
                throw Error("'background' must be [r, g, b] in 0..1");
            s.background[i] = b[i].get<double>();
        }
    }
    const Settings old = settings_;
    settings_ = std::move(s);
    ++settings_version_;
    try {
        if (new_session) {
            rebuild_session();
        } else if (new_ladder) {
            TransferFunctionReadOptions ro;
            ro.field = settings_.field;
            ro.opacity_unit_length = settings_.opacity_unit;
            TransferFunction tf = parse_transfer_function(settings_.tf_json, "transfer function", ro);
            tf.set_field(settings_.field);
            tf_ = std::move(tf);
            rebuild_ladder();
        }
    } catch (...) {
        settings_ = old;
        rebuild_session();
        throw;
    }
}

void ViewTab::show(std::size_t level) {
    Renderer& r = session_->renderer();
    const pipeline::Level& l = ladder_.levels.at(level);
    for (std::size_t g = 0; g < l.masks.size(); ++g)
        r.set_face_active(g, settings_.hidden[g] ? std::span<const std::uint8_t>(hidden_masks_[g])
                                                 : std::span<const std::uint8_t>(l.masks[g].face_active));
}

json ViewTab::render_args(const ViewRequest& view, std::size_t level, int width, int height) const {
    // The `polyvol render` options that draw the same frame (inputs first, then these).
    for (std::uint8_t h : settings_.hidden)
        if (h) return nullptr;  // hiding a grid has no command-line form
    const pipeline::CameraRequest cam = camera_of(shared_->scene->grid_bounds(), view);
    json a = json::array();
    if (settings_.xray) {
        const Histogram& h = session_->decimation().histogram();
        const auto range = settings_.xray_range.value_or(std::array<double, 2>{h.min, h.max});
        a.push_back("--xray");
        a.push_back(g17(range[0]) + "," + g17(range[1]));
        a.push_back("--field");
        a.push_back(settings_.field);
    } else {
        a.push_back("--tf");
        a.push_back("TF.json");  // the state's tf_json, saved
        if (settings_.tf_json.find("RGBPoints") != std::string::npos) {  // ParaView's: no unit of its own
            a.push_back("--opacity-unit");
            a.push_back(g17(settings_.opacity_unit));
        }
        a.push_back("--field");
        a.push_back(settings_.field);
        a.push_back("--background");
        a.push_back(vec_arg(settings_.background));
    }
    for (const std::string& w : settings_.walls) {
        a.push_back("--wall");
        a.push_back(w);
    }
    a.push_back("--eye");
    a.push_back(vec_arg(*cam.eye));
    a.push_back("--centre");
    a.push_back(vec_arg(*cam.centre));
    a.push_back("--up");
    a.push_back(vec_arg(*cam.up));
    if (!cam.perspective) {  // with an eye, zoom frames an orthographic view only
        a.push_back("--zoom");
        a.push_back(g17(cam.zoom));
    }
    if (cam.perspective) {
        a.push_back("--perspective");
        a.push_back("--fov");
        a.push_back(g17(cam.fov));
    }
    a.push_back("--size");
    a.push_back(std::to_string(width) + "x" + std::to_string(height));
    if (shared_->scene->size() > 1) {
        a.push_back("--overlap");
        a.push_back(pipeline::overlap_rule_name(settings_.overlap));
    }
    const pipeline::LevelRequest& r = ladder_.requests.at(level);
    if (!r.strategy.empty()) {
        a.push_back("--decimate");
        a.push_back(r.strategy);
        if (r.buckets) {
            a.push_back("--buckets");
            a.push_back(std::to_string(*r.buckets));
        }
        if (r.target) {
            a.push_back("--target");
            a.push_back(g17(*r.target));
        }
        if (r.linear) {
            a.push_back("--linear");
            a.push_back(g17(*r.linear));
        }
        if (r.tolerance) {
            a.push_back("--tolerance");
            a.push_back(g17(*r.tolerance));
        }
    }
    for (const ImportanceRegion& k : r.keep) {
        a.push_back("--keep");
        a.push_back("box:" + vec_arg(k.min) + "," + vec_arg(k.max));
    }
    return a;
}

void ViewTab::render_view(const ViewRequest& view, bool still, const char* purpose) {
    const double waited = seconds_since(view.received);
    // Choose: the finest level at full size when still (or without a budget); else the
    // budget's choice from the frames measured so far.
    pipeline::BudgetChoice choice;
    if (!still && settings_.budget) choice = budget_->choose(settings_.budget_seconds);
    const int width = std::max(1, static_cast<int>(std::lround(view.width * choice.scale)));
    const int height = std::max(1, static_cast<int>(std::lround(view.height * choice.scale)));
    const auto t_show = std::chrono::steady_clock::now();
    show(choice.level);
    const double show_seconds = seconds_since(t_show);
    const auto t_render = std::chrono::steady_clock::now();

    pipeline::RenderRequest req;
    req.camera = camera_of(shared_->scene->grid_bounds(), view);
    req.width = width;
    req.height = height;
    req.options.overlap = settings_.overlap;
    req.options.background = settings_.background;
    req.keep_xray = true;
    if (settings_.xray) {
        const Histogram& h = session_->decimation().histogram();
        const auto range = settings_.xray_range.value_or(std::array<double, 2>{h.min, h.max});
        req.xray = XrayRamp{range[0], range[1]};
    } else {
        req.tf = &*tf_;
    }
    std::vector<std::uint8_t> pixels;
    int channels = 3;
    const pipeline::RenderResult result = session_->render(req, [&](int, const Image& im) { pixels = to_rgb8(im); });
    if (settings_.xray) {
        pixels = to_grey8(result.xray.front(), result.xray_normalisation);
        channels = 1;
    }
    const double render_call_seconds = seconds_since(t_render);
    const FrameStats& st = result.frames.front();
    budget_->record(choice.level, choice.scale, st);

    const auto t_encode = std::chrono::steady_clock::now();
    const bool png = still;
    std::string image = png ? encode_png_bytes(width, height, channels, pixels) : encode_jpeg(width, height, channels, pixels, 85);
    const double encode_seconds = seconds_since(t_encode);

    const pipeline::Level& level = ladder_.levels[choice.level];
    json header{{"type", "frame"},
                {"purpose", purpose},
                {"settings", settings_version_},
                {"id", view.id},
                {"format", png ? "png" : "jpeg"},
                {"still", still},
                {"width", width},
                {"height", height},
                {"view_width", view.width},
                {"view_height", view.height},
                {"scale", choice.scale},
                {"level", choice.level},
                {"levels", ladder_.levels.size()},
                {"decimation", level.decimation()},
                {"faces", st.faces},
                {"faces_drawn", st.faces_drawn},
                {"fragments", st.fragments},
                {"frame_ms", 1e3 * st.total_seconds},
                {"predicted_ms", 1e3 * choice.predicted_seconds},
                {"budget_ms", 1e3 * settings_.budget_seconds},
                {"queued_ms", 1e3 * waited},
                {"encode_ms", 1e3 * encode_seconds},
                {"show_ms", 1e3 * show_seconds},
                {"render_call_ms", 1e3 * render_call_seconds},
                {"xray_normalisation", settings_.xray ? result.xray_normalisation : 1.0},
                {"render_args", render_args(view, choice.level, width, height)}};
    const pipeline::CameraRequest cam = req.camera;
    header["camera"] = {{"eye", {cam.eye->x, cam.eye->y, cam.eye->z}},
                        {"centre", {cam.centre->x, cam.centre->y, cam.centre->z}},
                        {"up", {cam.up->x, cam.up->y, cam.up->z}},
                        {"zoom", cam.zoom},
                        {"perspective", cam.perspective},
                        {"fov", cam.fov}};
    const std::string h = header.dump();
    Outgoing out;
    out.binary = true;
    out.frame = std::strcmp(purpose, "view") == 0;
    out.data.resize(4);
    const auto n = static_cast<std::uint32_t>(h.size());
    for (int i = 0; i < 4; ++i) out.data[static_cast<std::size_t>(i)] = static_cast<char>((n >> (8 * i)) & 0xff);
    out.data += h;
    out.data += image;
    send_(std::move(out));
}

void ViewTab::measure_error(const json& body) {
    pipeline::MetricRequest m;
    m.views = static_cast<int>(number(body, "views", 16, 1, 16));
    m.size = static_cast<int>(number(body, "size", 200, 8, 1000));
    m.render.overlap = settings_.overlap;
    std::optional<std::int64_t> id;
    if (body.contains("id")) id = body["id"].get<std::int64_t>();
    const auto progress = [&](const char* phase, int done, int total) {
        json p{{"type", "progress"}, {"what", "error_metric"}, {"phase", phase}, {"done", done}, {"total", total}};
        if (id) p["id"] = *id;
        send_json(p);
    };
    const auto t0 = std::chrono::steady_clock::now();
    progress("reference and level images", 0, 2 * m.views);
    const XrayError e = session_->error(ladder_.levels[0], m);
    progress("reference and level images", 2 * m.views, 2 * m.views);
    json views = json::array();
    const pipeline::MetricRamps& ramps = session_->metric_ramps();
    for (const ViewError& v : e.views)
        views.push_back({{"direction", {v.direction.x, v.direction.y, v.direction.z}},
                         {"ramp", ramps.names.at(v.ramp)},
                         {"error", v.pair.error()}, {"ssim", v.pair.ssim}});
    json j{{"type", "metric"},
           {"error", e.error},
           {"max_view_error", e.max_view_error},
           {"decimation", ladder_.levels[0].decimation()},
           {"views", m.views},
           {"size", m.size},
           {"per_view", views},
           {"seconds", seconds_since(t0)}};
    if (id) j["id"] = *id;
    send_json(j);
}

json ViewTab::histogram_json() const {
    const Histogram& h = session_->decimation().histogram();
    return {{"min", h.min}, {"max", h.max}, {"counts", h.raw}};
}

json ViewTab::state_json() const {
    json keep = json::array();
    for (const ImportanceRegion& k : settings_.level.keep)
        keep.push_back({{"min", {k.min.x, k.min.y, k.min.z}}, {"max", {k.max.x, k.max.y, k.max.z}}});
    const pipeline::LevelRequest& r = settings_.level;
    json decimation{{"strategy", r.strategy},
                    {"buckets", r.buckets ? json(*r.buckets) : json(nullptr)},
                    {"target", r.target ? json(*r.target) : json(nullptr)},
                    {"linear", r.linear ? json(*r.linear) : json(nullptr)},
                    {"tolerance", r.tolerance ? json(*r.tolerance) : json(nullptr)},
                    {"keep", keep}};
    json ladder = json::array();
    for (const pipeline::Level& l : ladder_.levels) ladder.push_back({{"decimation", l.decimation()}, {"faces_kept", l.faces_kept()}});
    json hidden = json::array();
    for (std::size_t g = 0; g < settings_.hidden.size(); ++g)
        if (settings_.hidden[g]) hidden.push_back(g);
    const pipeline::Level& finest = ladder_.levels.front();
    json level{{"decimation", finest.decimation()}, {"faces", finest.faces()}, {"faces_kept", finest.faces_kept()},
               {"boundaries", finest.boundaries}, {"n", finest.n ? json(*finest.n) : json(nullptr)}};
    return {{"version", settings_version_},
            {"field", settings_.field},
            {"xray", settings_.xray},
            {"xray_range", settings_.xray_range ? json(*settings_.xray_range) : json(nullptr)},
            {"overlap", pipeline::overlap_rule_name(settings_.overlap)},
            {"walls", settings_.walls},
            {"hidden", hidden},
            {"tf", tf_points_json(*tf_, settings_.opacity_unit)},
            {"tf_json", settings_.tf_json},
            {"opacity_unit", settings_.opacity_unit},
            {"decimation", decimation},
            {"level", level},
            {"ladder", ladder},
            {"budget_ms", 1e3 * settings_.budget_seconds},
            {"budget", settings_.budget},
            {"background", {settings_.background.x, settings_.background.y, settings_.background.z}},
            {"histogram", histogram_json()}};
}

}  // namespace polyvol::viewer
