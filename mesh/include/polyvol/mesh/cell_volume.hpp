// SPDX-License-Identifier: MIT
#pragma once
/// Signed cell volumes and a check for flat and inverted cells. The topology kernel is
/// combinatorial: it rejects a face two cells use the same way round, but a cell alone
/// turned inside out (or a whole mirrored, left-handed grid) and cells of no volume pass it.
/// This is the geometric check on top of it.
#include "polyvol/mesh/grid.hpp"

namespace polyvol {

/// Signed volume of cell c (grid units cubed): positive when its faces, as the cell lists
/// them, point out of it. Each face is cut into a fan from its smallest vertex index (the
/// renderer's cut), and the tetrahedra from the cell's vertex centroid to those triangles
/// are summed, so non-planar quads are measured as the renderer draws them.
double cell_volume(const Grid& grid, CellHandle c);

/// How many cells have positive, zero ("flat": |volume| <= flat_tolerance * d^3, d the
/// diagonal of the cell's bounding box) and negative volume, and the first of each kind.
struct CellVolumeCheck {
    std::size_t positive = 0;
    std::size_t flat = 0;
    std::size_t inverted = 0;
    Index first_flat = invalid_index;
    Index first_inverted = invalid_index;
    double total = 0.0;  ///< sum of the signed volumes
};

inline constexpr double default_flat_tolerance = 1e-12;

CellVolumeCheck check_cell_volumes(const Grid& grid, double flat_tolerance = default_flat_tolerance);

/// The same check on cells alone, before any faces are built (`polyvol convert`): each cell's
/// faces from its type's descriptor table (a polyhedron's as listed), cut as above, so the
/// result is the Grid's bit for bit. Vertex indices must be in range.
CellVolumeCheck check_cell_volumes(std::span<const glm::dvec3> positions, const CellArrays& cells,
                                   double flat_tolerance = default_flat_tolerance);

/// Cells (but polyhedra) that list one vertex twice, and the first of them: degenerate cells
/// that Topology::from_cells rejects and a file-to-file conversion would pass on. Cheap
/// (a few comparisons a cell), unlike the volumes, so `polyvol convert` reports it.
struct RepeatedVertexCheck {
    std::size_t count = 0;
    Index first = invalid_index;
};
RepeatedVertexCheck check_repeated_vertices(const CellArrays& cells);

/// Whether cell c is inverted: volume below -flat_tolerance * d^3 (see check_cell_volumes).
bool is_inverted(const Grid& grid, CellHandle c, double flat_tolerance = default_flat_tolerance);

}  // namespace polyvol
