// SPDX-License-Identifier: MIT
#pragma once
/// Internal to convert/: surface files checked to their end before OpenMesh reads them, so a
/// cut file is an error naming where it ends (OpenMesh reads a cut ASCII STL partly, says
/// "no faces" of a cut binary one, and names no offset in PLY).
#include <string>

namespace polyvol::detail {

/// ASCII STL: every facet whole (normal, outer loop, three vertices, endloop, endfacet) up
/// to "endsolid", or an error at the line; binary STL: the 84 + 50 n bytes its header
/// counts, or an error at the byte of the first cut triangle.
void check_stl(const std::string& path);

/// A PLY body (after a header check_ply_header passed) holds every element its header
/// counts: an error at the line (ASCII) or the byte (binary) of the element that is cut.
void check_ply_body(const std::string& path);

}  // namespace polyvol::detail
