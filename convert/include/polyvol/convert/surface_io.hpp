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
/// OpenMesh's messages (omerr) are captured for the error while reading; those streams are
/// process-wide, so do not read surfaces from several threads at once.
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
/// a grid and of its tetrahedral split agree.
Surface boundary_surface(const Grid& grid);

}  // namespace polyvol
