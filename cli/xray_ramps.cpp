// SPDX-License-Identifier: MIT
#include "xray_ramps.hpp"

#include <cmath>
#include <cstdio>

#include "polyvol/convert/plot3d.hpp"
#include "polyvol/mesh/error.hpp"

namespace polyvol::cli {

MetricRamps metric_ramps(const Scene& scene, const std::string& field, const Histogram& range,
                         std::optional<double> given, double gamma) {
    MetricRamps out;
    if (given) {
        if (!std::isfinite(*given)) throw Error("--free-stream must be a finite value");
        out.free_stream = given;
        out.free_stream_source = "--free-stream";
    } else {
        for (const Grid& g : scene.grids())
            if (auto fs = plot3d_free_stream(g, field, gamma)) {
                out.free_stream = fs;
                char buf[64];
                std::snprintf(buf, sizeof buf, "Q file (Mach %.4g)", g.attributes.at("mach"));
                out.free_stream_source = buf;
                break;
            }
    }
    if (out.free_stream) {
        const double fs = *out.free_stream;
        if (range.min < fs) out.ramps.push_back({fs, range.min}), out.names.push_back("below");
        if (range.max > fs) out.ramps.push_back({fs, range.max}), out.names.push_back("above");
    }
    if (out.ramps.empty()) {
        // No free stream, or every value on one side of it: one ramp over the range.
        if (!(range.max > range.min)) throw Error("field '" + field + "' is constant: its x-ray images have no contrast");
        out.ramps.push_back({range.min, range.max});
        out.names.push_back("range");
    }
    return out;
}

void check_metric_size(int views, int size) {
    if (views < 1 || views > max_error_views)
        throw Error("--views must be 1 to " + std::to_string(max_error_views) + ", got " + std::to_string(views));
    if (size < 8 || size > 8192) throw Error("--size must be 8 to 8192 pixels, got " + std::to_string(size));
}

XrayErrorOptions metric_options(const MetricRamps& ramps, int views, int size, const RenderOptions& render) {
    XrayErrorOptions o;
    o.ramps = ramps.ramps;
    o.ramp_names = ramps.names;
    o.views = views;
    o.size = size;
    o.render = render;
    return o;
}

}  // namespace polyvol::cli
