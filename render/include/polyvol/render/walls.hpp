// SPDX-License-Identifier: MIT
#pragma once
/// Opaque surfaces: grid walls picked by the user, and surface meshes beside the grids.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "polyvol/mesh/grid.hpp"
#include "polyvol/mesh/surface.hpp"

namespace polyvol {

/// One flag per face of a curvilinear block (1 = opaque wall) marking the boundary faces
/// on one block face, named as in PLOT3D with 1-based indices: "k=1", "i=40", "j=max",
/// "kmax" and "kmin" are accepted. Throws polyvol::Error for an unstructured grid or a
/// spec that names no block face.
std::vector<std::uint8_t> block_wall_faces(const Grid& grid, const std::string& spec);

}  // namespace polyvol
