// SPDX-License-Identifier: MIT
#pragma once
/// Tetrahedral meshes from TetGen, run in the separate helper executable `polyvol-tetgen`
/// (TetGen is AGPL-3.0 and may exit() or run very long; polyvol never links it). The
/// wrapper is three testable steps, as libigl's: ours -> request (make_*_request), run the
/// helper (run_tetgen_helper), response -> Grid (grid_from_tetgen_response).
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "polyvol/convert/polydata.hpp"
#include "polyvol/convert/surface_io.hpp"
#include "polyvol/convert/tetgen_wire.hpp"
#include "polyvol/mesh/grid.hpp"

namespace polyvol {

struct TetgenOptions {
    /// Quality bound: largest radius-edge ratio of a tetrahedron (TetGen -q); 0 = no quality
    /// refinement. TetGen's own default when -q is given is 2.0; below about 1.1 it may not end.
    double max_radius_edge = 0.0;
    /// Smallest dihedral angle in degrees that the quality refinement aims for (the second
    /// value of -q); 0 = TetGen's default. Only with max_radius_edge > 0.
    double min_dihedral_degrees = 0.0;
    /// Largest tetrahedron volume (TetGen -a), in the input's units cubed; 0 = no bound.
    double max_volume = 0.0;
    /// Wall-clock limit for the helper in seconds; 0 = none. The helper is killed at the limit.
    double time_limit_seconds = 0.0;
    /// Keep TetGen's progress messages out of the log (-Q).
    bool quiet = true;
    /// Path of polyvol-tetgen; empty = $POLYVOL_TETGEN, else beside the running program,
    /// else the build tree's copy (see find_tetgen_helper()).
    std::string helper;
};

/// TetGen's switch string for these options. `surface`: the input is a closed surface
/// (piecewise linear complex, -p). Always 0-based indices (-z). Examples:
///   {}                                 -> "zQ"
///   surface, max_radius_edge 1.5       -> "pzQq1.5"
///   surface, max_radius_edge 1.414, dihedral 18, max_volume 0.01, quiet false -> "pzq1.414/18a0.01"
/// Numbers are printed in the shortest fixed notation that reads back exactly (TetGen's
/// parser takes no exponents). Throws polyvol::Error on a negative or non-finite value, a
/// dihedral angle without a radius-edge bound, a radius-edge bound not above 1, or a quality
/// or volume bound for a point set (TetGen 1.5 then deletes every tetrahedron as exterior,
/// or aborts: it refines only inside a closed surface).
std::string tetgen_switches(const TetgenOptions& options, bool surface);

/// The helper's path: options.helper, else $POLYVOL_TETGEN (which, when set, must name an
/// executable), else polyvol-tetgen beside the running executable, else the path CMake
/// configured for the build tree. Throws polyvol::Error saying where it looked.
std::string find_tetgen_helper(const TetgenOptions& options);

/// Step 1: a Delaunay request. points: n x 3; values: each one value per point, carried
/// through TetGen as point attributes. Throws polyvol::Error on fewer than 4 points, a
/// values array of the wrong length, a non-finite coordinate, or two equal points (named).
tetgen_wire::Message make_delaunay_request(std::span<const glm::dvec3> points,
                                           std::span<const PointScalars> values,
                                           const TetgenOptions& options);
/// Step 1: a closed-surface request (-p). Throws polyvol::Error on an empty surface or an
/// index out of range.
tetgen_wire::Message make_surface_request(const Surface& surface, const TetgenOptions& options);

/// Step 2: runs the helper on a request (files in a private temporary directory), enforcing
/// options.time_limit_seconds. Every failure is a polyvol::Error: helper missing or not
/// executable, killed by a signal, timed out, a non-zero exit code (with its meaning and the
/// end of the helper's messages), or a malformed response.
tetgen_wire::Message run_tetgen_helper(const tetgen_wire::Message& request, const TetgenOptions& options);

/// Step 3: a tetrahedral Grid from a response; attribute k becomes the vertex field
/// value_names[k]. Tetrahedra are turned (vertices 1 and 2 swapped) to VTK's positive
/// orientation. Throws polyvol::Error when the response does not fit value_names.
Grid grid_from_tetgen_response(const tetgen_wire::Message& response, std::string name,
                               std::span<const std::string> value_names);

/// The three steps: Delaunay tetrahedralization of a point set, values carried exactly at the
/// input points. With a quality or volume bound, a second run refines inside the convex hull
/// (the first mesh's boundary, as a closed surface with every point inside it): the input
/// points stay first, in order, with their values; values at the points TetGen adds are
/// interpolated linearly in the first (Delaunay) mesh, since TetGen 1.5 leaves them 0. The
/// time limit covers both runs.
Grid delaunay_tetrahedralize(std::span<const glm::dvec3> points, std::span<const PointScalars> values,
                             const TetgenOptions& options = {}, std::string name = "delaunay");

/// The three steps: a (quality) tetrahedral mesh of the inside of a closed triangle surface.
Grid tetrahedralize_surface(const Surface& surface, const TetgenOptions& options = {},
                            std::string name = "surface");

}  // namespace polyvol
