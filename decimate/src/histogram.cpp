// SPDX-License-Identifier: MIT
#include "polyvol/decimate/histogram.hpp"

#include <algorithm>
#include <cmath>


namespace polyvol {

namespace {
constexpr int kernel_radius = 12;
}  // namespace

namespace {
/// (v - min) / (max - min), on halves when max - min overflows (a range wider than the
/// largest double, e.g. -1e308 .. 1e308); halving is exact but for denormals, hence only then.
double fraction_of_range(double v, double min, double max) {
    const double range = max - min;
    if (std::isfinite(range)) return (v - min) / range;
    return (0.5 * v - 0.5 * min) / (0.5 * max - 0.5 * min);
}
}  // namespace

double Histogram::bin_width() const {
    const double range = max - min;
    return std::isfinite(range) ? range / histogram_bins : (0.5 * max - 0.5 * min) / (0.5 * histogram_bins);
}

double Histogram::value_at(double x) const {
    if (std::isfinite(max - min)) return min + x * bin_width();
    return 2.0 * (0.5 * min + x / histogram_bins * (0.5 * max - 0.5 * min));  // see bin_width
}

int Histogram::bin_of(double v) const {
    if (!(max > min)) return 0;
    const double t = fraction_of_range(v, min, max) * histogram_bins;
    if (!(t > 0.0)) return 0;
    if (t >= histogram_bins - 1) return histogram_bins - 1;
    return static_cast<int>(t);
}

std::array<double, histogram_bins> smooth_histogram(std::span<const double, histogram_bins> raw,
                                                    double sigma) {
    double g[kernel_radius + 1];
    for (int k = 0; k <= kernel_radius; ++k) g[k] = std::exp(-double(k) * k / (2.0 * sigma * sigma));
    std::array<double, histogram_bins> out{};
    for (int j = 0; j < histogram_bins; ++j) {
        double sum = 0.0, weight = 0.0;
        for (int i = std::max(0, j - kernel_radius); i <= std::min(histogram_bins - 1, j + kernel_radius); ++i) {
            const double w = g[std::abs(j - i)];
            sum += raw[i] * w;
            weight += w;
        }
        out[j] = sum / weight;
    }
    return out;
}

namespace {

Histogram histogram_of(std::span<const std::span<const double>> arrays, const std::string& no_finite_value) {
    Histogram h;
    bool any = false;
    for (auto values : arrays)
        if (auto r = value_range(values)) {
            h.min = any ? std::min(h.min, r->min) : r->min;
            h.max = any ? std::max(h.max, r->max) : r->max;
            any = true;
        }
    if (!any) throw Error(no_finite_value);
    for (auto values : arrays)
        for (double v : values) {
            if (!std::isfinite(v)) continue;
            h.raw[h.bin_of(v)] += 1.0;
            ++h.count;
        }
    h.smoothed = smooth_histogram(h.raw);
    return h;
}

}  // namespace

Histogram make_histogram(std::span<const std::span<const double>> arrays) {
    return histogram_of(arrays, "histogram: the field has no finite value");
}

Histogram make_histogram(std::span<const double> values) {
    const std::span<const double> one[1] = {values};
    return make_histogram(std::span<const std::span<const double>>(one));
}

std::vector<double> field_values(const Grid& grid, std::string_view field) {
    if (std::optional<ScalarField> f = scalar_field(grid.vertex_properties, field))
        return f->from == ScalarField::From::scalar ? std::vector<double>(f->values.begin(), f->values.end())
                                                    : std::move(f->derived);
    std::string have;
    for (const auto& [name, array] : grid.vertex_properties.all())
        if (!std::holds_alternative<std::vector<std::int32_t>>(array))
            have += (have.empty() ? "" : ", ") + name + (std::holds_alternative<TupleArray>(array) ? "_0, ..." : "");
    throw Error("grid '" + grid.name + "' has no vertex field '" + std::string(field) + "'" +
                (have.empty() ? std::string(" (it has no fields)") : " (it has: " + have + ")"));
}

Histogram make_histogram(const Grid& grid, std::string_view field) {
    const auto values = field_values(grid, field);
    const std::span<const double> one[1] = {values};
    return histogram_of(one, "grid '" + grid.name + "': field '" + std::string(field) + "' has no finite value");
}

Histogram make_histogram(const Scene& scene, std::string_view field) {
    std::vector<std::vector<double>> fields;
    for (const Grid& g : scene.grids()) fields.push_back(field_values(g, field));
    std::vector<std::span<const double>> spans(fields.begin(), fields.end());
    if (spans.empty()) throw Error("histogram: the scene has no grid");
    return histogram_of(spans, "field '" + std::string(field) + "' has no finite value in any grid of the scene");
}

}  // namespace polyvol
