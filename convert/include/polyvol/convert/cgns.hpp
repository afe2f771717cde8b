// SPDX-License-Identifier: MIT
#pragma once
/// CGNS files (.cgns, HDF5 or ADF), through the CGNS library (Debian libcgns-dev).
#include <span>
#include <string>
#include <vector>

#include "polyvol/convert/mesh_data.hpp"
#include "polyvol/convert/write_options.hpp"

namespace polyvol {

/// Reads every 3D zone of every base, one mesh each, named by the zone (by "base/zone" when
/// the file has several bases).
/// - Structured zones become curvilinear blocks; a vertex FlowSolution field "Iblank" is
///   their "iblank" vertex property (0 blanks the cells around a point, as PLOT3D's IBLANK);
///   so is an "Iblank" array of a Vertex ZoneSubRegion (PointRange or PointList), which
///   overrides it at its points. Other subregions and OversetHoles are noted, not read.
/// - Unstructured zones: element sections of TETRA_4, PYRA_5, PENTA_6, HEXA_8 (higher-order
///   ones by their corners, noted), MIXED and NGON_n + NFACE_n (polyhedra), in element
///   number order; 2D and 1D elements (boundary faces, edges) are skipped, noted on stderr
///   and counted in the attribute "cgns:skipped_boundary_elements".
/// - FlowSolution fields at Vertex and CellCenter become vertex and cell properties; SIDS
///   names become polyvol's (Density -> density, MomentumX/Y/Z -> momentum, ...), other
///   X/Y/Z triples become vectors by their common prefix. Other locations are noted.
/// Errors (polyvol::Error) name the file and the base, zone, section or field at fault.
std::vector<MeshData> read_cgns_meshes(const std::string& path);

/// Writes every mesh as a zone of one base (HDF5): complete (or IBLANKed) curvilinear blocks
/// as structured zones with an Integer "Iblank" vertex field; the others as unstructured
/// zones with one element section (of the one type, or MIXED), polyhedra as NGON_n + NFACE_n
/// after it (cell fields follow that order: other cells first, then the polyhedra). Fields
/// go to FlowSolution (Vertex) and FlowSolutionCell (CellCenter). Through a temporary
/// file renamed into place.
void write_cgns(std::span<const MeshView> meshes, const std::string& path, const WriteOptions& options = {});

}  // namespace polyvol
