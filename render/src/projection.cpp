// SPDX-License-Identifier: MIT
// Per frame: project every vertex once, then cull faces and set up their triangles. Faces
// crossing the near plane or the guard band are clipped (in camera space, values
// interpolated exactly along the clipped edges), and a grid the near plane cuts gets caps:
// the cross-sections of its cut cells, which enter the grid on the near plane, so rays from
// an eye inside a grid start inside it with the scalar of the near plane.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <span>

#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "frame.hpp"
#include "triangle_setup.hpp"
#include "polyvol/mesh/huge_pages.hpp"

namespace polyvol::render_detail {

namespace {

constexpr Index face_chunk = 8192;  // fixed, so the triangle order never depends on threads
constexpr Index cell_chunk = 8192;
// Few bin groups: their per-tile counters are groups x tiles words (a 4000 x 4000 image has
// 62,500 tiles).
constexpr Index max_bin_groups = 32;
// Clipping keeps screen coordinates within half the guard band, so clip points rounded to
// the subpixel grid stay well inside it.
constexpr double clip_guard_pixels = 0.5 * guard_pixels;
constexpr int max_clip_vertices = 16;  // a triangle clipped by 5 planes has at most 8

/// A point in camera space (x right, y up, z along forward; grid units) with its value.
struct CameraPoint {
    double x, y, z, value;
    Index vertex;  // the global vertex it is, or invalid_index for a clip point
};

inline CameraPoint camera_point(const CameraFrame& cam, const glm::dvec3& p, double value, Index vertex) {
    const glm::dvec3 d = p - cam.eye;
    return {glm::dot(d, cam.right), glm::dot(d, cam.up), glm::dot(d, cam.forward), value, vertex};
}

/// Screen position in subpixels, unrounded. project_vertices and the clipper share it, so a
/// vertex and a clip point go through the same arithmetic.
inline void screen_of(const CameraFrame& cam, double x, double y, double z, double& sx, double& sy) {
    const double k = cam.perspective ? 1.0 / z : 1.0;
    sx = (0.5 * cam.width + x * k * cam.scale_x) * static_cast<double>(subpixel);
    sy = (0.5 * cam.height - y * k * cam.scale_y) * static_cast<double>(subpixel);
}

/// The clip planes: 0 the near plane, 1-4 the sides of the (half) guard band. On screen
/// x / w in (x_lo, x_hi) and y / w in (y_lo, y_hi), w = z (perspective) or 1.
struct ClipPlanes {
    double near, x_lo, x_hi, y_lo, y_hi;
    bool perspective;

    explicit ClipPlanes(const CameraFrame& cam)
        : near(cam.near),
          x_lo((-clip_guard_pixels - 0.5 * cam.width) / cam.scale_x),
          x_hi((clip_guard_pixels - 0.5 * cam.width) / cam.scale_x),
          y_lo((0.5 * cam.height - clip_guard_pixels) / cam.scale_y),
          y_hi((0.5 * cam.height + clip_guard_pixels) / cam.scale_y),
          perspective(cam.perspective) {}

