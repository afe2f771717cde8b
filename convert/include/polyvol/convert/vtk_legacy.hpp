// SPDX-License-Identifier: MIT
#pragma once
/// VTK legacy files (.vtk), ASCII and BINARY (big-endian), versions 2.0 to 5.1.
#include <string>

#include "polyvol/convert/mesh_data.hpp"
#include "polyvol/convert/write_options.hpp"
#include "polyvol/mesh/grid.hpp"
#include "polyvol/mesh/surface.hpp"

namespace polyvol {

/// Reads an UNSTRUCTURED_GRID (tetra 10, hexahedron 12, wedge 13, pyramid 14, polyhedron 42;
/// quadratic 24-27, 29, 32 by their corners, with a note on stderr; linear ones that list
/// their higher-order points too, by their corners) or a STRUCTURED_GRID (a
/// curvilinear block; an int point field "iblank" blanks points as PLOT3D's IBLANK does).
/// POINT_DATA and CELL_DATA SCALARS, VECTORS, NORMALS and FIELD arrays become vertex and cell
/// properties; a one-value FIELD array outside them (e.g. TIME) a grid attribute. The grid is
/// named after the file's stem. Throws polyvol::Error with the file and its line (ASCII) or
/// byte offset (BINARY).
/// Cells below volume (1-9, 21-23, 28, 34, 35) go to MeshData::set_aside, which
/// load_scene and load_meshes make a surface and notes of; read_vtk_legacy leaves them out.
Grid read_vtk_legacy(const std::string& path);
/// The same, without faces (see mesh_data.hpp).
MeshData read_vtk_legacy_data(const std::string& path);

/// Reads a POLYDATA file as an opaque surface of a scene, named after the file's stem:
/// POLYGONS split into triangles from their smallest vertex index (as read_surface does),
/// TRIANGLE_STRIPS into their triangles; VERTICES, LINES and the data sections are read
/// past. ASCII or BINARY, versions 2.0 to 5.1 (OFFSETS/CONNECTIVITY). Throws polyvol::Error
/// with the file and line or byte offset.
Surface read_vtk_polydata(const std::string& path);
/// Whether a .vtk file's DATASET is POLYDATA (a surface rather than a volume mesh).
bool is_vtk_polydata(const std::string& path);

/// Writes version 3.0 (read by every VTK since 4): curvilinear blocks with all their cells
/// as STRUCTURED_GRID, everything else as UNSTRUCTURED_GRID. Doubles are written as double
/// (ASCII in the shortest form that reads back exactly), int32 properties as int.
/// Encoding::compressed writes BINARY.
void write_vtk_legacy(const MeshView& grid, const std::string& path, const WriteOptions& options = {});

}  // namespace polyvol
