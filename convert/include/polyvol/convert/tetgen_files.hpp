// SPDX-License-Identifier: MIT
#pragma once
/// TetGen's mesh files: .node (points with attributes and markers), .ele (tetrahedra with
/// attributes), .face (boundary triangles with markers).
#include <string>

#include "polyvol/convert/mesh_data.hpp"
#include "polyvol/convert/write_options.hpp"
#include "polyvol/mesh/grid.hpp"

namespace polyvol {

/// Reads "<base>.node" and "<base>.ele" (and "<base>.face" when it exists), where `path` is
/// any of the three. Indices may start at 0 or 1 (the first node's number says which).
/// Node attributes become vertex fields and element attributes cell fields, named by a
/// "# polyvol attributes: name(d) vec(v) tag(i)" comment when the file has one (polyvol writes
/// it; TetGen ignores comments), "attribute_k" otherwise; boundary markers become the int32
/// vertex field "tetgen:marker" and the face property "tetgen:boundary_marker". Second-order
/// tetrahedra (10 nodes) are read by their corners.
Grid read_tetgen(const std::string& path);

/// Writes "<base>.node" and "<base>.ele" for a tetrahedral grid (other cells are an error),
/// numbered from 1; vertex fields as node attributes, cell fields as element attributes
/// (vectors as three), named in the comment described above. `path` is the .node or .ele.
void write_tetgen(const MeshView& grid, const std::string& path, const WriteOptions& options = {});

}  // namespace polyvol
