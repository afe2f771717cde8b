// SPDX-License-Identifier: MIT
// Per tile: the fragments of its triangles at pixel centres, with exact integer coverage.
#include <algorithm>

#include "frame.hpp"

namespace polyvol::render_detail {

namespace {

/// A pixel centre on the edge a -> b (counter-clockwise, y down, area > 0) belongs to this
/// triangle when the edge points down, or exactly left. The rule is antisymmetric (the
/// triangle across the edge sees it reversed) and the owned directions form a half-open
/// half-turn, so shared edges and shared vertices are covered exactly once.
inline bool owns_edge(std::int64_t dx, std::int64_t dy) { return dy > 0 || (dy == 0 && dx < 0); }

}  // namespace

namespace {

/// One triangle clipped to the tile's pixel range [x0, x1] x [y0, y1], appended at `out`;
/// returns the new end. `out` has room for the whole range. PERSP and INTERP are template
/// flags so the per-pixel loop carries no branch on them.
template <bool PERSP, bool INTERP>
Fragment* raster_triangle(const TriSetup& t, int x0, int x1, int y0, int y1, int tile_x0, int tile_y0,
                          Fragment* out) {
    // Edge i is opposite vertex i: E_i(p) = cross(b - a, p - a) for edge a -> b.
    std::int64_t A[3], B[3], E0[3], Eb[3];
    for (int i = 0; i < 3; ++i) {
        const int ia = (i + 1) % 3, ib = (i + 2) % 3;
        const std::int64_t dx = std::int64_t(t.x[ib]) - t.x[ia];
        const std::int64_t dy = std::int64_t(t.y[ib]) - t.y[ia];
        A[i] = -dy * subpixel;  // per pixel step in x
        B[i] = dx * subpixel;   // per pixel step in y
        const std::int64_t X = std::int64_t(x0) * subpixel + subpixel / 2 - t.x[ia];
        const std::int64_t Y = std::int64_t(y0) * subpixel + subpixel / 2 - t.y[ia];
        E0[i] = dx * Y - dy * X;
        Eb[i] = E0[i] - (owns_edge(dx, dy) ? 0 : 1);  // covered iff every Eb >= 0
    }
    // The three edge functions sum to twice the area everywhere. Attributes are planes
    // over the pixel grid: q(x, y) = q0 + qx (x - x0) + qy (y - y0), from the barycentric
    // weights E_i / area.
    const double inv_area = 1.0 / static_cast<double>(E0[0] + E0[1] + E0[2]);
    auto plane = [&](const float* q, double& q0, double& qx, double& qy) {
        q0 = qx = qy = 0.0;
        for (int i = 0; i < 3; ++i) {
            q0 += static_cast<double>(E0[i]) * q[i];
            qx += static_cast<double>(A[i]) * q[i];
            qy += static_cast<double>(B[i]) * q[i];
        }
        q0 *= inv_area, qx *= inv_area, qy *= inv_area;
    };
    double d0, dx, dy, v0 = 0.0, vx = 0.0, vy = 0.0;
    plane(t.depth, d0, dx, dy);
    if constexpr (INTERP) plane(t.value, v0, vx, vy);
    Fragment f;
    f.front = t.front;
    f.back = t.back;
    f.part = t.part;
    f.flags = t.flags;
    const bool opaque = (t.flags & frag_opaque) != 0;
    for (int y = y0; y <= y1; ++y) {
        const std::int64_t ry = y - y0;
        std::int64_t e0 = Eb[0] + B[0] * ry, e1 = Eb[1] + B[1] * ry, e2 = Eb[2] + B[2] * ry;
        const double drow = d0 + dy * static_cast<double>(ry);
        const double vrow = v0 + vy * static_cast<double>(ry);
        const std::uint8_t row_pixel = static_cast<std::uint8_t>((y - tile_y0) * tile_size - tile_x0);
        // Branch-free: every centre of the box is written, kept only when covered (the
        // coverage pattern of tiny triangles defeats branch prediction).
        for (int x = x0; x <= x1; ++x, e0 += A[0], e1 += A[1], e2 += A[2]) {
            const bool covered = (e0 | e1 | e2) >= 0;
            const double rx = static_cast<double>(x - x0);
            const double d = drow + dx * rx;
            if constexpr (INTERP) {
                const double v = vrow + vx * rx;
                f.front = static_cast<float>(PERSP ? v / d : v);
                f.back = opaque ? t.back : f.front;
            }
            f.depth = static_cast<float>(PERSP ? 1.0 / d : d);
            f.pixel = static_cast<std::uint8_t>(row_pixel + x);
            *out = f;
            out += covered;
        }
    }
    return out;
}

}  // namespace

std::size_t rasterize_tile(const Frame& frame, int tile, TileScratch& s) {
    const int tx = tile % frame.tiles_x, ty = tile / frame.tiles_x;
    const int tile_x0 = tx * tile_size, tile_y0 = ty * tile_size;
    const int tile_x1 = std::min(frame.camera.width, tile_x0 + tile_size) - 1;
    const int tile_y1 = std::min(frame.camera.height, tile_y0 + tile_size) - 1;
    const bool persp = frame.camera.perspective;
    const std::uint32_t b = frame.tile_start[static_cast<std::size_t>(tile)];
    const std::uint32_t e = frame.tile_start[static_cast<std::size_t>(tile) + 1];
    // s.raw is a pooled buffer used up to `n`; it only grows.
    std::size_t n = 0;
    for (std::uint32_t k = b; k < e; ++k) {
        // Triangles of a tile are scattered over the frame's list: fetch ahead.
        if (k + 8 < e) __builtin_prefetch(&frame.tris[frame.tile_tris[k + 8]]);
        const TriSetup& t = frame.tris[frame.tile_tris[k]];
        const int x0 = std::max<int>(t.px0, tile_x0), x1 = std::min<int>(t.px1, tile_x1);
        const int y0 = std::max<int>(t.py0, tile_y0), y1 = std::min<int>(t.py1, tile_y1);
        if (x0 > x1 || y0 > y1) continue;
        const std::size_t room = static_cast<std::size_t>(x1 - x0 + 1) * static_cast<std::size_t>(y1 - y0 + 1);
        if (s.raw.size() < n + room) s.raw.resize(std::max(2 * s.raw.size(), n + room));
        Fragment* out = s.raw.data() + n;
        Fragment* end;
        if (persp)
            end = t.interpolate ? raster_triangle<true, true>(t, x0, x1, y0, y1, tile_x0, tile_y0, out)
                                : raster_triangle<true, false>(t, x0, x1, y0, y1, tile_x0, tile_y0, out);
        else
            end = t.interpolate ? raster_triangle<false, true>(t, x0, x1, y0, y1, tile_x0, tile_y0, out)
                                : raster_triangle<false, false>(t, x0, x1, y0, y1, tile_x0, tile_y0, out);
        n = static_cast<std::size_t>(end - s.raw.data());
    }
    s.raw_count = n;
    return n;
}

}  // namespace polyvol::render_detail
