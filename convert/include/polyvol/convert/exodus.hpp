// SPDX-License-Identifier: MIT
#pragma once
/// Exodus II files (.exo .e .ex2; netCDF or netCDF-4), read through Debian's libexodusii.
#include <string>
#include <vector>

#include "polyvol/convert/mesh_data.hpp"

namespace polyvol {

/// Reads the element blocks of one file as one mesh named by the file: TETRA/TET4, HEX/HEX8,
/// WEDGE, PYRAMID (higher-order blocks by their corners, noted) in polyvol's (VTK's) vertex
/// order; blocks of 2D and 1D elements (faces, shells, bars) are skipped, noted on stderr and
/// counted in the attribute "exodus:skipped_elements". The int32 cell property
/// "exodus:block" holds each cell's block id. Nodal and element variables of one time step
/// become vertex and cell properties (element variables are NaN in blocks their truth table
/// leaves out): `time` "latest" or empty takes the last step; a value takes the step of that
/// time (to 1e-6, relative), an error listing the file's times when none has it. The step's
/// time is the attribute "time". Errors name the file and the block or variable.
std::vector<MeshData> read_exodus_meshes(const std::string& path, const std::string& time = {});

}  // namespace polyvol
