// SPDX-License-Identifier: MIT
#pragma once
/// Internal to convert/: fields between files and Grid properties. Readers collect a file's
/// arrays as FileFields and attach them once the grid exists; writers walk the selected
/// properties as OutFields, one shape for every format.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "polyvol/convert/mesh_data.hpp"
#include "polyvol/mesh/grid.hpp"

namespace polyvol::detail {

/// One array as read from a file: n_entities x n_components values, row-major.
struct FileField {
    std::string name;
    bool on_cells = false;
    int n_components = 1;
    bool integer = false;  ///< integer type in the file: kept as int32 when the values fit
    std::vector<double> values;
};

/// Adds the fields to the grid's vertex or cell properties. 1 component -> double (or int32),
/// 3 -> glm::dvec3, any other count -> one scalar property per component "name_k".
/// `cell_of_grid_cell`, when not empty, gives for each grid cell its index among the file's
/// cells (files whose cells the reader skipped or split). Counts were checked by the reader.
void attach_fields(PropertySet& vertex_properties, PropertySet& cell_properties, std::vector<FileField>& fields,
                   const std::string& file, std::span<const std::size_t> cell_of_grid_cell = {});
inline void attach_fields(Grid& g, std::vector<FileField>& fields, const std::string& file,
                          std::span<const std::size_t> cell_of_grid_cell = {}) {
    attach_fields(g.vertex_properties, g.cell_properties, fields, file, cell_of_grid_cell);
}

/// Indices, among the (ni-1)(nj-1)(nk-1) hexahedra of a block, of those that IBLANK keeps
/// (none of their corners is 0), as make_curvilinear_grid keeps them; empty when iblank is.
std::vector<std::size_t> unblanked_cells(std::array<Index, 3> dims, std::span<const std::int32_t> iblank);

/// One property to be written.
struct OutField {
    std::string name;
    bool on_cells = false;
    int n_components = 1;  ///< 1 or 3
    const double* scalars = nullptr;
    const glm::dvec3* vectors = nullptr;
    const std::int32_t* integers = nullptr;
    std::size_t n = 0;  ///< entities

    double component(std::size_t i, int k) const {
        if (scalars) return scalars[i];
        if (integers) return integers[i];
        return vectors[i][k];
    }
};

/// The vertex then cell properties `selected` names (all when empty); a name no property
/// has is an error naming `path`.
std::vector<OutField> out_fields(const MeshView& g, std::span<const std::string> selected, const std::string& path);

}  // namespace polyvol::detail