    /// >= 0 keeps the point.
    double value(int plane, const CameraPoint& p) const {
        const double w = perspective ? p.z : 1.0;
        switch (plane) {
            case 0: return p.z - near;
            case 1: return x_hi * w - p.x;
            case 2: return p.x - x_lo * w;
            case 3: return y_hi * w - p.y;
            default: return p.y - y_lo * w;
        }
    }
};

/// The point where the edge from `in` (kept) to `out` (clipped) meets the plane. Always
/// interpolated from the kept end, so the two triangles of a shared edge (and a cap built
/// on it) get the same bits.
inline CameraPoint cut(const CameraPoint& in, const CameraPoint& out, double d_in, double d_out) {
    const double t = d_in / (d_in - d_out);
    return {in.x + (out.x - in.x) * t, in.y + (out.y - in.y) * t, in.z + (out.z - in.z) * t,
            in.value + (out.value - in.value) * t, invalid_index};
}

/// Sutherland-Hodgman: clips the convex polygon poly[0, n) by the planes in `plane_mask`;
/// returns the new vertex count (poly holds them).
int clip_polygon(const ClipPlanes& planes, unsigned plane_mask, CameraPoint* poly, int n) {
    CameraPoint tmp[max_clip_vertices];
    for (int k = 0; k < 5 && n > 0; ++k) {
        if (!(plane_mask & (1u << k))) continue;
        double d[max_clip_vertices];
        for (int i = 0; i < n; ++i) d[i] = planes.value(k, poly[i]);
        int m = 0;
        for (int i = 0; i < n; ++i) {
            const int j = i + 1 == n ? 0 : i + 1;
            if (d[i] >= 0.0) tmp[m++] = poly[i];
            if ((d[i] >= 0.0) != (d[j] >= 0.0))
                tmp[m++] = d[i] >= 0.0 ? cut(poly[i], poly[j], d[i], d[j]) : cut(poly[j], poly[i], d[j], d[i]);
        }
        std::copy(tmp, tmp + m, poly);
        n = m;
    }
    return n;
}

/// Where set-up triangles go.
using TriSink = std::vector<TriSetup>;


ScreenVertex screen_vertex(const CameraFrame& cam, const std::vector<ProjectedVertex>& projected,
                           const std::vector<float>& vertex_value, const CameraPoint& p) {
    if (p.vertex != invalid_index) {
        const ProjectedVertex& v = projected[p.vertex];
        return {v.x, v.y, v.depth, v.inv_depth, vertex_value[p.vertex]};
    }
    double sx, sy;
    screen_of(cam, p.x, p.y, p.z, sx, sy);
    return {static_cast<std::int32_t>(std::lround(sx)), static_cast<std::int32_t>(std::lround(sy)),
            static_cast<float>(p.z), static_cast<float>(1.0 / p.z), static_cast<float>(p.value)};
}

/// setup_triangle appending to `out`.
[[gnu::always_inline]] inline SetupResult setup_triangle(const ScreenVertex* v[3], int orientation,
                                                         const TriangleKind& kind, const CameraFrame& cam,
                                                         TriSink& out) {
    // Set up in place: a set-up built on the stack and copied in is read back with wide
    // loads from narrow stores, which stalls store-to-load forwarding.
    TriSetup& s = out.emplace_back();
    const SetupResult r = setup_triangle(v, orientation, kind, cam, s);
    if (r != SetupResult::drawn) out.pop_back();
    return r;
}

/// Clips the polygon (camera space) by `plane_mask` and sets up its fan. Returns whether a
/// triangle was drawn; `outside` is cleared when a piece overlaps the image.
bool setup_clipped(const SceneCache& cache, const Frame& frame, const ClipPlanes& planes, unsigned plane_mask,
                   CameraPoint* poly, int n, int orientation, const TriangleKind& kind, bool& outside,
                   TriSink& out) {
    n = clip_polygon(planes, plane_mask, poly, n);
    if (n < 3) return false;
    ScreenVertex sv[max_clip_vertices];
    for (int i = 0; i < n; ++i) sv[i] = screen_vertex(frame.camera, frame.vertices, cache.vertex_value, poly[i]);
    bool any = false;
    for (int i = 1; i + 1 < n; ++i) {
        const ScreenVertex* v[3] = {&sv[0], &sv[i], &sv[i + 1]};
        const SetupResult r = setup_triangle(v, orientation, kind, frame.camera, out);
        if (r != SetupResult::outside) outside = false;
        any |= r == SetupResult::drawn;
    }
    return any;
}

/// The sign the screen area of a triangle has, from camera space (valid behind the eye too):
/// perspective, which side of its plane the eye is on; orthographic, its normal's z.
int screen_orientation(const CameraPoint* p, bool perspective) {
    double det;
    if (perspective) {
        det = p[0].x * (p[1].y * p[2].z - p[1].z * p[2].y) - p[0].y * (p[1].x * p[2].z - p[1].z * p[2].x) +
              p[0].z * (p[1].x * p[2].y - p[1].y * p[2].x);
    } else {
        det = (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[1].y - p[0].y) * (p[2].x - p[0].x);
    }
    // Screen y points down: the screen area has the opposite sign.
    return det > 0.0 ? -1 : (det < 0.0 ? 1 : 0);
}

/// Caps of grid `part`'s cells in [c_begin, c_end) that the near plane cuts: each cell's
/// cross-section, bounded by where its (triangulated) faces cross the plane, fanned from its
/// centroid. Cross-section corners come from cut() on the same edges the face clipper cuts.
void build_caps(const SceneCache& cache, const Frame& frame, const ClipPlanes& planes, std::size_t part,
                Index c_begin, Index c_end, bool skip_empty, TriSink& out) {
    const Part& P = cache.parts[part];
    const Topology& topo = *P.topology;
    const CameraFrame& cam = frame.camera;
    const bool cell_constant = P.cell_constant;
    auto behind = [&](Index global) { return frame.vertices[global].state == vertex_behind; };
    TriangleKind kind;
    kind.part = static_cast<std::uint16_t>(part);
    kind.cap = true;
    std::vector<CameraPoint> corners;
    for (Index c = c_begin; c < c_end; ++c) {
        const auto cv = topo.cell_vertices(CellHandle(c));
        std::size_t n_behind = 0;
        for (Index v : cv) n_behind += behind(P.vertex_begin + v);
        if (n_behind == 0 || n_behind == cv.size()) continue;
        corners.clear();
        for (Index h : topo.cell_halffaces(CellHandle(c))) {
            const Index f = P.face_begin + (h >> 1);
            for (Index t = cache.first_tri(f); t < cache.end_tri(f); ++t) {
                const auto& tri = cache.tris[t];
                for (int e = 0; e < 3; ++e) {
                    const Index a = tri[e], b = tri[(e + 1) % 3];
                    if (behind(a) == behind(b)) continue;
                    const Index in = behind(a) ? b : a, outv = behind(a) ? a : b;
                    const CameraPoint pi = camera_point(cam, P.positions[in - P.vertex_begin], cache.vertex_value[in], in);
                    const CameraPoint po =
                        camera_point(cam, P.positions[outv - P.vertex_begin], cache.vertex_value[outv], outv);
                    const CameraPoint p = cut(pi, po, planes.value(0, pi), planes.value(0, po));
                    bool seen = false;
                    for (const CameraPoint& q : corners) seen |= q.x == p.x && q.y == p.y;
                    if (!seen) corners.push_back(p);
                }
            }
        }
        if (corners.size() < 3) continue;
        kind.clear_sides = 0;
        if (skip_empty) {
            // An empty cell's cap still enters the grid; the span behind it is empty. Half-face
            // h is side (h & 1) of face h >> 1: read the cell's flag off its first face.
            const Index h = topo.cell_halffaces(CellHandle(c))[0];
            kind.clear_sides = (frame.face_clear[P.face_begin + (h >> 1)] >> (h & 1)) & 1;
        }
        CameraPoint centre{0.0, 0.0, 0.0, 0.0, invalid_index};
        for (const CameraPoint& q : corners) centre.x += q.x, centre.y += q.y, centre.z += q.z, centre.value += q.value;
        const double inv = 1.0 / static_cast<double>(corners.size());
        centre.x *= inv, centre.y *= inv, centre.z *= inv, centre.value *= inv;
        std::sort(corners.begin(), corners.end(), [&](const CameraPoint& a, const CameraPoint& b) {
            return std::atan2(a.y - centre.y, a.x - centre.x) < std::atan2(b.y - centre.y, b.x - centre.x);
        });
        if (cell_constant) {
            const float value = cache.cell_value[part][c];
            centre.value = value;
            for (CameraPoint& q : corners) q.value = value;
        }
        bool outside = true;
        for (std::size_t i = 0; i < corners.size(); ++i) {
            CameraPoint poly[max_clip_vertices] = {centre, corners[i], corners[(i + 1) % corners.size()]};
            for (int k = 0; k < 3; ++k) poly[k].vertex = invalid_index;
            setup_clipped(cache, frame, planes, 0x1eu, poly, 3, 0, kind, outside, out);
        }
    }
}

}  // namespace

void project_vertices(const SceneCache& cache, Frame& frame) {
    frame.vertices.resize(cache.n_vertices);
    frame.part_behind.assign(cache.parts.size(), 0);
    const CameraFrame& cam = frame.camera;
    const double guard = guard_pixels * static_cast<double>(subpixel);
    for (std::size_t pi = 0; pi < cache.parts.size(); ++pi) {
        const Part& part = cache.parts[pi];
        const std::size_t n = part.positions.size();
        ProjectedVertex* out = frame.vertices.data() + part.vertex_begin;
        const float* value = cache.vertex_value.data() + part.vertex_begin;
        std::atomic<std::size_t> n_behind{0};
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 4096), [&](const tbb::blocked_range<std::size_t>& r) {
            std::size_t behind = 0;
            for (std::size_t i = r.begin(); i != r.end(); ++i) {
                const CameraPoint p = camera_point(cam, part.positions[i], 0.0, invalid_index);
                ProjectedVertex& v = out[i];
                v.value = value[i];
                v.depth = static_cast<float>(p.z);
                v.state = vertex_ok;
                if (!(p.z >= cam.near)) {  // the clipper's plane 0 keeps z - near >= 0
                    v.state = vertex_behind;
                    v.x = v.y = 0;
                    v.inv_depth = 0.0f;
                    ++behind;
                    continue;
                }
                double sx, sy;
                screen_of(cam, p.x, p.y, p.z, sx, sy);
                v.inv_depth = static_cast<float>(1.0 / p.z);
                if (!(std::abs(sx) < guard && std::abs(sy) < guard)) {
                    v.state = vertex_beyond_guard;
                    v.x = v.y = 0;
                    continue;
                }
                v.x = static_cast<std::int32_t>(std::lround(sx));
                v.y = static_cast<std::int32_t>(std::lround(sy));
            }
            if (behind) n_behind += behind;
        });
        frame.part_behind[pi] = n_behind.load();
    }
}

