// SPDX-License-Identifier: MIT
#pragma once
/// Cameras. World axes are the grid's; the image has row 0 at the top and pixel (x, y) has
/// its centre at (x + 0.5, y + 0.5). The camera looks from `eye` towards `centre`; `up`
/// is straightened to be perpendicular to the view direction.
#include <array>
#include <string>

#include <glm/vec3.hpp>

#include "polyvol/mesh/grid.hpp"

namespace polyvol {

enum class Projection { orthographic, perspective };

struct Camera {
    Projection projection = Projection::orthographic;
    glm::dvec3 eye{0.0, 0.0, 1.0};
    glm::dvec3 centre{0.0};
    glm::dvec3 up{0.0, 1.0, 0.0};
    /// Perspective: vertical field of view, degrees.
    double fov_y_degrees = 30.0;
    /// Orthographic: height of the view in grid units (the width follows the aspect).
    double ortho_height = 2.0;
    /// Rays start on the near plane, this far in front of the eye along the view direction
    /// (grid units); faces crossing it are clipped there. Perspective needs it positive and
    /// takes 1e-3 of the eye-centre distance when it is 0; orthographic rays start on the
    /// plane through the eye when it is 0.
    double near_distance = 0.0;
    int width = 500;
    int height = 500;
};

/// The camera's frame: unit right, up and forward vectors (right-handed: right x up =
/// -forward) and the image-plane scales.
struct CameraFrame {
    glm::dvec3 eye{0.0};
    glm::dvec3 right{1.0, 0.0, 0.0};
    glm::dvec3 up{0.0, 1.0, 0.0};
    glm::dvec3 forward{0.0, 0.0, -1.0};
    bool perspective = false;
    /// Pixels per grid unit (orthographic) or per unit of x/z (perspective).
    double scale_x = 1.0;
    double scale_y = 1.0;
    int width = 0;
    int height = 0;
    /// Distance of the near plane from the eye along `forward` (grid units): rays start there.
    double near = 0.0;

    /// Screen position (pixels, x right, y down) and depth along `forward` of a point.
    /// Perspective depth <= 0 means the point is behind the eye.
    glm::dvec3 project(const glm::dvec3& p) const;
    /// The ray through a point of the image (pixels): origin and unit direction. Orthographic
    /// origins are on the plane through `eye` perpendicular to `forward`; either way the ray
    /// starts where it meets the near plane, origin + direction * near_ray_offset(direction).
    void ray(double px, double py, glm::dvec3& origin, glm::dvec3& direction) const;
    /// The distance along a ray of unit `direction` from its origin to the near plane.
    double near_ray_offset(const glm::dvec3& direction) const;
};

/// Throws polyvol::Error for a degenerate camera (eye at centre, up along the view, bad size).
CameraFrame camera_frame(const Camera& camera);

/// A view around a box's centre. The eye direction, from the centre, is
///   (cos(el) sin(az), sin(el), cos(el) cos(az))   with y up,
/// so azimuth 0, elevation 0 looks along -z (ParaView's default), azimuth 90 along -x and
/// elevation 90 straight down -y (up then becomes -z). `zoom` 1 fits the bounding sphere
/// in the smaller image side; 2 shows half as much. Perspective keeps the same framing at
/// the sphere's centre plane.
Camera orbit_camera(const Bounds& bounds, double azimuth_degrees, double elevation_degrees,
                    double zoom, int width, int height, Projection projection = Projection::orthographic,
                    double fov_y_degrees = 30.0);

/// Parses "WxH" (e.g. "500x500"). Throws polyvol::Error.
std::array<int, 2> parse_image_size(const std::string& text);

}  // namespace polyvol
