// SPDX-License-Identifier: MIT
// A session: one scene and field, its prepared decimation, its renderer and its metric,
// each built on first use and kept.
#include "polyvol/pipeline.hpp"

namespace polyvol::pipeline {

Session::Session(Scene scene, SessionSetup setup)
    : scene_(std::make_shared<Scene>(std::move(scene))), setup_(std::move(setup)) {}

Session::Session(std::shared_ptr<Scene> scene, SessionSetup setup) : scene_(std::move(scene)), setup_(std::move(setup)) {
    if (!scene_) throw Error("a session needs a scene");
}

Session::~Session() = default;

PreparedDecimation& Session::decimation() {
    if (!decimation_) decimation_ = std::make_unique<PreparedDecimation>(*scene_, setup_.field);
    return *decimation_;
}

Level Session::decimate(const LevelRequest& request, std::span<const double> tf_points, bool time_warm_run) {
    return decimation().level(request, tf_points, time_warm_run);
}

Renderer& Session::renderer() {
    if (!renderer_) {
        RenderSetup rs;
        rs.field = setup_.field;
        rs.cell_data = setup_.cell_data;
        rs.walls = naming_option("--wall", [&] { return wall_flags(*scene_, setup_.walls); });
        renderer_ = std::make_unique<Renderer>(*scene_, std::move(rs));
    }
    return *renderer_;
}

void Session::show(const Level& level) {
    if (level.masks.size() != scene_->size())
        throw Error("the level has " + std::to_string(level.masks.size()) + " masks for " +
                    std::to_string(scene_->size()) + " grids");
    Renderer& r = renderer();
    for (std::size_t g = 0; g < scene_->size(); ++g) r.set_face_active(g, level.masks[g].face_active);
}

void Session::show_all() {
    Renderer& r = renderer();
    for (std::size_t g = 0; g < scene_->size(); ++g) r.set_face_active(g, {});
}

namespace {
bool same_request(const MetricRequest& a, const MetricRequest& b) {
    return a.free_stream == b.free_stream && a.gamma == b.gamma && a.views == b.views && a.size == b.size &&
           a.render.overlap == b.render.overlap && a.render.priority == b.render.priority &&
           a.render.termination_opacity == b.render.termination_opacity;
}
}  // namespace

void Session::prepare_metric(const MetricRequest& request) {
    if (metric_ && same_request(metric_request_, request)) return;
    check_metric_size(request.views, request.size);
    auto ramps = std::make_unique<MetricRamps>(
        pipeline::metric_ramps(*scene_, setup_.field, decimation().histogram(), request.free_stream, request.gamma));
    XrayErrorOptions o;
    o.ramps = ramps->ramps;
    o.ramp_names = ramps->names;
    o.views = request.views;
    o.size = request.size;
    o.render = request.render;
    Renderer& r = renderer();
    show_all();  // the reference is the whole scene
    metric_ = std::make_unique<XrayErrorMetric>(r, scene_->grid_bounds(), std::move(o));
    ramps_ = std::move(ramps);
    metric_request_ = request;
}

XrayError Session::error(const Level& level, const MetricRequest& request, std::vector<XrayImage>* images) {
    prepare_metric(request);
    show(level);
    return metric_->measure(renderer(), images);
}

const XrayErrorMetric& Session::metric() const {
    if (!metric_) throw Error("no error has been measured in this session");
    return *metric_;
}

const MetricRamps& Session::metric_ramps() const {
    if (!ramps_) throw Error("no error has been measured in this session");
    return *ramps_;
}

}  // namespace polyvol::pipeline
