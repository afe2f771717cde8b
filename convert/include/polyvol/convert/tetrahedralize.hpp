// SPDX-License-Identifier: MIT
#pragma once
/// Curvilinear blocks split into conforming tetrahedra, without TetGen.
#include <array>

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

}  // namespace polyvol
