// SPDX-License-Identifier: MIT
// Per frame: project every vertex once, then cull faces and set up their triangles.
#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "frame.hpp"

namespace polyvol::render_detail {

namespace {
constexpr Index face_chunk = 8192;  // fixed, so the triangle order never depends on threads
}

void project_vertices(const SceneCache& cache, Frame& frame) {
    frame.vertices.resize(cache.n_vertices);
    const CameraFrame& cam = frame.camera;
    const double guard = guard_pixels * static_cast<double>(subpixel);
    for (const Part& part : cache.parts) {
        const std::size_t n = part.positions.size();
        ProjectedVertex* out = frame.vertices.data() + part.vertex_begin;
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t i = r.begin(); i != r.end(); ++i) {
                const glm::dvec3 d = part.positions[i] - cam.eye;
                const double x = glm::dot(d, cam.right), y = glm::dot(d, cam.up), z = glm::dot(d, cam.forward);
                ProjectedVertex& v = out[i];
                v.depth = static_cast<float>(z);
                v.state = 0;
                // Orthographic rays start on the eye plane; perspective needs a little room.
                const double near = cam.perspective ? 1e-6 * std::max(1.0, std::abs(z)) : 0.0;
                if (!(z > near)) {
                    v.state = 1;
                    v.x = v.y = 0;
                    v.inv_depth = 0.0f;
                    continue;
                }
                const double k = cam.perspective ? 1.0 / z : 1.0;
                const double sx = (0.5 * cam.width + x * k * cam.scale_x) * static_cast<double>(subpixel);
                const double sy = (0.5 * cam.height - y * k * cam.scale_y) * static_cast<double>(subpixel);
                v.inv_depth = static_cast<float>(1.0 / z);
                if (!(std::abs(sx) < guard && std::abs(sy) < guard)) {
                    v.state = 2;
                    v.x = v.y = 0;
                    continue;
                }
                v.x = static_cast<std::int32_t>(std::lround(sx));
                v.y = static_cast<std::int32_t>(std::lround(sy));
            }
        });
    }
}

