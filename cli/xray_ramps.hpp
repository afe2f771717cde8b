// SPDX-License-Identifier: MIT
#pragma once
/// The error metric's set-up for `error` and `bench`: its option checks, and its x-ray ramps:
/// for CFD data one falling ramp over the values below free stream and one rising ramp over
/// those above (paper, section 4); without a free stream, one ramp over the whole range.
#include <optional>
#include <string>
#include <vector>

#include "polyvol/decimate/histogram.hpp"
#include "polyvol/mesh/scene.hpp"
#include "polyvol/render/xray_error.hpp"

namespace polyvol::cli {

struct MetricRamps {
    std::vector<XrayRamp> ramps;
    std::vector<std::string> names;        ///< "below", "above" or "range"
    std::optional<double> free_stream;
    std::string free_stream_source;        ///< "--free-stream", "Q file (Mach M)" or ""
};

/// The free stream is `given` when set, else the PLOT3D Q file's for `field` (from the first
/// grid with a Mach attribute), else none. Below: falling from 1 at the field's minimum to 0 at
/// the free stream; above: rising from 0 at the free stream to 1 at the maximum; a side with no
/// values is left out. Throws polyvol::Error when a given free stream is not finite.
MetricRamps metric_ramps(const Scene& scene, const std::string& field, const Histogram& range,
                         std::optional<double> given, double gamma);

/// --views (1..16) and --size (8..8192), checked before any file is read.
void check_metric_size(int views, int size);

/// The metric's options: these ramps and names, views and size, rendered with `render`.
XrayErrorOptions metric_options(const MetricRamps& ramps, int views, int size, const RenderOptions& render);

}  // namespace polyvol::cli
