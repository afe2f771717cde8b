// SPDX-License-Identifier: MIT
#include "polyvol/decimate/buckets.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace polyvol {

namespace {

void check_count(int n, const char* what) {
    if (n < 1)
        throw Error(std::string("bucket count must be at least 1 (") + what + "), got " + std::to_string(n));
}

std::vector<double> sorted_unique(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
}

}  // namespace

void check_boundaries(std::span<const double> b, std::string_view what) {
    if (b.size() > max_boundaries)
        throw Error(std::string(what) + ": " + std::to_string(b.size()) + " boundaries; at most " +
                    std::to_string(max_boundaries));
    for (std::size_t i = 0; i < b.size(); ++i) {
        if (!std::isfinite(b[i]))
            throw Error(std::string(what) + ": boundary " + std::to_string(i) + " is not a finite number");
        if (i > 0 && !(b[i - 1] < b[i]))
            throw Error(std::string(what) + ": boundaries must be strictly increasing, but boundary " +
                        std::to_string(i - 1) + " (" + std::to_string(b[i - 1]) + ") >= boundary " +
                        std::to_string(i) + " (" + std::to_string(b[i]) + ")");
    }
}

Bucket bucket_of(double value, std::span<const double> boundaries) {
    if (!std::isfinite(value)) return nonfinite_bucket;
    // std::upper_bound's answer (how many boundaries are <= value) by a binary search whose
    // steps are selects, not branches: a target search buckets every vertex a hundred times,
    // and the branches of a search over a field mispredict half the time.
    const double* b = boundaries.data();
    std::size_t pos = 0, len = boundaries.size();
    while (len > 0) {
        const std::size_t half = len / 2;
        const bool right = b[pos + half] <= value;
        pos = right ? pos + half + 1 : pos;
        len = right ? len - half - 1 : half;
    }
    return static_cast<Bucket>(pos);
}

std::vector<Bucket> bucket_of(std::span<const double> values, std::span<const double> boundaries) {
    check_boundaries(boundaries);
    std::vector<Bucket> out(values.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, values.size(), 16384),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                          for (std::size_t i = r.begin(); i < r.end(); ++i)
                              out[i] = bucket_of(values[i], boundaries);
                      });
    return out;
}

std::string_view strategy_name(Strategy s) {
    switch (s) {
        case Strategy::uniform_range: return "uniform-range";
        case Strategy::uniform_histogram: return "uniform-histogram";
        case Strategy::curvature: return "curvature";
        case Strategy::features: return "features";
        case Strategy::transfer_function: return "tf";
        case Strategy::user: return "user";
    }
    return "?";
}

Strategy parse_strategy(std::string_view name) {
    for (Strategy s : {Strategy::uniform_range, Strategy::uniform_histogram, Strategy::curvature,
                       Strategy::features, Strategy::transfer_function, Strategy::user})
        if (strategy_name(s) == name) return s;
    throw Error("unknown bucket strategy '" + std::string(name) +
                "' (there are: uniform-range, uniform-histogram, curvature, features, tf, user)");
}

bool strategy_takes_count(Strategy s) {
    return s == Strategy::uniform_range || s == Strategy::uniform_histogram || s == Strategy::curvature ||
           s == Strategy::features;
}

std::vector<double> uniform_range_boundaries(double min, double max, int n_buckets) {
    check_count(n_buckets, "uniform by range");
    if (!std::isfinite(min) || !std::isfinite(max) || !(min <= max))
        throw Error("uniform by range: the range [" + std::to_string(min) + ", " + std::to_string(max) +
                    "] is not a finite interval");
    std::vector<double> b;
    // A range wider than the largest double is stepped by (max / N - min / N) instead.
    const bool finite_width = std::isfinite(max - min);
    for (int k = 1; k < n_buckets; ++k)
        b.push_back(finite_width ? min + (max - min) * k / n_buckets
                                 : min + (max / n_buckets - min / n_buckets) * k);
    return sorted_unique(std::move(b));
}

std::vector<double> uniform_histogram_boundaries(const Histogram& h, int n_buckets) {
    check_count(n_buckets, "uniform by histogram");
    const double total = std::accumulate(h.smoothed.begin(), h.smoothed.end(), 0.0);
    std::vector<double> b;
    if (!(total > 0.0)) return b;
    int i = 0;
    double before = 0.0;  // mass of bins 0 .. i-1
    for (int k = 1; k < n_buckets; ++k) {
        const double target = total * k / n_buckets;
        // smallest x with C(x) = target: the first bin whose mass carries C up to target
        while (i < histogram_bins - 1 && (h.smoothed[i] <= 0.0 || before + h.smoothed[i] < target)) {
            before += h.smoothed[i];
            ++i;
        }
        const double frac = h.smoothed[i] > 0.0 ? std::clamp((target - before) / h.smoothed[i], 0.0, 1.0) : 1.0;
        b.push_back(h.value_at(i + frac));
    }
    return sorted_unique(std::move(b));
}

