// SPDX-License-Identifier: MIT
#pragma once
/// The error metric's x-ray ramps for `error` and `bench`: for CFD data one falling ramp over
/// the values below free stream and one rising ramp over those above (paper, section 4);
/// without a free stream, one ramp over the whole range.
#include <optional>
#include <string>
#include <vector>

#include "polyvol/decimate/histogram.hpp"
#include "polyvol/mesh/scene.hpp"
#include "polyvol/render/segment_integration.hpp"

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

}  // namespace polyvol::cli
