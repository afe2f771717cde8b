// SPDX-License-Identifier: MIT
// The error metric's set-up: its size checks and its x-ray ramps: for CFD data one falling
// ramp over the values below free stream and one rising ramp over those above (paper,
// section 4); without a free stream, one ramp over the whole range.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "polyvol/convert/plot3d.hpp"
#include "polyvol/pipeline.hpp"

namespace polyvol::pipeline {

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

namespace {
std::string view_file(const std::string& dir, std::size_t view, const std::string& ramp, const char* what) {
    char name[96];
    std::snprintf(name, sizeof name, "view%02zu_%s_%s.png", view + 1, ramp.c_str(), what);
    return (std::filesystem::path(dir) / name).string();
}
}  // namespace

std::size_t write_error_images(const std::string& dir, const XrayErrorMetric& metric,
                               std::span<const XrayImage> decimated, double difference_gain) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) throw Error("cannot create the directory: " + ec.message(), dir);
    const XrayErrorOptions& o = metric.options();
    const std::size_t nr = o.ramps.size();
    std::size_t written = 0;
    for (std::size_t v = 0; v < metric.directions().size(); ++v)
        for (std::size_t r = 0; r < nr; ++r) {
            const std::size_t i = v * nr + r;
            const double norm = metric.normalisation()[i];
            write_xray(view_file(dir, v, o.ramp_names[r], "full"), metric.reference()[i], norm);
            write_xray(view_file(dir, v, o.ramp_names[r], "decimated"), decimated[i], norm);
            write_xray(view_file(dir, v, o.ramp_names[r], "difference"),
                       difference_image(metric.reference()[i], decimated[i], norm, difference_gain), 1.0);
            written += 3;
        }
    return written;
}

}  // namespace polyvol::pipeline