namespace {

/// What setting up one face's triangles gave.
struct FaceOutcome {
    bool drawn = false;         // at least one triangle
    bool all_behind = false;    // every triangle behind the near plane
    bool outside = true;        // no piece overlaps the image
    bool clipped = false;       // drawn through the clipper
};

/// Widens `item` to the tiles of the pixel range [px0, px1] x [py0, py1].
inline void cover_tiles(BinItem& item, unsigned px0, unsigned px1, unsigned py0, unsigned py1) {
    item.tx0 = std::min<std::uint16_t>(item.tx0, static_cast<std::uint16_t>(px0 / tile_size));
    item.tx1 = std::max<std::uint16_t>(item.tx1, static_cast<std::uint16_t>(px1 / tile_size));
    item.ty0 = std::min<std::uint16_t>(item.ty0, static_cast<std::uint16_t>(py0 / tile_size));
    item.ty1 = std::max<std::uint16_t>(item.ty1, static_cast<std::uint16_t>(py1 / tile_size));
}

/// The triangles of active face f (not culled as empty) set up into `out`, clipped where
/// they need it (the tile pass sets up the others again: for_each_face_triangle).
FaceOutcome setup_face(const SceneCache& cache, const Frame& frame, const ClipPlanes& planes,
                       const std::uint8_t* face_clear, Index f, TriSink& out) {
    const CameraFrame& cam = frame.camera;
    const bool persp = cam.perspective;
    TriangleKind kind = face_kind(cache, face_clear, f);
    const Part& P = cache.parts[kind.part];
    // The outcome is gathered in locals, not in a FaceOutcome on the stack: its bytes, stored
    // one by one and returned as one word, stall store-to-load forwarding once a face.
    bool drawn = false, all_behind = cache.first_tri(f) != cache.end_tri(f), outside = true, clipped = false;
    for (Index t = cache.first_tri(f); t < cache.end_tri(f); ++t) {
        const auto& tri = cache.tris[t];
        const ProjectedTriangle pt = projected_triangle(frame, tri);
        all_behind &= pt.behind;
        if (pt.behind) continue;
        if (kind.face_flags & face_opaque) kind.shade = opaque_shade(P, tri, cam);
        if (pt.states == vertex_ok) {
            // Set up in place (see setup_triangle appending to a TriSink).
            const SetupResult res = setup_projected(pt, kind, cam, out.emplace_back());
            if (res != SetupResult::drawn) out.pop_back();
            outside &= res == SetupResult::outside;
            drawn |= res == SetupResult::drawn;
            continue;
        }
        // Behind the near plane or beyond the guard band: clip in camera space.
        CameraPoint poly[max_clip_vertices];
        for (int k = 0; k < 3; ++k)
            poly[k] = camera_point(cam, P.positions[tri[k] - P.vertex_begin], cache.vertex_value[tri[k]], tri[k]);
        const int orientation = screen_orientation(poly, persp);
        if (orientation == 0) continue;  // seen edge-on
        const unsigned mask = (pt.states & vertex_behind) ? 0x1fu : 0x1eu;
        if (setup_clipped(cache, frame, planes, mask, poly, 3, orientation, kind, outside, out)) drawn = clipped = true;
    }
    FaceOutcome r;
    r.drawn = drawn;
    r.all_behind = all_behind;
    r.outside = outside;
    r.clipped = clipped;
    return r;
}

/// setup_face's decision for face f and the tiles its drawn triangles cover, without setting
/// them up (a face set up again in each tile it covers needs no more from the cull pass).
/// Returns false, deciding nothing, when a triangle needs the clipper: setup_face then.
/// triangle_cover of a projected triangle with no vertex behind or beyond the guard band
/// (the value does not decide coverage: not read).
inline TriangleCover projected_cover(const ProjectedTriangle& pt, const CameraFrame& cam) {
    const ScreenVertex sv[3] = {projected_screen_vertex(*pt.v[0], 0.0f), projected_screen_vertex(*pt.v[1], 0.0f),
                                projected_screen_vertex(*pt.v[2], 0.0f)};
    const ScreenVertex* svp[3] = {&sv[0], &sv[1], &sv[2]};
    return triangle_cover(svp, 0, cam);
}

bool cover_face(const SceneCache& cache, const Frame& frame, Index f, FaceOutcome& r, std::size_t& triangles,
                BinItem& item) {
    r = FaceOutcome{};
    triangles = 0;
    item = BinItem{static_cast<std::uint32_t>(f), UINT16_MAX, 0, UINT16_MAX, 0};
    r.all_behind = cache.first_tri(f) != cache.end_tri(f);
    for (Index t = cache.first_tri(f); t < cache.end_tri(f); ++t) {
        const ProjectedTriangle pt = projected_triangle(frame, cache.tris[t]);
        r.all_behind &= pt.behind;
        if (pt.behind) continue;
        if (pt.states != vertex_ok) return false;
        const TriangleCover c = projected_cover(pt, frame.camera);
        if (c.result != SetupResult::outside) r.outside = false;
        if (c.result != SetupResult::drawn) continue;
        r.drawn = true;
        ++triangles;
        cover_tiles(item, c.px0, c.px1, c.py0, c.py1);
    }
    return true;
}

/// The tiles the triangles [t, end) cover.
BinItem bin_item(std::uint32_t ref, const TriSetup* t, const TriSetup* end) {
    BinItem item{ref, UINT16_MAX, 0, UINT16_MAX, 0};
    for (; t != end; ++t) cover_tiles(item, t->px0, t->px1, t->py0, t->py1);
    return item;
}

}  // namespace

