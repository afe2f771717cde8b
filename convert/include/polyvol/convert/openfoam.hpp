// SPDX-License-Identifier: MIT
#pragma once
/// OpenFOAM cases (read only): the mesh of constant/polyMesh and the volume fields of one
/// time directory, by our own reader (no VTK: see the README's OpenFOAM section).
#include <optional>
#include <string>
#include <vector>

#include "polyvol/convert/mesh_data.hpp"

namespace polyvol {

/// The case directory a path names: a directory holding constant/polyMesh, a case's
/// system/controlDict, or a marker file ending .foam or .OpenFOAM in the case directory
/// (as ParaView opens cases); std::nullopt when the path is none of these.
std::optional<std::string> openfoam_case_directory(const std::string& path);

/// The names of the case's time directories (those whose name is a number), ascending by value.
std::vector<std::string> openfoam_times(const std::string& case_dir);

/// Reads an OpenFOAM case (any path openfoam_case_directory takes) without faces.
///
/// Mesh: constant/polyMesh/points, faces (faceList, or faceCompactList as binary files have
/// it), owner, neighbour; ASCII or binary (`format binary;`), the label and scalar widths
/// and byte order from the header's `arch "LSB;label=32;scalar=64"`. A file missing there
/// but present with .gz is read gunzipped. Every point is a vertex, in file order; cell c is
/// the file's cell c. A cell's faces (the owner's as listed, the neighbour's reversed: OpenFOAM's
/// face normal points out of its owner) must close it: each of its edges met once each way.
/// Cells of 4 triangles, 4 triangles + 1 quad, 2 triangles + 3 quads and 6 quads are made
/// tetrahedra, pyramids, wedges and hexahedra in VTK's order; every other cell is kept as a
/// polyhedron of its faces.
///
/// Fields: of the time directory `time` names ("latest" or empty: the largest; else the one
/// whose name or value is `time`; an error listing the times when none is), every
/// volScalarField (double) and volVectorField (vector) as a cell property named by its
/// object, `uniform` or `nonuniform`, ASCII or binary. Their boundaryField, the boundary
/// patches (constant/polyMesh/boundary), fields of other classes and a time directory's own
/// polyMesh are not read: one note on stderr each, and attributes count them (below).
/// constant/polyMesh/cellZones becomes the int32 cell property "cellZone": the zone's index
/// in the file, -1 outside every zone (a cell in several zones keeps the first, noted).
///
/// Attributes: "time" (the time read; absent when the case has no time directory),
/// "cellZone:<name>" (each zone's index), "openfoam:boundary_patches",
/// "openfoam:fields_not_read" (fields of other classes in the time directory).
///
/// Errors name the file and its line (or byte, in a binary file): truncated files, counts
/// that do not match their lists, face and cell indices out of range, a cell its faces do
/// not close, a missing time.
MeshData read_openfoam_data(const std::string& path, const std::string& time = {});

}  // namespace polyvol
