// SPDX-License-Identifier: MIT
#pragma once
/// The raw and smoothed histogram with bucket boundaries, like the paper's Figures 1 and 3.
#include <span>
#include <string>
#include <utility>

#include "polyvol/decimate/histogram.hpp"

namespace polyvol::cli {

/// Writes the plot as SVG (".svg") or PNG (".png", through render's PNG writer); raw
/// counts are grey bars, the smoothed histogram a blue line, boundaries red verticals.
/// The y axis ends a little above the smoothed maximum, so a free-stream spike of the raw
/// histogram is clipped (a mark on top says so). `curve`, when given, is drawn green over
/// the whole height: (value, 0..1) points such as a transfer function's normalised opacity,
/// as in the paper's Figure 3. Throws polyvol::Error for another extension or a failed write.
void write_histogram_plot(const std::string& path, const Histogram& h, std::span<const double> boundaries,
                          const std::string& title, std::span<const std::pair<double, double>> curve = {});

}  // namespace polyvol::cli
