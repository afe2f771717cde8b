// SPDX-License-Identifier: MIT
#pragma once
/// Internal to convert/: the cells below volume that .vtk, .vtu and .msh files list beside
/// their volume cells (see SetAsideCells), and the linear cells listing higher-order points.
/// The readers classify and collect them here; load_spec makes the surface and the notes
/// (set_aside_surface), so all three formats do it one way.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "polyvol/convert/mesh_data.hpp"
#include "polyvol/mesh/surface.hpp"

#include "fields.hpp"

namespace polyvol::detail {

enum class LowerShape {
    point,     ///< 0D: dropped
    line,      ///< 1D: dropped
    polygon,   ///< 2D, corners in order around it
    pixel,     ///< VTK_PIXEL: corners 0, 1, 3, 2 around it
    strip,     ///< VTK_TRIANGLE_STRIP
};

struct LowerCellType {
    LowerShape shape;
    int n_nodes;  ///< nodes the file lists; 0: any number (poly-vertex, polyline, polygon, strip)
    int corners;  ///< of those, the first `corners` are the 2D cell's corners (0: all)
};

/// VTK codes 1-9 and the quadratic edge, triangle and quads (21, 22, 23, 28, 34, 35).
std::optional<LowerCellType> lower_from_vtk_code(long code);
/// Gmsh's point, lines, triangles and quadrangles (15; 1, 8, 26; 2, 9, 20, 21; 3, 10, 16).
std::optional<LowerCellType> lower_from_gmsh_code(long code);

/// Why `n` listed nodes cannot be a cell of type `t` ("has 2 points, not 3"); empty when fine.
std::string lower_count_error(const LowerCellType& t, std::size_t n);

/// Adds a cell below volume whose `ids` (its listed nodes, in range) the reader checked.
void set_aside(SetAsideCells& out, const LowerCellType& t, std::span<const Index> ids);

/// Whether a linear cell of `type` may list `n` points, its corners first: the node counts
/// of that type's higher-order variants (tet 10; hexahedron 20, 27; wedge 15, 18; pyramid
/// 13, 14), which VTK also reads by the corners.
bool linear_lists_higher_order(CellType type, std::size_t n);

/// The file index of each volume cell, for the cell fields; recorded only from the first
/// cell set aside on (a file of volume cells only costs nothing).
class KeptCells {
public:
    void volume(std::size_t c) {
        if (on_) kept_.push_back(c);
    }
    void aside(std::size_t c) {
        if (on_) return;
        on_ = true;
        kept_.resize(c);
        for (std::size_t i = 0; i < c; ++i) kept_[i] = i;
    }
    /// Keeps the cell fields' values of the volume cells only (nothing when none was set aside).
    void keep_volume_cell_values(std::vector<FileField>& fields, SetAsideCells& set_aside) const;

private:
    bool on_ = false;
    std::vector<std::size_t> kept_;
};

/// Takes what `mesh` set aside: fills mesh.read_counts, says it on stderr (one line naming
/// `file`), and returns the 2D cells as a surface over the points they use (named after the
/// file), or std::nullopt when there are none.
std::optional<Surface> set_aside_surface(MeshData& mesh, const std::string& file);

}  // namespace polyvol::detail
