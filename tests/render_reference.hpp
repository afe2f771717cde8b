// SPDX-License-Identifier: MIT
#pragma once
/// Test-only reference for the renderer: a slow ray marcher that shares nothing with the
/// fast renderer's geometry code. Per pixel it intersects its ray (from the eye, or from the
/// orthographic eye plane, forward only) with every tetrahedron
/// (barycentric coordinates along the ray), steps finely along the ray, interpolates the
/// field inside the tetrahedron holding each sample, combines overlapping grids, and
/// integrates emission-absorption numerically (midpoint rule, exact per step for constant
/// coefficients). Also: small hand-made grids for the render tests.
#include <array>
#include <functional>
#include <vector>

#include <glm/vec3.hpp>

#include "polyvol/mesh/grid.hpp"
#include "polyvol/render.hpp"

namespace polyvol::test {

struct ReferenceGrid {
    const Grid* grid = nullptr;       ///< tetrahedral
    std::vector<double> values;       ///< per vertex
    int priority = 0;
};

struct ReferenceScene {
    std::vector<ReferenceGrid> grids;
    /// Opaque triangles and their colour (walls, surfaces).
    std::vector<std::array<glm::dvec3, 3>> opaque;
    std::vector<glm::dvec3> opaque_rgb;
};

struct ReferenceOptions {
    OverlapRule overlap = OverlapRule::average;
    int steps = 3000;  ///< samples over the longest ray through the scene's bounding box
    glm::dvec3 background{0.0};
};

Image reference_render(const ReferenceScene& scene, const Camera& camera, const TransferFunction& tf,
                       const ReferenceOptions& options = {});
XrayImage reference_xray(const ReferenceScene& scene, const Camera& camera, const XrayRamp& ramp,
                         const ReferenceOptions& options = {});

/// A curvilinear block of dims points spanning [lo, hi], interior points moved by up to
/// `jitter` of a cell in a fixed pseudo-random way, with vertex field "density" = f(x).
Grid make_block(std::array<Index, 3> dims, glm::dvec3 lo, glm::dvec3 hi, double jitter,
                const std::function<double(const glm::dvec3&)>& f, std::vector<std::int32_t> iblank = {});

/// The boundary quads of a block face (e.g. axis 2, index 0 for k = 1), as triangles.
std::vector<std::array<glm::dvec3, 3>> block_face_triangles(const Grid& block, int axis, Index index);

}  // namespace polyvol::test
