// SPDX-License-Identifier: MIT
#pragma once
#include <optional>
/// Hexahedral meshes split into conforming tetrahedra, without TetGen: curvilinear blocks 5
/// per hexahedron (by parity) or 6 (Kuhn), unstructured meshes of hexahedra, wedges,
/// pyramids and tetrahedra by the smallest-vertex rule.
#include <array>
#include <vector>

#include "polyvol/mesh/cell_volume.hpp"
#include "polyvol/mesh/grid.hpp"

namespace polyvol {

/// Tetrahedra of a (ni, nj, nk) block, 5 per hexahedron: hexahedron (i, j, k) takes one of
/// two mirror splits by the parity of i + j + k, so neighbours cut their shared quad along
/// the same diagonal. Every tetrahedron has positive volume when the block is right-handed.
/// Returned in VTK tetra order, 5 per hexahedron in (i fastest) hexahedron order.
CellArrays block_tetrahedra(std::array<Index, 3> dims);

/// A curvilinear grid as a tetrahedral grid over the same vertices and vertex fields;
/// hexahedra left out for IBLANK stay out. Throws polyvol::Error for other grids.
Grid split_to_tetrahedra(const Grid& curvilinear);

/// Tetrahedra of a (ni, nj, nk) block, 6 per hexahedron (Kuhn / Freudenthal): every
/// hexahedron is cut around its main diagonal from corner 0 (i, j, k) to corner 6
/// (i+1, j+1, k+1), so every quad is cut along its diagonal from its lowest to its highest
/// (i, j, k) corner and neighbours agree. Positive volumes on a right-handed block; VTK
/// tetra order, 6 per hexahedron in (i fastest) hexahedron order.
CellArrays block_tetrahedra_kuhn(std::array<Index, 3> dims);

/// Tetrahedra of mixed cells (tetrahedron, hexahedron, wedge, pyramid) by the smallest-vertex
/// rule (Dompierre et al. 1999): every quad face is cut along the diagonal through its
/// smallest vertex index, which both cells sharing it see the same way, so the result is
/// conforming. A hexahedron gives 6 tetrahedra when at least one of the three faces away from
/// its smallest vertex V has its diagonal through the corner opposite V (it is cut into two
/// wedges, each split into 3), and 5 when none has (a corner-cut split around a central
/// tetrahedron); no configuration needs a Steiner point. A wedge gives 3, a pyramid 2, a
/// tetrahedron itself. Orientation follows the cell's (VTK order). `parent`, when given,
/// receives the index of the cell each tetrahedron comes from. A polyhedron needs a vertex
/// inside it: the p-th polyhedron's is vertex `first_centre + p` (the caller adds them);
/// each of its faces, fanned from its smallest vertex index (as its neighbour cuts it), is
/// coned to that vertex, which is valid for a cell star-shaped from it (every convex one).
/// Without first_centre a polyhedron is an error.
CellArrays tetrahedra_by_smallest_vertex(const CellArrays& cells, std::vector<Index>* parent = nullptr,
                                         Index first_centre = invalid_index);

enum class HexSplit {
    five,  ///< blocks only: 5 per hexahedron by parity (block_tetrahedra)
    six,   ///< blocks: Kuhn, 6 per hexahedron; unstructured grids: the smallest-vertex rule
};

/// A grid as a tetrahedral grid over the same vertices, with its vertex fields and grid
/// attributes; cell fields are copied to each cell's tetrahedra. HexSplit::five is the
/// function above (blocks only: an unstructured grid is an error suggesting six). Each
/// polyhedron adds one vertex after the grid's, at the mean of its vertices, where vertex
/// fields are the mean of its vertices' values (int32 ones: its first vertex's value).
Grid split_to_tetrahedra(const Grid& grid, HexSplit split);

/// A split with its tetrahedra's volumes checked.
struct CheckedSplit {
    Grid grid;
    HexSplit split = HexSplit::five;
    CellVolumeCheck volumes;               ///< of the tetrahedra kept
    std::optional<CellVolumeCheck> other;  ///< of the other split, when it was tried
};

/// `split` when given; otherwise 5 on blocks and 6 elsewhere, and on a block whose 5 split
/// inverts tetrahedra (warped hexahedra) the 6 split too, keeping the one that inverts fewer
/// (then makes fewer flat; the 5 split on a tie). Why: a split of a warped hexahedron can turn
/// a tetrahedron over where the other split keeps all of them positive.
CheckedSplit split_to_tetrahedra_checked(const Grid& grid, std::optional<HexSplit> split);

}  // namespace polyvol
