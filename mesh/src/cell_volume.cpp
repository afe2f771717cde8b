// SPDX-License-Identifier: MIT
#include "polyvol/mesh/cell_volume.hpp"

#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace polyvol {

namespace {

/// The signed volume and the cube of the bounding-box diagonal of cell c.
void volume_and_scale(const Grid& g, CellHandle c, double& volume, double& scale3) {
    const Topology& t = g.topology;
    const auto cv = t.cell_vertices(c);
    glm::dvec3 o(0.0), lo(g.positions[cv[0]]), hi(lo);
    for (Index v : cv) {
        o += g.positions[v];
        lo = glm::min(lo, g.positions[v]);
        hi = glm::max(hi, g.positions[v]);
    }
    o /= static_cast<double>(cv.size());
    double six_v = 0.0;
    for (Index h : t.cell_halffaces(c)) {
        const auto fv = t.face_vertices(face(HalfFaceHandle(h)));
        const std::size_t n = fv.size();
        const std::size_t k = static_cast<std::size_t>(std::min_element(fv.begin(), fv.end()) - fv.begin());
        const bool reversed = (h & 1u) != 0;  // side 1 sees the face the other way round
        auto at = [&](std::size_t i) { return g.positions[fv[(k + (reversed ? n - i : i)) % n]] - o; };
        const glm::dvec3 a = at(0);
        for (std::size_t i = 1; i + 1 < n; ++i) six_v += glm::dot(a, glm::cross(at(i), at(i + 1)));
    }
    volume = six_v / 6.0;
    const double d = glm::length(hi - lo);
    scale3 = d * d * d;
}

}  // namespace

double cell_volume(const Grid& grid, CellHandle c) {
    double v, s;
    volume_and_scale(grid, c, v, s);
    return v;
}

bool is_inverted(const Grid& grid, CellHandle c, double flat_tolerance) {
    double v, s;
    volume_and_scale(grid, c, v, s);
    return v < -flat_tolerance * s;
}

CellVolumeCheck check_cell_volumes(const Grid& grid, double flat_tolerance) {
    CellVolumeCheck r;
    for (Index c = 0; c < grid.topology.n_cells(); ++c) {
        double v, s;
        volume_and_scale(grid, CellHandle(c), v, s);
        r.total += v;
        if (std::abs(v) <= flat_tolerance * s) {
            if (!r.flat++) r.first_flat = c;
        } else if (v < 0.0) {
            if (!r.inverted++) r.first_inverted = c;
        } else {
            ++r.positive;
        }
    }
    return r;
}

namespace {
/// Whether one of the n vertices at p appears twice; N > 0 fixes n at compile time (the
/// comparisons unrolled).
template <std::size_t N>
bool has_repeat(const Index* p, std::size_t n) {
    if constexpr (N > 0) n = N;
    for (std::size_t i = 1; i < n; ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (p[i] == p[j]) return true;
    return false;
}
}  // namespace

RepeatedVertexCheck check_repeated_vertices(const CellArrays& cells) {
    RepeatedVertexCheck r;
    const auto note = [&](std::size_t c) {
        if (r.count++ == 0) r.first = static_cast<Index>(c);
    };
    const RaggedArray& v = cells.vertices;
    if (v.is_uniform() && cells.polyhedron_face_count.empty() && !v.empty()) {
        // One cell size (a pure tetrahedral or hexahedral mesh): straight over the ids.
        const std::size_t k = v.row_size(0);
        const Index* p = v.values().data();
        const auto scan = [&]<std::size_t N>() {
            for (std::size_t c = 0; c < cells.size(); ++c)
                if (has_repeat<N>(p + c * k, k)) note(c);
        };
        if (k == 4) scan.template operator()<4>();
        else if (k == 8) scan.template operator()<8>();
        else scan.template operator()<0>();
        return r;
    }
    for (std::size_t c = 0; c < cells.size(); ++c) {
        if (cells.type[c] == CellType::polyhedron) continue;
        const auto cv = cells.vertices[c];
        if (has_repeat<0>(cv.data(), cv.size())) note(c);
    }
    return r;
}

}  // namespace polyvol