void mark_drawn_triangles(const SceneCache& cache, const Frame& frame, Index f, std::uint16_t bit, std::uint16_t* out) {
    // As cover_face decides, triangle by triangle.
    for (Index t = cache.first_tri(f); t < cache.end_tri(f); ++t) {
        const ProjectedTriangle pt = projected_triangle(frame, cache.tris[t]);
        if (pt.states == vertex_ok && projected_cover(pt, frame.camera).result == SetupResult::drawn)
            out[t - cache.first_tri(f)] |= bit;
    }
}

CullCounts cull_and_setup(const SceneCache& cache, Frame& frame, const std::uint8_t* face_clear,
                          std::size_t max_stored_setup_bytes) {
    const Index n_faces = static_cast<Index>(cache.face_part.size());
    const Index n_chunks = (n_faces + face_chunk - 1) / face_chunk;
    frame.face_clear_used = face_clear;
    // Keep every drawn triangle's set-up (read once per tile it covers) while the scene's
    // triangles' set-ups fit; beyond, set faces up again in each tile they cover, so the
    // frame's memory stays a few bytes a face.
    frame.store_setups = cache.tris.size() * sizeof(TriSetup) <= max_stored_setup_bytes;
    frame.chunk_items.resize(n_chunks);
    frame.chunk_extra.resize(n_chunks);
    frame.chunk_counts.assign(n_chunks, CullCounts{});
    const ClipPlanes planes(frame.camera);
    // Groups of consecutive chunks, each counting its items per tile (Frame::bin_offset).
    const std::size_t n_tiles = static_cast<std::size_t>(frame.tiles_x) * static_cast<std::size_t>(frame.tiles_y);
    const Index n_groups = std::min<Index>(max_bin_groups, n_chunks);
    frame.bin_group_begin.resize(n_groups + 1);
    for (Index g = 0; g <= n_groups; ++g)
        frame.bin_group_begin[g] =
            static_cast<std::uint32_t>(std::uint64_t{g} * n_chunks / std::max<Index>(1, n_groups));
    frame.bin_offset.assign((n_groups + 1) * n_tiles, 0);

    // Each drawn face becomes one item, its triangles set up again tile by tile; or, with
    // store_setups and for a face the clipper cut, its triangles are kept in chunk_extra,
    // an item each.
    tbb::parallel_for(tbb::blocked_range<Index>(0, n_groups, 1), [&](const tbb::blocked_range<Index>& r) {
        TriSink tris;
        for (Index group = r.begin(); group != r.end(); ++group) {
            for (Index chunk = frame.bin_group_begin[group]; chunk != frame.bin_group_begin[group + 1]; ++chunk) {
                CullCounts& cc = frame.chunk_counts[chunk];
                std::vector<BinItem>& items = frame.chunk_items[chunk];
                std::vector<TriSetup>& extra = frame.chunk_extra[chunk];
                items.clear();
                extra.clear();
                const Index f_end = std::min(n_faces, (chunk + 1) * face_chunk);
                for (Index f = chunk * face_chunk; f < f_end; ++f) {
                    if (!cache.face_active[f]) {
                        ++cc.inactive;
                        continue;
                    }
                    // Between two empty cells: nothing to integrate on either side. Boundary
                    // faces stay (they count the ray in and out of the grid).
                    if (face_clear && face_clear[f] == 3 && !(cache.face_flags[f] & (face_boundary | face_opaque))) {
                        ++cc.empty;
                        continue;
                    }
                    // A face set up again per tile needs only its tiles here (cover_face); one
                    // the clipper cuts, or every face while store_setups, is set up now.
                    FaceOutcome o;
                    std::size_t n_tris = 0;
                    BinItem face_item;
                    const bool covered = !frame.store_setups && cover_face(cache, frame, f, o, n_tris, face_item);
                    if (!covered) {
                        tris.clear();
                        o = setup_face(cache, frame, planes, face_clear, f, tris);
                        n_tris = tris.size();
                    }
                    if (o.drawn) {
                        ++cc.drawn;
                        cc.clipped += o.clipped;
                        cc.triangles += n_tris;
                        if (covered) {
                            items.push_back(face_item);
                        } else {
                            for (const TriSetup& t : tris) {
                                items.push_back(bin_item(extra_bit | static_cast<std::uint32_t>(extra.size()), &t, &t + 1));
                                extra.push_back(t);
                            }
                        }
                    } else if (o.all_behind) {
                        ++cc.behind;
                    } else if (o.outside) {
                        ++cc.outside;
                    } else {
                        ++cc.no_pixel;
                    }
                }
                std::uint32_t* count = frame.bin_offset.data() + (group + 1) * n_tiles;
                for (const BinItem& item : items)
                    for_each_tile(item, frame.tiles_x, [&](std::size_t tile) { ++count[tile]; });
            }
        }
    });
    // Near-plane caps of the grids the near plane cuts, ahead of every face's triangles: at
    // equal depth their entry then sorts first.
    frame.cap_tris.clear();
    for (std::size_t g = 0; g < cache.n_grids; ++g) {
        const Part& P = cache.parts[g];
        if (frame.part_behind[g] == 0 || frame.part_behind[g] == P.positions.size() || !P.topology) continue;
        const Index n_cells = P.topology->n_cells();
        const Index n_cell_chunks = (n_cells + cell_chunk - 1) / cell_chunk;
        const std::size_t first = frame.cap_tris.size();
        frame.cap_tris.resize(first + n_cell_chunks);
        tbb::parallel_for(tbb::blocked_range<Index>(0, n_cell_chunks, 1), [&](const tbb::blocked_range<Index>& r) {
            for (Index chunk = r.begin(); chunk != r.end(); ++chunk) {
                frame.cap_tris[first + chunk].clear();
                build_caps(cache, frame, planes, g, chunk * cell_chunk, std::min(n_cells, (chunk + 1) * cell_chunk),
                           face_clear != nullptr, frame.cap_tris[first + chunk]);
            }
        });
    }
    CullCounts total;
    for (const auto& cc : frame.chunk_counts) {
        total.drawn += cc.drawn;
        total.empty += cc.empty;
        total.inactive += cc.inactive;
        total.behind += cc.behind;
        total.outside += cc.outside;
        total.no_pixel += cc.no_pixel;
        total.triangles += cc.triangles;
        total.clipped += cc.clipped;
    }
    // The kept set-ups in one list: caps, then each chunk's; the chunks' items point into it.
    frame.extra.clear();
    frame.cap_items.clear();
    for (const auto& ct : frame.cap_tris) {
        total.cap_triangles += ct.size();
        for (const TriSetup& t : ct) {
            frame.cap_items.push_back(bin_item(extra_bit | static_cast<std::uint32_t>(frame.extra.size()), &t, &t + 1));
            frame.extra.push_back(t);
        }
    }
    std::size_t n_extra = frame.extra.size();
    std::vector<std::size_t> base(n_chunks);
    for (Index chunk = 0; chunk < n_chunks; ++chunk) base[chunk] = n_extra, n_extra += frame.chunk_extra[chunk].size();
    reserve_huge(frame.extra, n_extra);  // first touch in huge pages
    frame.extra.resize(n_extra);
    tbb::parallel_for(Index{0}, n_chunks, [&](Index chunk) {
        const std::vector<TriSetup>& extra = frame.chunk_extra[chunk];
        if (extra.empty()) return;
        const auto b = static_cast<std::uint32_t>(base[chunk]);
        for (BinItem& item : frame.chunk_items[chunk])
            if (item.ref & extra_bit) item.ref += b;
        std::copy(extra.begin(), extra.end(), frame.extra.begin() + static_cast<std::ptrdiff_t>(base[chunk]));
    });
    return total;
}

}  // namespace polyvol::render_detail