std::array<double, histogram_bins> histogram_curvature(const Histogram& h) {
    std::array<double, histogram_bins> c{};
    for (int i = 1; i + 1 < histogram_bins; ++i)
        c[i] = h.smoothed[i - 1] - 2.0 * h.smoothed[i] + h.smoothed[i + 1];
    return c;
}

std::vector<double> curvature_boundaries(const Histogram& h, int n_boundaries) {
    check_count(n_boundaries, "histogram curvature");
    const auto c = histogram_curvature(h);
    std::vector<int> bins;
    for (int i = 1; i + 1 < histogram_bins; ++i)
        if (c[i] != 0.0) bins.push_back(i);
    std::stable_sort(bins.begin(), bins.end(),
                     [&](int a, int b) { return std::abs(c[a]) > std::abs(c[b]); });
    if (bins.size() > std::size_t(n_boundaries)) bins.resize(n_boundaries);
    std::sort(bins.begin(), bins.end());
    std::vector<double> b;
    for (int i : bins) b.push_back(h.bin_centre(i));
    return sorted_unique(std::move(b));
}

std::vector<double> feature_boundaries(const Histogram& h, int n_boundaries) {
    check_count(n_boundaries, "histogram features");
    const auto c = histogram_curvature(h);
    auto mag = [&](int i) { return std::abs(c[i]); };
    std::array<bool, histogram_bins> in_feature{}, has_boundary{};
    std::vector<int> placed;
    // A peak of the curvature of sign opposite to s: a local maximum of -s c, above 0
    // (c of the end bins is 0).
    auto opposite_peak = [&](int i, double s) {
        const double q = -s * c[i];
        return q > 0.0 && q >= -s * c[i - 1] && q >= -s * c[i + 1];
    };
    while (placed.size() < std::size_t(n_boundaries)) {
        int m = -1;
        for (int i = 1; i + 1 < histogram_bins; ++i)
            if (c[i] != 0.0 && !in_feature[i] && !has_boundary[i] && (m < 0 || mag(i) > mag(m))) m = i;
        if (m < 0) break;
        const double s = c[m] > 0.0 ? 1.0 : -1.0;
        int left = -1, right = -1;
        for (int i = m - 1; i >= 1 && left < 0; --i)
            if (opposite_peak(i, s)) left = i;
        for (int i = m + 1; i + 1 < histogram_bins && right < 0; ++i)
            if (opposite_peak(i, s)) right = i;
        for (int side : {left, right})
            if (side >= 0 && !has_boundary[side] && placed.size() < std::size_t(n_boundaries)) {
                has_boundary[side] = true;
                placed.push_back(side);
            }
        const int lo = left >= 0 ? left : 1;
        const int hi = right >= 0 ? right : histogram_bins - 2;
        for (int i = lo; i <= hi; ++i) in_feature[i] = true;
    }
    std::sort(placed.begin(), placed.end());
    std::vector<double> b;
    for (int i : placed) b.push_back(h.bin_centre(i));
    return sorted_unique(std::move(b));
}

std::vector<double> transfer_function_boundaries(std::span<const double> control_points) {
    for (std::size_t i = 0; i < control_points.size(); ++i)
        if (!std::isfinite(control_points[i]))
            throw Error("transfer function: control point " + std::to_string(i) + " has no finite value");
    auto b = sorted_unique(std::vector<double>(control_points.begin(), control_points.end()));
    check_boundaries(b, "transfer function");
    return b;
}

std::vector<double> user_boundaries(std::span<const double> values) {
    check_boundaries(values, "user boundaries");
    return {values.begin(), values.end()};
}

std::vector<double> thin_boundaries(std::span<const double> boundaries, std::span<const int> keep) {
    std::vector<int> idx(keep.begin(), keep.end());
    std::sort(idx.begin(), idx.end());
    for (std::size_t k = 0; k < idx.size(); ++k) {
        if (idx[k] < 0 || std::size_t(idx[k]) >= boundaries.size())
            throw Error("boundary subset: index " + std::to_string(idx[k]) + " is out of range (there are " +
                        std::to_string(boundaries.size()) + " boundaries, indexed from 0)");
        if (k > 0 && idx[k] == idx[k - 1])
            throw Error("boundary subset: index " + std::to_string(idx[k]) + " is given twice");
    }
    std::vector<double> b;
    for (int i : idx) b.push_back(boundaries[i]);
    return b;
}

std::vector<double> strategy_boundaries(Strategy s, const Histogram& h, int n) {
    switch (s) {
        case Strategy::uniform_range: return uniform_range_boundaries(h.min, h.max, n);
        case Strategy::uniform_histogram: return uniform_histogram_boundaries(h, n);
        case Strategy::curvature: return curvature_boundaries(h, n);
        case Strategy::features: return feature_boundaries(h, n);
        case Strategy::transfer_function:
        case Strategy::user: break;
    }
    throw Error("strategy '" + std::string(strategy_name(s)) + "' takes no bucket count");
}

}  // namespace polyvol
