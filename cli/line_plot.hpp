// SPDX-License-Identifier: MIT
#pragma once
/// A line plot of a few measured curves, such as `polyvol bench`'s frame time against image
/// error with one curve per decimation strategy.
#include <string>
#include <utility>
#include <vector>

namespace polyvol::cli {

struct PlotSeries {
    std::string name;
    std::vector<std::pair<double, double>> points;  // (x, y), drawn in the given order
    bool line = true;   // false: markers only (e.g. a single reference point)
};

struct LinePlot {
    std::string title, x_label, y_label;
    std::vector<PlotSeries> series;
};

/// Writes the plot as SVG (".svg") or PNG (".png"), chosen by extension (case-insensitive);
/// axes from 0 (or the data minimum if negative) to a "nice" rounded maximum (1, 2, 2.5, 5 x 10^k)
/// with 5-6 labelled ticks, one colour and marker shape per series (a fixed palette of at least 8),
/// a legend with the series names, title and axis labels. Non-finite points are skipped.
/// Throws polyvol::Error (polyvol/mesh/error.hpp) for another extension, naming the path; writes atomically.
/// 900 x 560 px, the legend right of the plot (names cut to 24 characters), every curve under
/// every marker, the y axis label horizontal above its axis so the PNG's bitmap font needs no
/// rotation. Data below 0 extends an axis down by whole tick steps.
void write_line_plot(const std::string& path, const LinePlot& plot);

}  // namespace polyvol::cli
