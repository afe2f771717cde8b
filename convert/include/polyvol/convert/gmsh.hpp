// SPDX-License-Identifier: MIT
#pragma once
/// Gmsh meshes (.msh), MSH 2.2 and 4.1, ASCII and binary (either byte order).
#include <string>

#include "polyvol/convert/mesh_data.hpp"
#include "polyvol/convert/write_options.hpp"
#include "polyvol/mesh/grid.hpp"

namespace polyvol {

/// Reads the volume elements (tetrahedra, hexahedra, prisms, pyramids; second and third
/// order ones by their corners, noted on stderr) in polyvol's (VTK's) vertex order: Gmsh's
/// prisms are renumbered, see convert/src/cell_codes.hpp. Points, lines and surface elements
/// go to MeshData::set_aside (the surface elements by their corners; their $ElementData
/// values are not kept). Every node becomes a vertex, in file order.
/// Cell fields: "gmsh:geometrical" (the elementary entity tag) and "gmsh:physical" (the
/// physical group; in 4.1 the first physical tag of the element's entity; left out when no
/// element has one), both int32. $NodeData and $ElementData views become vertex and cell
/// properties by their name (1 component -> double, 3 -> vector, 9 -> name_0..name_8); a
/// view that leaves out some nodes or elements has NaN there; of several time steps of one
/// view the last is kept. Binary element blocks are read block by block in bulk.
Grid read_gmsh(const std::string& path);
/// The same, without faces (see mesh_data.hpp).
MeshData read_gmsh_data(const std::string& path);

/// Writes MSH 4.1 (options.gmsh_version 41: $Entities, one volume entity per distinct
/// geometrical/physical pair) or 2.2 (tags per element), ASCII or binary. The int32 cell
/// properties "gmsh:physical" and "gmsh:geometrical" become tags (1 and 1 when missing:
/// one physical group, which meshio needs to read the file back); other properties become
/// $NodeData and $ElementData views.
void write_gmsh(const MeshView& grid, const std::string& path, const WriteOptions& options = {});

}  // namespace polyvol
