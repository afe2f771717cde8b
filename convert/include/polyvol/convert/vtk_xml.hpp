// SPDX-License-Identifier: MIT
#pragma once
/// VTK XML files: .vtu (unstructured grid), .vts (structured grid) and .vtm (multi-block).
#include <span>
#include <string>
#include <vector>

#include "polyvol/convert/mesh_data.hpp"
#include "polyvol/convert/write_options.hpp"
#include "polyvol/mesh/grid.hpp"
#include "polyvol/mesh/surface.hpp"

namespace polyvol {

/// Reads a .vtu or .vts file (by its VTKFile type). Data may be ascii, inline base64 or
/// appended (raw or base64), uncompressed or zlib-compressed, with UInt32 or UInt64 headers,
/// either byte order; connectivity of any integer type. Several <Piece>s are joined into
/// one grid (fields kept when every piece has them). Cell types, and cells below volume,
/// as for VTK legacy files.
/// Errors name the file and the line of the element at fault, or the byte offset of bad
/// appended data.
Grid read_vtk_xml(const std::string& path);
/// The same, without faces (see mesh_data.hpp).
MeshData read_vtk_xml_data(const std::string& path);

/// Reads a .vtp (PolyData) file as a surface: polygons fanned into triangles, triangle
/// strips split; vertex and line cells and the point and cell arrays are not kept (noted).
Surface read_vtp(const std::string& path);

/// Reads a .vtm multi-block file: every DataSet it names (.vtu, .vts, .vtk legacy; paths
/// relative to the .vtm), nested blocks flattened in document order; a grid is named by its
/// DataSet's name attribute, or its file's stem. PolyData blocks (.vtp) are surfaces, put in
/// `surfaces`; without it they are named in a note as not read.
std::vector<Grid> read_vtm(const std::string& path, std::vector<Surface>* surfaces = nullptr);
std::vector<MeshData> read_vtm_data(const std::string& path, std::vector<Surface>* surfaces = nullptr);

/// Writes an unstructured grid as .vtu (a curvilinear block as hexahedra): Float64 points
/// and fields, Int32 integer fields, Int32 connectivity and offsets (Int64 when the counts
/// need it), UInt8 types. zlib blocks are compressed in parallel.
void write_vtu(const MeshView& grid, const std::string& path, const WriteOptions& options = {});

/// Writes a curvilinear block with all its cells as .vts; other grids are an error.
void write_vts(const MeshView& grid, const std::string& path, const WriteOptions& options = {});

/// Writes a .vtm naming one file per grid, written into the directory "<stem>/" beside it
/// (.vts for complete curvilinear blocks, .vtu otherwise), then one .vtp (PolyData
/// triangles) per surface.
void write_vtm(std::span<const Grid> grids, const std::string& path, const WriteOptions& options = {},
               std::span<const Surface> surfaces = {});
void write_vtm(std::span<const MeshView> grids, const std::string& path, const WriteOptions& options = {},
               std::span<const Surface> surfaces = {});

}  // namespace polyvol
