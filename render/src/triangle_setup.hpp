// SPDX-License-Identifier: MIT
#pragma once
/// Setting a triangle up for the rasteriser, shared by the cull pass (projection.cpp) and
/// the tile pass (rasterize.cpp), which sets up again each face it was not given set up: the
/// same arithmetic in both, so they decide alike.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <glm/geometric.hpp>

#include "frame.hpp"

namespace polyvol::render_detail {

/// What a triangle needs on screen.
struct ScreenVertex {
    std::int32_t x, y;
    float depth, inv_depth, value;
};

/// The face-level attributes of a triangle.
struct TriangleKind {
    std::uint16_t part = 0;
    std::uint8_t face_flags = 0;  // FaceFlag bits
    bool cap = false;             // enters its grid whatever its orientation
    bool cell_constant = false;
    std::uint8_t clear_sides = 0;  // bit s: the cell on side s is empty (Frame::face_clear); caps: bit 0
    std::array<float, 2> side_value{0.0f, 0.0f};  // cell-constant values, sides 0 and 1
    float shade = 0.0f;                           // opaque faces
};

enum class SetupResult { drawn, outside, no_pixel };

/// The pixel centres a screen triangle's bounding box holds (clamped to the image), and
/// whether it draws: `orientation` (+1 / -1) is the sign its screen area must have (a clipped
/// piece keeps its face's; snapping may flip a sliver, which is dropped); 0 takes either.
/// The cull pass of a face set up again per tile needs only this; setup_triangle builds on it,
/// so both decide alike.
struct TriangleCover {
    SetupResult result = SetupResult::outside;
    std::int64_t area = 0;  // twice the screen area, subpixels squared
    std::int16_t px0 = 0, px1 = 0, py0 = 0, py1 = 0;
};

inline TriangleCover triangle_cover(const ScreenVertex* v[3], int orientation, const CameraFrame& cam) {
    TriangleCover c;
    const std::int64_t W = cam.width, H = cam.height;
    const std::int64_t half = subpixel / 2;
    const std::int64_t minx = std::min({v[0]->x, v[1]->x, v[2]->x});
    const std::int64_t maxx = std::max({v[0]->x, v[1]->x, v[2]->x});
    const std::int64_t miny = std::min({v[0]->y, v[1]->y, v[2]->y});
    const std::int64_t maxy = std::max({v[0]->y, v[1]->y, v[2]->y});
    if (maxx < 0 || maxy < 0 || minx >= W * subpixel || miny >= H * subpixel) return c;
    // Pixel centres (p + 1/2) inside the bounding box. An arithmetic shift floors (C++20).
    auto floor_div = [](std::int64_t a) { return a >> subpixel_bits; };
    auto ceil_div = [](std::int64_t a) { return (a + subpixel - 1) >> subpixel_bits; };
    const std::int64_t px0 = std::max<std::int64_t>(0, ceil_div(minx - half));
    const std::int64_t px1 = std::min<std::int64_t>(W - 1, floor_div(maxx - half));
    const std::int64_t py0 = std::max<std::int64_t>(0, ceil_div(miny - half));
    const std::int64_t py1 = std::min<std::int64_t>(H - 1, floor_div(maxy - half));
    c.result = SetupResult::no_pixel;
    if (px0 > px1 || py0 > py1) return c;
    c.area = (std::int64_t(v[1]->x) - v[0]->x) * (std::int64_t(v[2]->y) - v[0]->y) -
             (std::int64_t(v[1]->y) - v[0]->y) * (std::int64_t(v[2]->x) - v[0]->x);
    if (c.area == 0 || (orientation > 0 && c.area < 0) || (orientation < 0 && c.area > 0)) return c;
    c.result = SetupResult::drawn;
    c.px0 = static_cast<std::int16_t>(px0);
    c.px1 = static_cast<std::int16_t>(px1);
    c.py0 = static_cast<std::int16_t>(py0);
    c.py1 = static_cast<std::int16_t>(py1);
    return c;
}

/// One screen triangle set up into `s` (see triangle_cover); `s` is written only when drawn.
[[gnu::always_inline]] inline SetupResult setup_triangle(const ScreenVertex* v[3], int orientation,
                                                         const TriangleKind& kind, const CameraFrame& cam,
                                                         TriSetup& s) {
    const TriangleCover cover = triangle_cover(v, orientation, cam);
    if (cover.result != SetupResult::drawn) return cover.result;
    // With y down, a negative area is counter-clockwise as the viewer sees it: the viewer
    // sees the outside of the face's side-0 cell, so the ray goes from side 1 into side 0.
    const bool into_side0 = cover.area < 0;
    const bool persp = cam.perspective;
    const int order[3] = {0, into_side0 ? 2 : 1, into_side0 ? 1 : 2};  // make area > 0
    for (int k = 0; k < 3; ++k) {
        const ScreenVertex& pv = *v[order[k]];
        s.x[k] = pv.x;
        s.y[k] = pv.y;
        s.depth[k] = persp ? pv.inv_depth : pv.depth;
        s.value[k] = persp ? pv.value * pv.inv_depth : pv.value;
    }
    s.part = kind.part;
    s.flags = 0;
    s.interpolate = 1;
    s.front = s.back = 0.0f;
    if (kind.cap) {
        s.flags = frag_enter | ((kind.clear_sides & 1) ? frag_clear_behind : 0);
    } else {
        if (kind.cell_constant) {
            s.front = into_side0 ? kind.side_value[1] : kind.side_value[0];
            s.back = into_side0 ? kind.side_value[0] : kind.side_value[1];
            s.interpolate = 0;
        }
        if (kind.face_flags & face_opaque) {
            // The ray ends here: `back` carries the shade instead of a scalar.
            s.flags = frag_opaque;
            s.back = kind.shade;
        } else if (kind.face_flags & face_boundary) {
            s.flags = into_side0 ? frag_enter : frag_exit;
        }
        // The ray goes on into side 0 (into_side0) or side 1.
        if (!(kind.face_flags & face_opaque) && ((kind.clear_sides >> (into_side0 ? 0 : 1)) & 1))
            s.flags |= frag_clear_behind;
    }
    s.px0 = cover.px0;
    s.px1 = cover.px1;
    s.py0 = cover.py0;
    s.py1 = cover.py1;
    return SetupResult::drawn;
}

/// The face-level attributes of face f's triangles (the shade of an opaque face is per
/// triangle: opaque_shade).
inline TriangleKind face_kind(const SceneCache& cache, const std::uint8_t* face_clear, Index f) {
    TriangleKind kind;
    kind.part = cache.face_part[f];
    kind.face_flags = cache.face_flags[f];
    if (face_clear) kind.clear_sides = face_clear[f];
    kind.cell_constant = !cache.face_side_value.empty() && cache.parts[kind.part].cell_constant;
    if (kind.cell_constant) kind.side_value = cache.face_side_value[f];
    return kind;
}

/// The shade of an opaque triangle: by the angle between its normal and the view.
inline float opaque_shade(const Part& P, const std::array<Index, 3>& tri, const CameraFrame& cam) {
    const glm::dvec3 a = P.positions[tri[0] - P.vertex_begin];
    const glm::dvec3 b = P.positions[tri[1] - P.vertex_begin];
    const glm::dvec3 c = P.positions[tri[2] - P.vertex_begin];
    const glm::dvec3 n = glm::cross(b - a, c - a);
    const double len = glm::length(n);
    glm::dvec3 view = cam.forward;
    if (cam.perspective) view = glm::normalize((a + b + c) / 3.0 - cam.eye);
    const double cosang = len > 0.0 ? std::abs(glm::dot(n, view)) / len : 1.0;
    return static_cast<float>(0.25 + 0.75 * cosang);
}

inline ScreenVertex projected_screen_vertex(const ProjectedVertex& v, float value) {
    return {v.x, v.y, v.depth, v.inv_depth, value};
}

/// A triangle's projected vertices and what their states say.
struct ProjectedTriangle {
    const ProjectedVertex* v[3];
    unsigned states;  // VertexState bits of the three
    bool behind;      // all three behind the near plane
};

inline ProjectedTriangle projected_triangle(const Frame& frame, const std::array<Index, 3>& tri) {
    ProjectedTriangle p{{&frame.vertices[tri[0]], &frame.vertices[tri[1]], &frame.vertices[tri[2]]}, 0, false};
    p.states = p.v[0]->state | p.v[1]->state | p.v[2]->state;
    p.behind = p.v[0]->state == vertex_behind && p.v[1]->state == vertex_behind && p.v[2]->state == vertex_behind;
    return p;
}

/// setup_triangle of a projected triangle with no vertex behind or beyond the guard band.
[[gnu::always_inline]] inline SetupResult setup_projected(const ProjectedTriangle& pt, const TriangleKind& kind,
                                                          const CameraFrame& cam, TriSetup& s) {
    const ScreenVertex sv[3] = {projected_screen_vertex(*pt.v[0], pt.v[0]->value),
                                projected_screen_vertex(*pt.v[1], pt.v[1]->value),
                                projected_screen_vertex(*pt.v[2], pt.v[2]->value)};
    const ScreenVertex* svp[3] = {&sv[0], &sv[1], &sv[2]};
    return setup_triangle(svp, 0, kind, cam, s);
}

/// Face f's triangles set up and handed to draw(const TriSetup&) one at a time, as the cull
/// pass sets them up: for a face item (Frame::chunk_items without extra_bit), whose every
/// triangle is behind the near plane or needs no clipping (cover_face). The set-up stays in
/// registers and on the stack: no list is written and read back.
template <class Draw>
inline void for_each_face_triangle(const SceneCache& cache, const Frame& frame, Index f, Draw&& draw) {
    const CameraFrame& cam = frame.camera;
    TriangleKind kind = face_kind(cache, frame.face_clear_used, f);
    const Part& P = cache.parts[kind.part];
    for (Index t = cache.first_tri(f); t < cache.end_tri(f); ++t) {
        const auto& tri = cache.tris[t];
        const ProjectedTriangle pt = projected_triangle(frame, tri);
        if (pt.states != vertex_ok) continue;  // behind the near plane (a face item is never clipped)
        if (kind.face_flags & face_opaque) kind.shade = opaque_shade(P, tri, cam);
        TriSetup s;
        if (setup_projected(pt, kind, cam, s) == SetupResult::drawn) draw(s);
    }
}

}  // namespace polyvol::render_detail
