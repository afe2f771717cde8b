// SPDX-License-Identifier: MIT
#pragma once
/// VTK legacy files (.vtk), ASCII and BINARY (big-endian), versions 2.0 to 5.1.
#include <string>

#include "polyvol/convert/write_options.hpp"
#include "polyvol/mesh/grid.hpp"

namespace polyvol {

/// Reads an UNSTRUCTURED_GRID (tetra 10, hexahedron 12, wedge 13, pyramid 14, polyhedron 42;
/// quadratic 24-27, 29, 32 by their corners, with a note on stderr) or a STRUCTURED_GRID (a
/// curvilinear block; an int point field "iblank" blanks points as PLOT3D's IBLANK does).
/// POINT_DATA and CELL_DATA SCALARS, VECTORS, NORMALS and FIELD arrays become vertex and cell
/// properties; a one-value FIELD array outside them (e.g. TIME) a grid attribute. The grid is
/// named after the file's stem. Throws polyvol::Error with the file and its line (ASCII) or
/// byte offset (BINARY).
Grid read_vtk_legacy(const std::string& path);

/// Writes version 3.0 (read by every VTK since 4): curvilinear blocks with all their cells
/// as STRUCTURED_GRID, everything else as UNSTRUCTURED_GRID. Doubles are written as double
/// (ASCII in the shortest form that reads back exactly), int32 properties as int.
/// Encoding::compressed writes BINARY.
void write_vtk_legacy(const Grid& grid, const std::string& path, const WriteOptions& options = {});

}  // namespace polyvol
