// SPDX-License-Identifier: MIT
#include "polyvol/render/camera.hpp"

#include <cmath>
#include <numbers>

#include <glm/geometric.hpp>

#include "polyvol/mesh/error.hpp"

namespace polyvol {

glm::dvec3 CameraFrame::project(const glm::dvec3& p) const {
    const glm::dvec3 d = p - eye;
    const double x = glm::dot(d, right);
    const double y = glm::dot(d, up);
    const double z = glm::dot(d, forward);
    if (perspective) {
        const double inv = 1.0 / z;
        return {0.5 * width + x * inv * scale_x, 0.5 * height - y * inv * scale_y, z};
    }
    return {0.5 * width + x * scale_x, 0.5 * height - y * scale_y, z};
}

void CameraFrame::ray(double px, double py, glm::dvec3& origin, glm::dvec3& direction) const {
    const double x = (px - 0.5 * width) / scale_x;
    const double y = (0.5 * height - py) / scale_y;
    if (perspective) {
        origin = eye;
        direction = glm::normalize(forward + x * right + y * up);
    } else {
        origin = eye + x * right + y * up;
        direction = forward;
    }
}

double CameraFrame::near_ray_offset(const glm::dvec3& direction) const {
    return near / glm::dot(direction, forward);
}

CameraFrame camera_frame(const Camera& c) {
    if (c.width <= 0 || c.height <= 0 || c.width > 16384 || c.height > 16384)
        throw Error("image size must be 1 to 16384 pixels a side");
    CameraFrame f;
    const glm::dvec3 view = c.centre - c.eye;
    const double dist = glm::length(view);
    if (!(dist > 0.0) || !std::isfinite(dist)) throw Error("camera eye and centre coincide");
    f.forward = view / dist;
    glm::dvec3 r = glm::cross(f.forward, c.up);
    if (!(glm::length(r) > 1e-12 * glm::length(c.up))) throw Error("camera up is along the view direction");
    f.right = glm::normalize(r);
    f.up = glm::cross(f.right, f.forward);
    f.eye = c.eye;
    f.width = c.width;
    f.height = c.height;
    f.perspective = c.projection == Projection::perspective;
    if (f.perspective) {
        if (!(c.fov_y_degrees > 0.0 && c.fov_y_degrees < 179.0)) throw Error("field of view must be in (0, 179) degrees");
        const double t = std::tan(0.5 * c.fov_y_degrees * std::numbers::pi / 180.0);
        f.scale_y = 0.5 * c.height / t;
    } else {
        if (!(c.ortho_height > 0.0)) throw Error("orthographic view height must be positive");
        f.scale_y = c.height / c.ortho_height;
    }
    f.scale_x = f.scale_y;  // square pixels
    if (!(c.near_distance >= 0.0) || !std::isfinite(c.near_distance)) throw Error("near distance must be >= 0");
    f.near = c.near_distance;
    if (f.perspective && !(f.near > 0.0)) f.near = 1e-3 * dist;
    return f;
}

Camera orbit_camera(const Bounds& b, double az_deg, double el_deg, double zoom, int width,
                    int height, Projection projection, double fov_y_degrees) {
    if (!(zoom > 0.0)) throw Error("zoom must be positive");
    const double az = az_deg * std::numbers::pi / 180.0;
    const double el = el_deg * std::numbers::pi / 180.0;
    const glm::dvec3 centre = 0.5 * (b.min + b.max);
    double radius = 0.5 * glm::length(b.max - b.min);
    if (!(radius > 0.0)) radius = 1.0;
    const glm::dvec3 dir{std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
    // Up is y, tilted with the elevation so it never runs along the view direction.
    const glm::dvec3 up{-std::sin(el) * std::sin(az), std::cos(el), -std::sin(el) * std::cos(az)};
    Camera c;
    c.projection = projection;
    c.centre = centre;
    c.up = up;
    c.width = width;
    c.height = height;
    const double aspect_min = std::min(width, height) / static_cast<double>(height);
    // The view height that shows the sphere's diameter across the smaller image side.
    const double view_height = 2.0 * radius / zoom / aspect_min;
    if (projection == Projection::perspective) {
        c.fov_y_degrees = fov_y_degrees;
        const double t = std::tan(0.5 * fov_y_degrees * std::numbers::pi / 180.0);
        // The sphere's centre plane shows view_height; the eye stays outside the sphere.
        const double dist = std::max(0.5 * view_height / t, 1.05 * radius + 1e-9);
        c.eye = centre + dir * dist;
    } else {
        c.ortho_height = view_height;
        // Relative to the radius, not a fixed unit: depths are floats measured from the eye,
        // so a 1e-9 grid seen from 1 unit away would have no depth resolution left.
        c.eye = centre + dir * (3.0 * radius);
    }
    return c;
}

std::array<int, 2> parse_image_size(const std::string& text) {
    const auto x = text.find_first_of("xX");
    if (x == std::string::npos) throw Error("image size must be WxH, e.g. 500x500: '" + text + "'");
    try {
        std::size_t n1 = 0, n2 = 0;
        const int w = std::stoi(text.substr(0, x), &n1);
        const int h = std::stoi(text.substr(x + 1), &n2);
        if (n1 != x || n2 != text.size() - x - 1 || w <= 0 || h <= 0 || w > 16384 || h > 16384)
            throw Error("");
        return {w, h};
    } catch (...) {
        throw Error("image size must be WxH with 1..16384 pixels a side: '" + text + "'");
    }
}

}  // namespace polyvol
