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

}  // namespace polyvol::cli
