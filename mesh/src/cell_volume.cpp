// SPDX-License-Identifier: MIT
#include "polyvol/mesh/cell_volume.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace polyvol {

namespace {

/// The signed volume of one cell and the cube of its bounding-box diagonal. `cv` are its
/// vertices (of a cell of type `type`) and face(i) its i-th of n_faces faces as vertex
/// lists, outward (descriptor order, or a polyhedron's own faces).
template <typename FaceAt>
void volume_and_scale(std::span<const glm::dvec3> p, CellType type, std::span<const Index> cv, std::size_t n_faces,
                      const FaceAt& face, double& volume, double& scale3) {
    volume = scale3 = 0.0;
    if (cv.empty()) return;  // flat
    glm::dvec3 o(0.0), lo(p[cv[0]]), hi(lo);
    for (Index v : cv) {
        o += p[v];
        lo = glm::min(lo, p[v]);
        hi = glm::max(hi, p[v]);
    }
    const double d = glm::length(hi - lo);
    scale3 = d * d * d;
    if (type == CellType::tetrahedron) {
        // One triple product (VTK order: (1 - 0) x (2 - 0) points to 3): a quarter of the fan's
        // work, for the most common cell of all.
        const glm::dvec3 a = p[cv[0]];
        volume = glm::dot(p[cv[1]] - a, glm::cross(p[cv[2]] - a, p[cv[3]] - a)) / 6.0;
        return;
    }
    o /= static_cast<double>(cv.size());
    double six_v = 0.0;
    for (std::size_t f = 0; f < n_faces; ++f) {
        // (not a structured binding: clang 14 cannot capture one in a lambda)
        const auto face_f = face(f);
        const auto& fv = face_f.first;  // fv(i): the i-th vertex of the face
        const std::size_t n = face_f.second;
        std::size_t k = 0;
        for (std::size_t i = 1; i < n; ++i)
            if (fv(i) < fv(k)) k = i;
        auto at = [&](std::size_t i) { return p[fv((k + i) % n)] - o; };
        const glm::dvec3 a = at(0);
        for (std::size_t i = 1; i + 1 < n; ++i) six_v += glm::dot(a, glm::cross(at(i), at(i + 1)));
    }
    volume = six_v / 6.0;
}

/// Walks the cells in order, calling fn(c, volume, scale3); polyhedra take their face rows
/// in turn.
template <typename Fn>
void for_each_cell_volume(std::span<const glm::dvec3> p, const CellArrays& cells, Fn&& fn) {
    std::size_t poly = 0, poly_row = 0;  // polyhedra so far, and their face rows
    for (std::size_t c = 0; c < cells.size(); ++c) {
        const auto cv = cells.vertices[c];
        double v = 0.0, s = 0.0;
        if (cells.type[c] == CellType::polyhedron) {
            const std::size_t row0 = poly_row, nf = cells.polyhedron_face_count[poly++];
            poly_row += nf;
            volume_and_scale(p, CellType::polyhedron, cv, nf, [&](std::size_t f) {
                const auto fv = cells.polyhedron_faces[row0 + f];
                return std::pair([fv](std::size_t i) { return fv[i]; }, fv.size());
            }, v, s);
        } else {
            const CellDescriptor& d = descriptor(cells.type[c]);
            volume_and_scale(p, cells.type[c], cv, static_cast<std::size_t>(d.n_faces), [&](std::size_t f) {
                const auto& local = d.faces[f];
                return std::pair([&local, cv](std::size_t i) { return cv[static_cast<std::size_t>(local[i])]; },
                                 static_cast<std::size_t>(d.face_size[f]));
            }, v, s);
        }
        fn(c, v, s);
    }
}

/// One cell of a built grid, its faces through the topology (side 1 sees a face reversed).
void grid_cell_volume(const Grid& g, CellHandle c, double& volume, double& scale3) {
    const Topology& t = g.topology;
    const auto halffaces = t.cell_halffaces(c);
    volume_and_scale(g.positions, t.cell_type(c), t.cell_vertices(c), halffaces.size(), [&](std::size_t f) {
        const Index h = halffaces[f];
        const auto fv = t.face_vertices(face(HalfFaceHandle(h)));
        const bool reversed = (h & 1u) != 0;
        const std::size_t n = fv.size();
        return std::pair([fv, reversed, n](std::size_t i) { return fv[reversed ? (n - i) % n : i]; }, n);
    }, volume, scale3);
}

}  // namespace

double cell_volume(const Grid& grid, CellHandle c) {
    double v, s;
    grid_cell_volume(grid, c, v, s);
    return v;
}

bool is_inverted(const Grid& grid, CellHandle c, double flat_tolerance) {
    double v, s;
    grid_cell_volume(grid, c, v, s);
    return v < -flat_tolerance * s;
}

CellVolumeCheck check_cell_volumes(std::span<const glm::dvec3> positions, const CellArrays& cells,
                                   double flat_tolerance) {
    CellVolumeCheck r;
    for_each_cell_volume(positions, cells, [&](std::size_t c, double v, double s) {
        r.total += v;
        if (std::abs(v) <= flat_tolerance * s) {
            if (!r.flat++) r.first_flat = static_cast<Index>(c);
        } else if (v < 0.0) {
            if (!r.inverted++) r.first_inverted = static_cast<Index>(c);
        } else {
            ++r.positive;
        }
    });
    return r;
}

CellVolumeCheck check_cell_volumes(const Grid& grid, double flat_tolerance) {
    return check_cell_volumes(grid.positions, grid.topology.cells(), flat_tolerance);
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
