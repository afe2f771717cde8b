// SPDX-License-Identifier: MIT
#pragma once
/// Histograms of a vertex field (paper section 3.2): 256 equal-width bins over the data
/// range, and the same histogram smoothed by a Gaussian of standard deviation 2.82 bins.
#include <array>
#include <span>
#include <string_view>
#include <vector>

#include "polyvol/mesh/grid.hpp"
#include "polyvol/mesh/scene.hpp"

namespace polyvol {

inline constexpr int histogram_bins = 256;
inline constexpr double histogram_sigma = 2.82;  ///< in bins

struct Histogram {
    /// Data range [min, max] of the finite values; bin i covers
    /// [min + i w, min + (i + 1) w) with w = (max - min) / 256, the last bin closed at max.
    /// A range wider than the largest double (-1e308 .. 1e308) is measured on halves, so w
    /// and the bins stay finite.
    double min = 0.0;
    double max = 0.0;
    /// Finite values counted (non-finite ones are skipped).
    std::size_t count = 0;
    std::array<double, histogram_bins> raw{};       ///< counts per bin
    std::array<double, histogram_bins> smoothed{};  ///< see smooth_histogram()

    double bin_width() const;
    /// The value a strategy gives a boundary "at bin i": the bin's centre.
    double bin_centre(int i) const { return value_at(i + 0.5); }
    /// The value at a fractional bin position x (0 = min, 256 = max): min + x w.
    double value_at(double x) const;
    /// Bin of a finite value: floor((v - min) / w), clamped to 0..255; 0 when max == min.
    int bin_of(double v) const;
};

/// Gaussian smoothing of 256 bins, sigma = histogram_sigma bins, kernel truncated at
/// |k| <= 12 bins (4.26 sigma). At the ends only the bins that exist are averaged:
///   out[j] = sum_i in[i] g(j - i) / sum_i g(j - i),  g(k) = exp(-k^2 / (2 sigma^2)),
/// over i in 0..255 with |j - i| <= 12; so a constant histogram stays constant (no
/// curvature appears at the ends), and interior bins see the plain normalised kernel.
std::array<double, histogram_bins> smooth_histogram(std::span<const double, histogram_bins> raw,
                                                    double sigma = histogram_sigma);

/// Histogram of the finite values (NaN and infinities are skipped: missing data); throws
/// polyvol::Error when there is none (the Grid and Scene forms name the grid and field).
Histogram make_histogram(std::span<const double> values);
/// Histogram over the values of several arrays together (a scene's grids), one range.
Histogram make_histogram(std::span<const std::span<const double>> arrays);

/// A vertex field as scalars: a double property as is, a vector property as its magnitude.
/// Throws polyvol::Error naming the grid and the fields it has when `field` is missing.
std::vector<double> field_values(const Grid& grid, std::string_view field);

Histogram make_histogram(const Grid& grid, std::string_view field);
Histogram make_histogram(const Scene& scene, std::string_view field);

}  // namespace polyvol
