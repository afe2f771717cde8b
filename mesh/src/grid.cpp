// SPDX-License-Identifier: MIT
#include "polyvol/mesh/grid.hpp"

#include <cmath>
#include <limits>

#include <glm/geometric.hpp>

namespace polyvol {

Grid::Grid(std::string grid_name, std::vector<glm::dvec3> vertex_positions, CellArrays cells)
    : name(std::move(grid_name)), positions(std::move(vertex_positions)) {
    if (positions.size() >= invalid_index)
        throw Error("grid '" + name + "': too many vertices (" + std::to_string(positions.size()) + ")");
    topology = Topology::from_cells(static_cast<Index>(positions.size()), std::move(cells));
    vertex_properties.set_n_entities(topology.n_vertices());
    face_properties.set_n_entities(topology.n_faces());
    cell_properties.set_n_entities(topology.n_cells());
}

Bounds Grid::bounds() const { return bounds_of(positions); }

Bounds bounds_of(std::span<const glm::dvec3> positions) {
    if (positions.empty()) return {};
    Bounds b{glm::dvec3(std::numeric_limits<double>::infinity()),
             glm::dvec3(-std::numeric_limits<double>::infinity())};
    for (const auto& p : positions) {
        b.min = glm::min(b.min, p);
        b.max = glm::max(b.max, p);
    }
    return b;
}

std::size_t Grid::bytes() const {
    return topology.bytes() + positions.capacity() * sizeof(glm::dvec3) + vertex_properties.bytes() +
           face_properties.bytes() + cell_properties.bytes();
}

std::optional<ValueRange> value_range(std::span<const double> values) {
    std::optional<ValueRange> r;
    for (double v : values) {
        if (!std::isfinite(v)) continue;
        if (!r) r = ValueRange{v, v};
        r->min = std::min(r->min, v);
        r->max = std::max(r->max, v);
    }
    return r;
}

std::optional<ValueRange> magnitude_range(std::span<const glm::dvec3> values) {
    std::optional<ValueRange> r;
    for (const auto& v : values) {
        const double m = glm::length(v);
        if (!std::isfinite(m)) continue;
        if (!r) r = ValueRange{m, m};
        r->min = std::min(r->min, m);
        r->max = std::max(r->max, m);
    }
    return r;
}

CellArrays curvilinear_cells(const std::string& name, std::array<Index, 3> dims, std::size_t n_positions,
                             std::span<const std::int32_t> iblank) {
    const auto [ni, nj, nk] = dims;
    if (ni < 2 || nj < 2 || nk < 2)
        throw Error("curvilinear block '" + name + "' of " + std::to_string(ni) + " x " +
                    std::to_string(nj) + " x " + std::to_string(nk) +
                    " points: a 3D block needs at least 2 points in each direction");
    const std::uint64_t n = std::uint64_t(ni) * nj * nk;
    if (n >= invalid_index) throw Error("curvilinear block '" + name + "' has too many points");
    if (n_positions != n)
        throw Error("curvilinear block '" + name + "': " + std::to_string(n_positions) +
                    " positions for " + std::to_string(n) + " points");
    if (!iblank.empty() && iblank.size() != n)
        throw Error("curvilinear block '" + name + "': " + std::to_string(iblank.size()) +
                    " IBLANK values for " + std::to_string(n) + " points");

    std::vector<Index> hex;
    hex.reserve(std::size_t(ni - 1) * (nj - 1) * (nk - 1) * 8);
    for (Index k = 0; k + 1 < nk; ++k)
        for (Index j = 0; j + 1 < nj; ++j)
            for (Index i = 0; i + 1 < ni; ++i) {
                const auto c = block_hexahedron(dims, i, j, k);
                if (!iblank.empty()) {
                    bool blanked = false;
                    for (Index v : c) blanked = blanked || iblank[v] == 0;
                    if (blanked) continue;
                }
                hex.insert(hex.end(), c.begin(), c.end());
            }
    CellArrays cells;
    cells.type.assign(hex.size() / 8, CellType::hexahedron);
    cells.vertices = RaggedArray::uniform(8, std::move(hex));
    return cells;
}

Grid make_curvilinear_grid(std::string name, std::array<Index, 3> dims,
                           std::vector<glm::dvec3> positions, std::vector<std::int32_t> iblank) {
    CellArrays cells = curvilinear_cells(name, dims, positions.size(), iblank);
    Grid g(std::move(name), std::move(positions), std::move(cells));
    g.kind = GridKind::curvilinear;
    g.dims = dims;
    if (!iblank.empty()) g.vertex_properties.add<std::int32_t>("iblank", std::move(iblank));
    return g;
}

}  // namespace polyvol
