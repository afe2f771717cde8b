// SPDX-License-Identifier: MIT
#include "polyvol/decimate/local.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

namespace polyvol {

namespace {

/// Solves the 4 x 4 system m x = r by Gaussian elimination with partial pivoting;
/// false when a pivot is below `tiny` (the neighbours do not span 3D).
bool solve4(double m[4][4], double r[4], double tiny) {
    for (int c = 0; c < 4; ++c) {
        int p = c;
        for (int i = c + 1; i < 4; ++i)
            if (std::abs(m[i][c]) > std::abs(m[p][c])) p = i;
        if (std::abs(m[p][c]) <= tiny) return false;
        if (p != c) {
            for (int k = 0; k < 4; ++k) std::swap(m[c][k], m[p][k]);
            std::swap(r[c], r[p]);
        }
        for (int i = c + 1; i < 4; ++i) {
            const double f = m[i][c] / m[c][c];
            for (int k = c; k < 4; ++k) m[i][k] -= f * m[c][k];
            r[i] -= f * r[c];
        }
    }
    for (int c = 3; c >= 0; --c) {
        double s = r[c];
        for (int k = c + 1; k < 4; ++k) s -= m[c][k] * r[k];
        r[c] = s / m[c][c];
    }
    return true;
}

}  // namespace

Mask decimate_local(const Topology& t, std::span<const glm::dvec3> positions, std::span<const double> values,
                    const LocalOptions& o) {
    const std::size_t nv = t.n_vertices();
    if (positions.size() != nv || values.size() != nv)
        throw Error("local decimation: " + std::to_string(positions.size()) + " positions and " +
                    std::to_string(values.size()) + " values for " + std::to_string(nv) + " vertices");
    if (!(o.tolerance >= 0.0) || !std::isfinite(o.tolerance))
        throw Error("local decimation: the tolerance must be a finite number >= 0, got " + std::to_string(o.tolerance));
    if (!t.has_vertex_neighbours())
        throw Error("local decimation: the vertex neighbours are not built (call Topology::build_vertex_neighbours())");
    double range = o.range;
    if (!(range > 0.0)) {
        const auto r = value_range(values);
        range = r ? r->max - r->min : 0.0;
    }
    const double limit = o.tolerance * range;

    Mask mask;
    mask.vertex_active.assign(nv, 1);
    const auto& exterior = t.vertex_exterior();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t v = r.begin(); v < r.end(); ++v) {
            if (exterior[v]) continue;
            const auto nbr = t.vertex_neighbours(VertexHandle(static_cast<Index>(v)));
            if (nbr.size() < 4 || !std::isfinite(values[v])) continue;
            bool keep = false;
            for (const auto& reg : o.keep) keep = keep || reg.contains(positions[v]);
            if (keep) continue;
            const glm::dvec3 pv = positions[v];
            double scale = 0.0;
            for (Index u : nbr) scale = std::max(scale, glm::length(positions[u] - pv));
            if (!(scale > 0.0)) continue;
            double m[4][4] = {}, rhs[4] = {};
            bool finite = true;
            for (Index u : nbr) {
                const glm::dvec3 d = (positions[u] - pv) / scale;
                const double row[4] = {1.0, d.x, d.y, d.z};
                finite = finite && std::isfinite(values[u]);
                for (int i = 0; i < 4; ++i) {
                    rhs[i] += row[i] * values[u];
                    for (int k = 0; k < 4; ++k) m[i][k] += row[i] * row[k];
                }
            }
            if (!finite || !solve4(m, rhs, 1e-9 * double(nbr.size()))) continue;
            double worst = std::abs(rhs[0] - values[v]);
            for (Index u : nbr) {
                const glm::dvec3 d = (positions[u] - pv) / scale;
                worst = std::max(worst, std::abs(rhs[0] + rhs[1] * d.x + rhs[2] * d.y + rhs[3] * d.z - values[u]));
            }
            if (worst <= limit) mask.vertex_active[v] = 0;
        }
    });
    mask.vertices_kept = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, nv, 65536), std::size_t(0),
        [&](const tbb::blocked_range<std::size_t>& r, std::size_t n) {
            for (std::size_t i = r.begin(); i < r.end(); ++i) n += mask.vertex_active[i];
            return n;
        },
        [](std::size_t a, std::size_t b) { return a + b; });
    apply_face_rule(t, mask);
    return mask;
}

Mask decimate_linear_relaxed(const Topology& t, std::span<const glm::dvec3> positions, std::span<const double> values,
                             std::span<const double> boundaries, const DecimateOptions& bucket_options,
                             const LocalOptions& options) {
    return remove_either(t, decimate(t, values, boundaries, bucket_options), decimate_local(t, positions, values, options));
}

Mask remove_either(const Topology& t, Mask a, const Mask& b) {
    const std::size_t nv = t.n_vertices();
    if (a.vertex_active.size() != nv || b.vertex_active.size() != nv)
        throw Error("remove_either: masks of " + std::to_string(a.vertex_active.size()) + " and " +
                    std::to_string(b.vertex_active.size()) + " vertices for " + std::to_string(nv));
    std::size_t kept = 0;
    for (std::size_t v = 0; v < nv; ++v) kept += (a.vertex_active[v] &= b.vertex_active[v]);
    a.vertices_kept = kept;
    apply_face_rule(t, a);
    return a;
}

}  // namespace polyvol
