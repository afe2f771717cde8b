// SPDX-License-Identifier: MIT
#include "polyvol/mesh/surface.hpp"

#include <glm/geometric.hpp>

namespace polyvol {

double Surface::area() const {
    double a = 0.0;
    for (const auto& t : triangles)
        a += 0.5 * glm::length(glm::cross(positions[t[1]] - positions[t[0]], positions[t[2]] - positions[t[0]]));
    return a;
}

}  // namespace polyvol