CullCounts cull_and_setup(const SceneCache& cache, Frame& frame) {
    const Index n_faces = static_cast<Index>(cache.face_part.size());
    const Index n_chunks = (n_faces + face_chunk - 1) / face_chunk;
    frame.chunk_tris.resize(n_chunks);
    frame.chunk_counts.assign(n_chunks, CullCounts{});
    const CameraFrame& cam = frame.camera;
    const bool persp = cam.perspective;
    const std::int64_t W = cam.width, H = cam.height;
    const std::int64_t half = subpixel / 2;
    const bool cell_constant = !cache.face_side_value.empty();

    tbb::parallel_for(tbb::blocked_range<Index>(0, n_chunks, 1), [&](const tbb::blocked_range<Index>& r) {
        for (Index chunk = r.begin(); chunk != r.end(); ++chunk) {
            std::vector<TriSetup>& out = frame.chunk_tris[chunk];
            out.clear();
            CullCounts& cc = frame.chunk_counts[chunk];
            const Index f_end = std::min(n_faces, (chunk + 1) * face_chunk);
            for (Index f = chunk * face_chunk; f < f_end; ++f) {
                if (!cache.face_active[f]) {
                    ++cc.inactive;
                    continue;
                }
                const std::uint16_t part = cache.face_part[f];
                const Part& P = cache.parts[part];
                const std::uint8_t fflags = cache.face_flags[f];
                bool behind = false, outside = true, any = false;
                const std::size_t before = out.size();
                for (Index t = cache.tri_begin[f]; t < cache.tri_begin[f + 1]; ++t) {
                    const auto& tri = cache.tris[t];
                    const ProjectedVertex* v[3] = {&frame.vertices[tri[0]], &frame.vertices[tri[1]],
                                                   &frame.vertices[tri[2]]};
                    if (v[0]->state | v[1]->state | v[2]->state) {
                        if ((v[0]->state | v[1]->state | v[2]->state) & 1) behind = true;
                        continue;
                    }
                    const std::int64_t minx = std::min({v[0]->x, v[1]->x, v[2]->x});
                    const std::int64_t maxx = std::max({v[0]->x, v[1]->x, v[2]->x});
                    const std::int64_t miny = std::min({v[0]->y, v[1]->y, v[2]->y});
                    const std::int64_t maxy = std::max({v[0]->y, v[1]->y, v[2]->y});
                    if (maxx < 0 || maxy < 0 || minx >= W * subpixel || miny >= H * subpixel) continue;
                    outside = false;
                    // Pixel centres (p + 1/2) inside the bounding box.
                    auto ceil_div = [](std::int64_t a, std::int64_t b) { return a >= 0 ? (a + b - 1) / b : -((-a) / b); };
                    auto floor_div = [](std::int64_t a, std::int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); };
                    const std::int64_t px0 = std::max<std::int64_t>(0, ceil_div(minx - half, subpixel));
                    const std::int64_t px1 = std::min<std::int64_t>(W - 1, floor_div(maxx - half, subpixel));
                    const std::int64_t py0 = std::max<std::int64_t>(0, ceil_div(miny - half, subpixel));
                    const std::int64_t py1 = std::min<std::int64_t>(H - 1, floor_div(maxy - half, subpixel));
                    if (px0 > px1 || py0 > py1) continue;
                    const std::int64_t area = (std::int64_t(v[1]->x) - v[0]->x) * (std::int64_t(v[2]->y) - v[0]->y) -
                                              (std::int64_t(v[1]->y) - v[0]->y) * (std::int64_t(v[2]->x) - v[0]->x);
                    if (area == 0) continue;
                    // With y down, a negative area is counter-clockwise as the viewer sees it:
                    // the viewer sees the outside of the face's side-0 cell, so the ray goes
                    // from side 1 into side 0.
                    const bool into_side0 = area < 0;
                    TriSetup s;
                    const int order[3] = {0, into_side0 ? 2 : 1, into_side0 ? 1 : 2};  // make area > 0
                    for (int k = 0; k < 3; ++k) {
                        const ProjectedVertex& pv = *v[order[k]];
                        const float val = cache.vertex_value[tri[order[k]]];
                        s.x[k] = pv.x;
                        s.y[k] = pv.y;
                        s.depth[k] = persp ? pv.inv_depth : pv.depth;
                        s.value[k] = persp ? val * pv.inv_depth : val;
                    }
                    s.part = part;
                    s.flags = 0;
                    s.interpolate = 1;
                    s.front = s.back = 0.0f;
                    if (cell_constant && P.cell_constant) {
                        const auto& sv = cache.face_side_value[f];
                        s.front = into_side0 ? sv[1] : sv[0];
                        s.back = into_side0 ? sv[0] : sv[1];
                        s.interpolate = 0;
                    }
                    if (fflags & face_opaque) {
                        // The ray ends here: `back` carries the shade instead of a scalar.
                        s.flags = frag_opaque;
                        const glm::dvec3 a = P.positions[tri[0] - P.vertex_begin];
                        const glm::dvec3 b = P.positions[tri[1] - P.vertex_begin];
                        const glm::dvec3 c = P.positions[tri[2] - P.vertex_begin];
                        const glm::dvec3 n = glm::cross(b - a, c - a);
                        const double len = glm::length(n);
                        glm::dvec3 view = cam.forward;
                        if (persp) view = glm::normalize((a + b + c) / 3.0 - cam.eye);
                        const double cosang = len > 0.0 ? std::abs(glm::dot(n, view)) / len : 1.0;
                        s.back = static_cast<float>(0.25 + 0.75 * cosang);
                    } else if (fflags & face_boundary) {
                        s.flags = into_side0 ? frag_enter : frag_exit;
                    }
                    s.px0 = static_cast<std::int16_t>(px0);
                    s.px1 = static_cast<std::int16_t>(px1);
                    s.py0 = static_cast<std::int16_t>(py0);
                    s.py1 = static_cast<std::int16_t>(py1);
                    out.push_back(s);
                    any = true;
                }
                if (any) {
                    ++cc.drawn;
                    cc.triangles += out.size() - before;
                } else if (behind) {
                    ++cc.behind;
                } else if (outside) {
                    ++cc.outside;
                } else {
                    ++cc.no_pixel;
                }
            }
        }
    });
    CullCounts total;
    std::size_t n_tris = 0;
    for (const auto& cc : frame.chunk_counts) {
        total.drawn += cc.drawn;
        total.inactive += cc.inactive;
        total.behind += cc.behind;
        total.outside += cc.outside;
        total.no_pixel += cc.no_pixel;
        total.triangles += cc.triangles;
    }
    for (const auto& ct : frame.chunk_tris) n_tris += ct.size();
    frame.tris.resize(n_tris);
    std::size_t at = 0;
    for (const auto& ct : frame.chunk_tris) {
        std::copy(ct.begin(), ct.end(), frame.tris.begin() + static_cast<std::ptrdiff_t>(at));
        at += ct.size();
    }
    return total;
}

}  // namespace polyvol::render_detail
