// SPDX-License-Identifier: MIT
#pragma once
/// Medit / libMeshb meshes: .mesh (ASCII) and .meshb (binary, versions 1 to 4), with their
/// solution files .sol and .solb.
#include <string>

#include "polyvol/convert/mesh_data.hpp"
#include "polyvol/convert/write_options.hpp"
#include "polyvol/mesh/grid.hpp"

namespace polyvol {

/// Reads Tetrahedra, Prisms, Hexahedra and Pyramids (TetrahedraP2 and HexahedraQ2 by their
/// corners) in the file's keyword order; Medit's local vertex order is VTK's (see
/// convert/src/cell_codes.hpp). Vertex and element references become the int32 fields
/// "medit:ref". Surfaces, edges, corners and the like are read past. ASCII or binary is told
/// by the content. `sol_path` (may be empty: then "<stem>.sol" or "<stem>.solb" beside the
/// mesh is used when it exists) gives SolAtVertices (vertex fields) and SolAt<cells> (cell
/// fields, NaN on cells of kinds it does not cover): scalars, vectors, and tensors as
/// components; named by a "# polyvol fields: name(d) vec(v) tag(i)" comment in an ASCII .sol
/// (polyvol writes it; Medit ignores comments), "sol_k" otherwise.
Grid read_medit(const std::string& mesh_path, const std::string& sol_path = "");
/// read_medit without faces (for `polyvol convert`).
MeshData read_medit_data(const std::string& mesh_path, const std::string& sol_path = "");

/// Writes ".mesh" (Encoding::ascii) or ".meshb" (binary, version 2: int32 indices, float64
/// reals) by the path's extension, and, when the grid has fields to write, the solution file
/// beside it (".sol" or ".solb"). Cells go out grouped by type in the order types first
/// appear, so a grid whose types are not contiguous comes back reordered. The int32 fields
/// "medit:ref" become references (0 when missing). Polyhedra are an error.
void write_medit(const MeshView& grid, const std::string& path, const WriteOptions& options = {});

}  // namespace polyvol
