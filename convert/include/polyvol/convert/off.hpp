// SPDX-License-Identifier: MIT
#pragma once
/// Tetrahedral ".off" files of the unstructured volume-rendering literature (the data sets
/// distributed with Callahan et al.'s HAVS and Silva's tetrahedral renderers: spx, blunt fin,
/// combustion chamber, ...). Read only.
#include <string>

#include "polyvol/convert/mesh_data.hpp"
#include "polyvol/mesh/grid.hpp"

namespace polyvol {

/// The variant read: an optional first line "OFF" (or "TOFF"), then "<vertices> <tetrahedra>",
/// one line per vertex "x y z [s0 s1 ...]", one line per tetrahedron "a b c d" (0-based; a
/// leading "4" before the four indices is accepted). A vertex's values after x y z become the
/// vertex field "scalar" (one value) or "s0", "s1", ... The files do not agree on orientation:
/// tetrahedra of negative volume are turned over (vertices 1 and 2 swapped), counted on stderr.
Grid read_off_tetrahedra(const std::string& path);
/// read_off_tetrahedra without faces (for `polyvol convert`).
MeshData read_off_tetrahedra_data(const std::string& path);

}  // namespace polyvol
