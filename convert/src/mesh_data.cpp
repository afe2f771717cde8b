// SPDX-License-Identifier: MIT
#include "polyvol/convert/mesh_data.hpp"

#include <limits>

#include <glm/common.hpp>

#include "byte_buffer.hpp"

namespace polyvol {

Grid to_grid(MeshData m, const std::string& file) {
    Grid g = detail::make_grid_from_file(file, std::move(m.name), std::move(m.positions), std::move(m.cells));
    g.kind = m.kind;
    g.dims = m.dims;
    g.vertex_properties = std::move(m.vertex_properties);
    g.cell_properties = std::move(m.cell_properties);
    g.attributes = std::move(m.attributes);
    g.dataset_arrays = std::move(m.dataset_arrays);
    g.read_counts = std::move(m.read_counts);
    return g;
}

MeshData make_curvilinear_mesh(std::string name, std::array<Index, 3> dims, std::vector<glm::dvec3> positions,
                               std::vector<std::int32_t> iblank) {
    CellArrays cells = curvilinear_cells(name, dims, positions.size(), iblank);
    MeshData m = detail::make_mesh_data(std::move(name), std::move(positions), std::move(cells));
    m.kind = GridKind::curvilinear;
    m.dims = dims;
    if (!iblank.empty()) m.vertex_properties.add<std::int32_t>("iblank", std::move(iblank));
    return m;
}

MeshData to_mesh_data(Grid g) {
    MeshData m;
    m.name = std::move(g.name);
    m.kind = g.kind;
    m.dims = g.dims;
    m.positions = std::move(g.positions);
    m.cells = g.topology.cells();
    m.vertex_properties = std::move(g.vertex_properties);
    m.cell_properties = std::move(g.cell_properties);
    m.attributes = std::move(g.attributes);
    m.dataset_arrays = std::move(g.dataset_arrays);
    m.read_counts = std::move(g.read_counts);
    return m;
}

Bounds MeshView::bounds() const { return bounds_of(positions); }

}  // namespace polyvol
