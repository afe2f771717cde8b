// SPDX-License-Identifier: MIT
#pragma once
/// An opaque triangle surface of a scene: a body or wall beside the volume grids.
#include <array>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "polyvol/mesh/handles.hpp"
#include "polyvol/mesh/read_counts.hpp"

namespace polyvol {

struct Surface {
    std::string name;
    std::vector<glm::dvec3> positions;            ///< n_points x 3, in the scene's units
    std::vector<std::array<Index, 3>> triangles;  ///< counter-clockwise seen from outside
    glm::dvec3 rgb{0.8, 0.8, 0.8};                ///< display colour, linear 0..1
    ReadCounts read_counts;  ///< what reading it dropped or changed (see read_counts.hpp)

    double area() const;
};

}  // namespace polyvol
