// SPDX-License-Identifier: MIT
// Per tile: the fragments of its triangles at pixel centres, with exact integer coverage.
#include <algorithm>
#include <bit>
#include <cstddef>
#include <cstring>

#include "frame.hpp"
#include "triangle_setup.hpp"

namespace polyvol::render_detail {

namespace {

/// A pixel centre on the edge a -> b (counter-clockwise, y down, area > 0) belongs to this
/// triangle when the edge points down, or exactly left. The rule is antisymmetric (the
/// triangle across the edge sees it reversed) and the owned directions form a half-open
/// half-turn, so shared edges and shared vertices are covered exactly once.
inline bool owns_edge(std::int64_t dx, std::int64_t dy) { return dy > 0 || (dy == 0 && dx < 0); }

}  // namespace

namespace {

// Fragments are assembled as four 32-bit lanes (depth, front, back, part | flags | pixel)
// and written with one 16-byte store: GCC/Clang vector extensions, portable SIMD.
using f32x4 = float __attribute__((vector_size(16)));
using u32x4 = std::uint32_t __attribute__((vector_size(16)));
static_assert(sizeof(Fragment) == 16 && offsetof(Fragment, part) == 12 && offsetof(Fragment, pixel) == 15);

/// The last lane of a fragment: part, flags and pixel as the Fragment's bytes hold them.
inline std::uint32_t fragment_tail(std::uint16_t part, std::uint8_t flags, std::uint8_t pixel) {
    Fragment f{};
    f.part = part;
    f.flags = flags;
    f.pixel = pixel;
    std::uint32_t tail;
    std::memcpy(&tail, reinterpret_cast<const unsigned char*>(&f) + 12, 4);
    return tail;
}

/// One triangle clipped to the tile's pixel range [x0, x1] x [y0, y1], appended at `out`;
/// returns the new end. `out` has room for the whole range. PERSP is a template flag so the
/// per-pixel loop carries no branch on it.
template <bool PERSP>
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
    if (t.interpolate) plane(t.value, v0, vx, vy);
    const bool opaque = (t.flags & frag_opaque) != 0;
    // Lanes: depth plane, front, back. Constant lanes (cell data, an opaque shade) have step 0.
    const f32x4 step_x = {static_cast<float>(dx), static_cast<float>(vx), opaque ? 0.0f : static_cast<float>(vx), 0.0f};
    const u32x4 keep_planes = {~0u, ~0u, ~0u, 0u};
    const u32x4 next_pixel = {0u, 0u, 0u, fragment_tail(0, 0, 1)};
    for (int y = y0; y <= y1; ++y) {
        const std::int64_t ry = y - y0;
        std::int64_t e0 = Eb[0] + B[0] * ry, e1 = Eb[1] + B[1] * ry, e2 = Eb[2] + B[2] * ry;
        const double vrow = v0 + vy * static_cast<double>(ry);
        const float front = t.interpolate ? static_cast<float>(vrow) : t.front;
        const float back = opaque || !t.interpolate ? t.back : front;
        const f32x4 row = {static_cast<float>(d0 + dy * static_cast<double>(ry)), front, back, 0.0f};
        u32x4 tail = {0u, 0u, 0u,
                      fragment_tail(t.part, t.flags, static_cast<std::uint8_t>((y - tile_y0) * tile_size + x0 - tile_x0))};
        float rx = 0.0f;
        // Branch-free: every centre of the box is written, kept only when covered (the
        // coverage pattern of tiny triangles defeats branch prediction).
        for (int x = x0; x <= x1; ++x, e0 += A[0], e1 += A[1], e2 += A[2], rx += 1.0f, tail += next_pixel) {
            const bool covered = (e0 | e1 | e2) >= 0;
            f32x4 q = row + step_x * rx;
            if constexpr (PERSP) {
                // The planes hold 1 / depth and value / depth.
                const float depth = 1.0f / q[0];
                q = f32x4{depth, q[1] * depth, opaque ? q[2] : q[2] * depth, 0.0f};
            }
            const u32x4 bits = (std::bit_cast<u32x4>(q) & keep_planes) | tail;
            std::memcpy(static_cast<void*>(out), &bits, sizeof bits);
            out += covered;
        }
    }
    return out;
}

}  // namespace

std::size_t rasterize_tile(const SceneCache& cache, const Frame& frame, int tile, TileScratch& s,
                           std::vector<std::uint32_t>* item_ends) {
    const int tx = tile % frame.tiles_x, ty = tile / frame.tiles_x;
    const int tile_x0 = tx * tile_size, tile_y0 = ty * tile_size;
    const int tile_x1 = std::min(frame.camera.width, tile_x0 + tile_size) - 1;
    const int tile_y1 = std::min(frame.camera.height, tile_y0 + tile_size) - 1;
    const bool persp = frame.camera.perspective;
    const std::uint32_t b = frame.tile_start[static_cast<std::size_t>(tile)];
    const std::uint32_t e = frame.tile_start[static_cast<std::size_t>(tile) + 1];
    // s.raw is a pooled buffer used up to `n`; it only grows.
    std::size_t n = 0;
    auto draw = [&](const TriSetup& t) {
        const int x0 = std::max<int>(t.px0, tile_x0), x1 = std::min<int>(t.px1, tile_x1);
        const int y0 = std::max<int>(t.py0, tile_y0), y1 = std::min<int>(t.py1, tile_y1);
        if (x0 > x1 || y0 > y1) return;
        const std::size_t room = static_cast<std::size_t>(x1 - x0 + 1) * static_cast<std::size_t>(y1 - y0 + 1);
        if (s.raw.size() < n + room) s.raw.resize(std::max(2 * s.raw.size(), n + room));
        Fragment* out = s.raw.data() + n;
        Fragment* end;
        if (persp)
            end = raster_triangle<true>(t, x0, x1, y0, y1, tile_x0, tile_y0, out);
        else
            end = raster_triangle<false>(t, x0, x1, y0, y1, tile_x0, tile_y0, out);
        n = static_cast<std::size_t>(end - s.raw.data());
    };
    // With every set-up kept, the set-up 8 items ahead is fetched. Faces set up again here
    // are not: fetching their triangles and vertices ahead (three stages, tried) cost more
    // instructions than the waits it saved.
    const bool fetch_ahead = frame.store_setups;
    for (std::uint32_t k = b; k < e; ++k) {
        if (fetch_ahead && k + 8 < e && (frame.tile_items[k + 8] & extra_bit))
            __builtin_prefetch(&frame.extra[frame.tile_items[k + 8] & ~extra_bit]);
        const std::uint32_t ref = frame.tile_items[k];
        if (ref & extra_bit) {
            draw(frame.extra[ref & ~extra_bit]);
        } else {
            // A face: its triangles set up again here (the same arithmetic as the cull pass).
            for_each_face_triangle(cache, frame, static_cast<Index>(ref), draw);
        }
        if (item_ends) item_ends->push_back(static_cast<std::uint32_t>(n));
    }
    s.raw_count = n;
    return n;
}

}  // namespace polyvol::render_detail
