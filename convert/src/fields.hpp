// SPDX-License-Identifier: MIT
#pragma once
/// Internal to convert/: fields between files and Grid properties. Readers collect a file's
/// arrays as FileFields and attach them once the grid exists; writers walk the selected
/// properties as OutFields, one shape for every format.
#include <cstdint>
#include <functional>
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
/// 3 -> glm::dvec3, any other count -> a TupleArray of that many components.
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

/// VTK's blanking (vtkDataSetAttributes' ghost flags, the uint8 array "vtkGhostType"): what
/// VTK does not show. HIDDENPOINT on a curvilinear block is IBLANK 0 (VTK hides a block's
/// cell with a hidden corner, as PLOT3D does); HIDDENCELL cells are dropped. DUPLICATEPOINT
/// and DUPLICATECELL (1: owned by another piece) stay, and the array stays a label property.
constexpr int vtk_hidden_point = 2, vtk_hidden_cell = 32;

/// Blanks, in `iblank` (made all ones first when empty), the points of a block that the
/// point array vtkGhostType among `fields` marks hidden; returns how many.
std::size_t blank_hidden_points(const std::vector<FileField>& fields, std::size_t n_points, std::vector<std::int32_t>& iblank);
/// The points of an unstructured grid that vtkGhostType marks hidden (counted, not blanked:
/// blanking is a block's).
std::size_t count_hidden_points(const std::vector<FileField>& fields);
/// The cell fields reduced to the cells `kept` lists (file cell indices); nothing when empty.
void keep_cell_values(std::vector<FileField>& fields, std::span<const std::size_t> kept);
/// Drops the cells the cell array vtkGhostType among `fields` marks hidden, with their values
/// in every cell field (one value a cell of `cells`); returns how many.
std::size_t drop_hidden_cells(CellArrays& cells, std::vector<FileField>& fields);
/// Says what vtkGhostType hid (one line naming `file`) and counts it in read_counts.
/// `block_to_cells`: hidden cells made a curvilinear block an unstructured grid.
void note_hidden(ReadCounts& counts, const std::string& file, std::size_t hidden_points, bool points_blanked,
                 std::size_t hidden_cells, bool block_to_cells);

/// One property to be written: exactly one of the pointers is set.
struct OutField {
    std::string name;
    bool on_cells = false;
    int n_components = 1;  ///< 1 or 3 for scalars, integers and vectors; any for tuples
    const double* scalars = nullptr;
    const glm::dvec3* vectors = nullptr;
    const std::int32_t* integers = nullptr;
    /// A TupleArray's values (tuple_stride a tuple), or one component of them: then
    /// n_components is 1 and the pointer is at that component of the first tuple.
    const double* tuples = nullptr;
    std::size_t tuple_stride = 0;
    bool integer_tuples = false;  ///< the TupleArray holds integers
    std::size_t n = 0;  ///< entities

    double component(std::size_t i, int k) const {
        if (scalars) return scalars[i];
        if (integers) return integers[i];
        if (tuples) return tuples[i * tuple_stride + std::size_t(k)];
        return vectors[i][k];
    }
};

/// The vertex then cell properties `selected` names (all when empty); a name no property
/// has is an error naming `path`. A TupleArray whose component count `holds` refuses is
/// written as its components, "name_0", "name_1", ..., said in one line on stderr naming
/// `path` (formats that hold only scalars and vectors); `holds` empty: every count is held.
std::vector<OutField> out_fields(const MeshView& g, std::span<const std::string> selected, const std::string& path,
                                 std::span<const int> holds = {});

/// Says, in one line on stderr naming `path`, what of the meshes' whole-grid data a `format`
/// file does not keep: its arrays (VTK FieldData: Grid::dataset_arrays) and the attributes
/// `attribute_kept` refuses (all when it is empty); nothing when there is none.
void note_whole_grid_dropped(std::span<const MeshView> meshes, const std::string& path, std::string_view format,
                             const std::function<bool(std::string_view)>& attribute_kept = {});

}  // namespace polyvol::detail
