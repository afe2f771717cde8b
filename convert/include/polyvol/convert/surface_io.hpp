// SPDX-License-Identifier: MIT
#pragma once
/// Triangle surfaces in and out through OpenMesh (OFF, OBJ, PLY, STL), and the boundary
/// surface of a volume grid.
#include <array>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "polyvol/mesh/grid.hpp"
#include "polyvol/mesh/surface.hpp"

namespace polyvol {


/// Reads a surface by its extension (.off .obj .ply .stl, ASCII or binary) with OpenMesh;
/// polygons with more than three corners are split into triangles from their smallest
/// vertex index (quads along the diagonal through it). STL's repeated corners are merged.
/// OpenMesh's messages (omerr) are captured while reading, for the error or, when it read a
/// non-manifold surface (faces kept apart at complex vertices or edges, faces with a
/// repeated corner dropped), for one note on stderr with the counts, also in
/// Surface::read_counts. Those streams are process-wide, so do not read surfaces from
/// several threads at once.
/// Throws polyvol::Error naming the file when it cannot be read or has no triangles.
Surface read_surface(const std::string& path);

/// Writes triangles over positions by the extension (.off .obj .ply .stl; STL and PLY
/// binary when `binary`), through a temporary file renamed into place. Throws
/// polyvol::Error naming the file.
void write_surface(const std::string& path, std::span<const glm::dvec3> positions,
                   std::span<const std::array<Index, 3>> triangles, bool binary = false);

/// True when `path`'s extension is one read_surface() takes (.off is also a tetrahedral
/// volume format: see is_surface_off()).
bool has_surface_extension(const std::string& path);
/// A ".off" file is a surface when its count line has three numbers (vertices faces edges)
/// and the tetrahedral variant (off.hpp) when it has two. Throws polyvol::Error naming the
/// file when it cannot be read.
bool is_surface_off(const std::string& path);

/// The boundary faces of a grid as triangles, oriented outward (counter-clockwise seen from
/// outside the grid), over the grid's boundary vertices only (renumbered in ascending
/// order). A quad is split along the diagonal through its smallest grid vertex index, a
/// larger polygon fanned from that vertex, as the tetrahedral split does, so the surface of
/// a grid and of its tetrahedral split agree. Coincident points are merged as below.
Surface boundary_surface(const Grid& grid);

/// What boundary_surface merged: coincident boundary points made one, and the faces then
/// listed twice (inner walls between blocks or partitions) left out.
struct BoundaryMerge {
    std::size_t points = 0;     ///< points made one with an earlier coincident point
    std::size_t faces = 0;      ///< faces left out as listed twice (inner walls)
    std::size_t collapsed = 0;  ///< faces left out with fewer than 3 distinct corners
};
/// The outer boundary of several grids as one closed surface: each grid's boundary faces,
/// with coincident boundary points (equal positions: blocks of a multi-block, partitions
/// that repeat their interface nodes, grids whose points were never merged) made one, the
/// first of them, and a face that two grids, or two sides of an unmerged interface, both
/// list left out. Faces that meet without sharing their points (hanging nodes, non-matching
/// interfaces) are not detected: the surface then keeps those walls. Faces whose corners
/// merge (a collapsed axis) lose the repeated corners, or go with fewer than three.
Surface boundary_surface(std::span<const Grid> grids, BoundaryMerge* merge = nullptr);

}  // namespace polyvol
