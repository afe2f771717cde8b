// SPDX-License-Identifier: MIT
#include "polyvol/decimate/local.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

NeighbourhoodFits fit_neighbourhoods(const Topology& t, std::span<const glm::dvec3> positions,
                                     std::span<const double> values) {
    const std::size_t nv = t.n_vertices();
    if (positions.size() != nv || values.size() != nv)
        throw Error("plane fits: " + std::to_string(positions.size()) + " positions and " +
                    std::to_string(values.size()) + " values for " + std::to_string(nv) + " vertices");
    if (!t.has_vertex_neighbours())
        throw Error("plane fits: the vertex neighbours are not built (call Topology::build_vertex_neighbours())");
    NeighbourhoodFits fits;
    fits.residual.assign(nv, std::numeric_limits<double>::infinity());
    const auto& exterior = t.vertex_exterior();
    const Index* offsets = t.neighbour_offsets().data();
    const Index* nbrs = t.neighbour_indices().data();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t v = r.begin(); v < r.end(); ++v) {
            if (exterior[v] || !std::isfinite(values[v])) continue;
            const Index* nbr = nbrs + offsets[v];
            const Index count = offsets[v + 1] - offsets[v];
            if (count < 4) continue;
            const glm::dvec3 pv = positions[v];
            double scale2 = 0.0;
            bool finite = true;
            for (Index k = 0; k < count; ++k) {
                const glm::dvec3 d = positions[nbr[k]] - pv;
                scale2 = std::max(scale2, glm::dot(d, d));
                finite = finite && std::isfinite(values[nbr[k]]);
            }
            if (!(scale2 > 0.0) || !finite) continue;
            const double inv = 1.0 / std::sqrt(scale2);
            // Normal equations of f(x) = a + g . (x - p_v) over the neighbours, in the
            // neighbourhood's own scale (so the pivot test does not depend on the units);
            // the matrix is symmetric: its 10 distinct entries are summed once.
            double m[4][4] = {}, rhs[4] = {};
            for (Index k = 0; k < count; ++k) {
                const glm::dvec3 d = (positions[nbr[k]] - pv) * inv;
                const double f = values[nbr[k]];
                m[0][1] += d.x, m[0][2] += d.y, m[0][3] += d.z;
                m[1][1] += d.x * d.x, m[1][2] += d.x * d.y, m[1][3] += d.x * d.z;
                m[2][2] += d.y * d.y, m[2][3] += d.y * d.z, m[3][3] += d.z * d.z;
                rhs[0] += f, rhs[1] += d.x * f, rhs[2] += d.y * f, rhs[3] += d.z * f;
            }
            m[0][0] = double(count);
            for (int i = 1; i < 4; ++i)
                for (int k = 0; k < i; ++k) m[i][k] = m[k][i];
            if (!solve4(m, rhs, 1e-9 * double(count))) continue;
            double worst = std::abs(rhs[0] - values[v]);
            for (Index k = 0; k < count; ++k) {
                const glm::dvec3 d = (positions[nbr[k]] - pv) * inv;
                worst = std::max(worst, std::abs(rhs[0] + rhs[1] * d.x + rhs[2] * d.y + rhs[3] * d.z - values[nbr[k]]));
            }
            fits.residual[v] = worst;
        }
    });
    return fits;
}

Mask decimate_local(const Topology& t, std::span<const glm::dvec3> positions, std::span<const double> values,
                    const LocalOptions& o) {
    return decimate_local(t, positions, values, fit_neighbourhoods(t, positions, values), o);
}

Mask decimate_local(const Topology& t, std::span<const glm::dvec3> positions, std::span<const double> values,
                    const NeighbourhoodFits& fits, const LocalOptions& o) {
    const std::size_t nv = t.n_vertices();
    if (!(o.tolerance >= 0.0) || !std::isfinite(o.tolerance))
        throw Error("local decimation: the tolerance must be a finite number >= 0, got " + std::to_string(o.tolerance));
    if (fits.residual.size() != nv || positions.size() != nv)
        throw Error("local decimation: plane fits of " + std::to_string(fits.residual.size()) + " vertices for " +
                    std::to_string(nv));
    double range = o.range;
    if (!(range > 0.0)) {
        const auto r = value_range(values);
        range = r ? r->max - r->min : 0.0;
    }
    const double limit = o.tolerance * range;
    Mask mask;
    mask.vertex_active.assign(nv, 1);
    if (o.isolated) {
        if (!t.has_vertex_neighbours())
            throw Error("local decimation: isolated removals need the vertex neighbours (call "
                        "Topology::build_vertex_neighbours())");
        std::vector<Index> order;
        for (std::size_t v = 0; v < nv; ++v)
            if (fits.residual[v] <= limit) order.push_back(static_cast<Index>(v));
        std::sort(order.begin(), order.end(), [&](Index a, Index b) {
            return fits.residual[a] < fits.residual[b] || (fits.residual[a] == fits.residual[b] && a < b);
        });
        for (const Index v : order) {
            bool keep = false;
            for (const auto& reg : o.keep) keep = keep || reg.contains(positions[v]);
            if (keep) continue;
            const auto around = t.vertex_neighbours(VertexHandle(v));
            if (std::all_of(around.begin(), around.end(), [&](Index u) { return mask.vertex_active[u] != 0; }))
                mask.vertex_active[v] = 0;
        }
    } else {
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, 8192), [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t v = r.begin(); v < r.end(); ++v) {
                if (!(fits.residual[v] <= limit)) continue;
                bool keep = false;
                for (const auto& reg : o.keep) keep = keep || reg.contains(positions[v]);
                mask.vertex_active[v] = keep;
            }
        });
    }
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
    return decimate_linear_relaxed(t, positions, values, boundaries, bucket_options,
                                   fit_neighbourhoods(t, positions, values), options);
}

Mask decimate_linear_relaxed(const Topology& t, std::span<const glm::dvec3> positions, std::span<const double> values,
                             std::span<const double> boundaries, const DecimateOptions& bucket_options,
                             const NeighbourhoodFits& fits, const LocalOptions& options) {
    return remove_either(t, decimate(t, values, boundaries, bucket_options),
                         decimate_local(t, positions, values, fits, options));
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
