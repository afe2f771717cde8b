// SPDX-License-Identifier: MIT
// Render requests: the camera from an orbit or an eye, the memory guard, the frames of a
// turntable in colour or x-ray.
#include <algorithm>

#include <glm/geometric.hpp>

#include "polyvol/pipeline.hpp"
#include "polyvol/render/memory_estimate.hpp"

namespace polyvol::pipeline {

Camera make_camera(const Bounds& bounds, const CameraRequest& r, int width, int height, double extra_azimuth) {
    const Projection proj = r.perspective ? Projection::perspective : Projection::orthographic;
    Camera c = orbit_camera(bounds, r.azimuth + extra_azimuth, r.elevation, r.zoom, width, height, proj, r.fov);
    if (r.eye || r.centre || r.up) {
        if (!r.eye) throw Error("--centre and --up need --eye");
        c.eye = *r.eye;
        if (r.centre) c.centre = *r.centre;
        c.up = r.up.value_or(glm::dvec3(0, 1, 0));
        if (proj == Projection::orthographic) c.ortho_height = 2.0 * 0.5 * glm::length(bounds.max - bounds.min) / r.zoom;
    }
    c.near_distance = r.near;
    return c;
}

std::vector<double> RenderResult::frame_seconds() const {
    std::vector<double> t;
    for (const FrameStats& s : frames) t.push_back(s.total_seconds);
    return t;
}

double RenderResult::median_frame_seconds() const {
    std::vector<double> v = frame_seconds();
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::size_t RenderResult::fragments_all_frames() const {
    std::size_t total = 0;
    for (const FrameStats& s : frames) total += s.fragments;
    return total;
}

void check_render_memory(const Scene& scene, int width, int height, int frames_kept, const std::string& what) {
    check_memory(estimate_render_bytes(scene, width, height, frames_kept), what);
}

RenderResult Session::render(const RenderRequest& r, const ColourFrameSink& on_frame, const Progress& progress) {
    if (!r.tf && !r.xray) throw Error("a render request needs a transfer function or an x-ray ramp");
    Renderer& rd = renderer();
    const Bounds bounds = scene_->grid_bounds();
    RenderResult out;
    Image image;
    for (int f = 0; f < r.frames; ++f) {
        if (progress) progress(static_cast<std::size_t>(f) + 1, static_cast<std::size_t>(r.frames));
        const double extra = r.frames > 1 ? r.orbit * f / r.frames : 0.0;
        const Camera cam = make_camera(bounds, r.camera, r.width, r.height, extra);
        if (r.xray) {
            XrayImage x;
            out.frames.push_back(rd.render_xray(cam, *r.xray, r.options, x));
            if (r.keep_xray) out.xray.push_back(std::move(x));
        } else {
            out.frames.push_back(rd.render(cam, *r.tf, r.options, image));
            if (on_frame) on_frame(f, image);
        }
    }
    // X-ray frames share one normalisation: the largest value of the set.
    if (!out.xray.empty()) out.xray_normalisation = xray_normalisation(out.xray);
    return out;
}

}  // namespace polyvol::pipeline
