// SPDX-License-Identifier: MIT
// Per tile: sort each pixel's fragments by depth and walk them front to back.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>

#include "frame.hpp"

namespace polyvol::render_detail {

namespace {

/// Sort key: depth (clamped at the near plane, so its float bits order as numbers and a
/// near-plane cap, set up first, precedes what rounding put a hair in front of it) then
/// arrival order.
inline std::uint64_t sort_key(float depth, float near, std::uint32_t index) {
    const float d = depth > near ? depth : near;
    return (static_cast<std::uint64_t>(std::bit_cast<std::uint32_t>(d)) << 32) | index;
}

/// Fragments arrive in face order, which on structured grids is close to depth order or to
/// its reverse: reverse a descending run first, then insertion sort (linear on nearly sorted
/// keys); long or scrambled lists go to std::sort. Keys are unique, so the order is the same
/// whichever way is taken.
void sort_keys(std::uint64_t* k, std::size_t n) {
    if (n < 2) return;
    if (k[0] > k[n - 1]) std::reverse(k, k + n);
    if (n <= 96) {
        std::size_t moves = 0;
        for (std::size_t i = 1; i < n; ++i) {
            const std::uint64_t v = k[i];
            std::size_t j = i;
            for (; j > 0 && k[j - 1] > v; --j) k[j] = k[j - 1];
            k[j] = v;
            moves += i - j;
            if (moves > 4 * n) {  // not nearly sorted after all
                std::sort(k, k + n);
                return;
            }
        }
    } else {
        std::sort(k, k + n);
    }
}

struct PixelResult {
    glm::dvec3 color{0.0};
    double transmittance = 1.0;
    std::array<double, Renderer::max_xray_ramps> xray{};  // per ramp
};

/// walk() for x-ray with one grid and no surfaces: the span between consecutive fragments
/// is one segment of that grid. Each fragment's ramp samples are taken once and shared by
/// the segment ending there and the one starting there (with vertex data the value in
/// front of a face is the value behind it).
template <std::size_t R>
PixelResult walk_one_grid_xray(const ShadeParams& P, const Fragment* frag, const std::uint64_t* order, std::size_t n,
                               double length_scale, TileScratch& s) {
    std::array<double, R> sum{};
    std::array<XraySample, R> start{}, end{};
    bool start_sampled = false;  // start holds the samples of s_prev
    int inside = 0;
    double z_prev = 0.0, s_prev = 0.0;
    std::size_t segments = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const Fragment& f = frag[static_cast<std::uint32_t>(order[i])];
        const double z = f.depth, front = f.front;
        bool end_sampled = false;
        if (inside > 0 && z > z_prev) {
            ++segments;
            if (std::isfinite(s_prev) && std::isfinite(front)) {  // else missing data: transparent
                const double length = (z - z_prev) * length_scale;
                for (std::size_t r = 0; r < R; ++r) {
                    if (!start_sampled) start[r] = xray_sample(P.ramps[r], s_prev);
                    end[r] = xray_sample(P.ramps[r], front);
                    sum[r] += xray_piece(P.ramps[r], s_prev, front, start[r], end[r], length);
                }
                end_sampled = true;
            }
        }
        if (f.flags & frag_opaque) {  // a wall ends the ray
            ++s.rays_terminated;
            break;
        }
        if (f.flags & frag_enter) ++inside;
        else if ((f.flags & frag_exit) && inside > 0) --inside;
        z_prev = z;
        start_sampled = end_sampled && f.back == f.front;
        if (start_sampled) start = end;
        s_prev = f.back;
    }
    s.segments += segments;
    PixelResult out;
    for (std::size_t r = 0; r < R; ++r) out.xray[r] = sum[r];
    return out;
}

/// walk() for the common case, one grid and no surfaces, colour: the span between
/// consecutive fragments is one segment of that grid. Each fragment's value is looked up in
/// the transfer function once and shared by the segment ending there and the one starting
/// there (with vertex data the value in front of a face is the value behind it).
PixelResult walk_one_grid(const ShadeParams& P, const Fragment* frag, const std::uint64_t* order, std::size_t n,
                          double length_scale, TileScratch& s) {
    const TransferFunction& tf = *P.tf;
    const TfPieces& pieces = P.tf_pieces;
    // The accumulator stays in registers: the rare library calls get a copy (integrate_piece).
    RayAccumulator acc;
    int inside = 0;
    double z_prev = 0.0;
    TfSample start;              // the value behind the previous fragment
    bool start_sampled = false;  // start.interval, sigma, rgb are valid
    bool clear = false;          // the span from the previous fragment is empty (frag_clear_behind)
    std::size_t segments = 0, transparent = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const Fragment& f = frag[static_cast<std::uint32_t>(order[i])];
        const double z = f.depth;
        TfSample end;
        bool end_sampled = false;
        if (inside > 0 && z > z_prev && (clear || !std::isfinite(start.value) || !std::isfinite(f.front))) {
            ++segments;  // missing data: transparent, as in walk() (render/README.md)
            ++transparent;
        } else if (inside > 0 && z > z_prev) {
            ++segments;
            if (!start_sampled) start = sample_tf(tf, pieces, start.value);
            end = sample_tf(tf, pieces, f.front);
            end_sampled = true;
            if (integrate_sampled_segment(pieces, start, end, (z - z_prev) * length_scale, acc) == 0) ++transparent;
        }
        if (f.flags & frag_opaque) {
            acc.color += acc.transmittance * static_cast<double>(f.back) * P.opaque_rgb[f.part];
            acc.transmittance = 0.0;
            ++s.rays_terminated;
            break;
        }
        if (f.flags & frag_enter) ++inside;
        else if ((f.flags & frag_exit) && inside > 0) --inside;
        z_prev = z;
        // Leaving the grid says nothing of the span behind (a non-conforming neighbour or an
        // unmerged half may start at the same depth, in either order).
        if (!(f.flags & frag_exit)) clear = (f.flags & frag_clear_behind) != 0;
        if (end_sampled && f.back == f.front) {
            start = end;
            start_sampled = true;
        } else {
            start.value = f.back;
            start_sampled = false;
        }
        if (acc.transmittance <= P.termination_transmittance) {
            ++s.rays_terminated;
            break;
        }
    }
    s.segments += segments;
    s.segments_transparent += transparent;
    PixelResult out;
    out.color = acc.color;
    out.transmittance = acc.transmittance;
    return out;
}

/// Walks the sorted fragments `frag[order[i]]` of one pixel. `length_scale` turns depth
/// differences into distances along the ray.
PixelResult walk(const SceneCache& cache, const ShadeParams& P, const Fragment* frag,
                 const std::uint64_t* order, std::size_t n, double length_scale, TileScratch& s) {
    PixelResult out;
    RayAccumulator acc;
    auto F = [&](std::size_t i) -> const Fragment& { return frag[static_cast<std::uint32_t>(order[i])]; };
    auto add_segment = [&](double s0, double s1, double length) {
        ++s.segments;
        // A non-finite end (missing data, or NaN from interpolating it) makes the span
        // transparent: documented in render/README.md.
        if (!std::isfinite(s0) || !std::isfinite(s1)) {
            ++s.segments_transparent;
        } else if (P.xray) {
            for (std::size_t r = 0; r < P.n_ramps; ++r) out.xray[r] += xray_segment(P.ramps[r], s0, s1, length);
        } else if (integrate_sampled_segment(P.tf_pieces, sample_tf(*P.tf, P.tf_pieces, s0),
                                             sample_tf(*P.tf, P.tf_pieces, s1), length, acc) == 0) {
            ++s.segments_transparent;
        }
    };
    auto opaque_hit = [&](const Fragment& f) {
        if (!P.xray) acc.color += acc.transmittance * static_cast<double>(f.back) * P.opaque_rgb[f.part];
        acc.transmittance = 0.0;
        ++s.rays_terminated;
    };

    // Several parts (grids, surfaces): each grid's scalar runs linearly between its own
    // fragments.
    const std::size_t G = cache.n_grids;
    s.next_same.resize(n);
    s.last_of_part.assign(cache.parts.size(), -1);
    for (std::size_t i = n; i-- > 0;) {
        const std::uint16_t p = F(i).part;
        s.next_same[i] = s.last_of_part[p];
        s.last_of_part[p] = static_cast<std::int32_t>(i);
    }
    s.inside.assign(G, 0);
    s.last_index.assign(G, -1);
    s.clear_behind.assign(G, 0);  // per grid: its span from its last fragment is empty
    s.active.clear();
    double z_prev = 0.0;
    auto value_at = [&](std::size_t g, double z) {
        const std::int32_t j = s.last_index[g];
        const Fragment& a = F(static_cast<std::size_t>(j));
        const std::int32_t nx = s.next_same[static_cast<std::size_t>(j)];
        if (nx < 0) return static_cast<double>(a.back);
        const Fragment& b = F(static_cast<std::size_t>(nx));
        const double za = a.depth, zb = b.depth;
        if (!(zb > za)) return static_cast<double>(b.front);
        const double u = (z - za) / (zb - za);
        return a.back + (static_cast<double>(b.front) - a.back) * u;
    };
    for (std::size_t i = 0; i < n; ++i) {
        const Fragment& f = F(i);
        const double z = f.depth;
        if (!s.active.empty() && z > z_prev) {
            const double length = (z - z_prev) * length_scale;
            if (s.active.size() == 1) {
                const std::size_t g = s.active[0];
                if (s.clear_behind[g]) ++s.segments, ++s.segments_transparent;
                else add_segment(value_at(g, z_prev), value_at(g, z), length);
            } else if (P.overlap == OverlapRule::average) {  // (never with empty-space skipping)
                double a = 0.0, c = 0.0;
                for (std::uint16_t g : s.active) a += value_at(g, z_prev), c += value_at(g, z);
                const double inv = 1.0 / static_cast<double>(s.active.size());
                add_segment(a * inv, c * inv, length);
            } else if (P.overlap == OverlapRule::priority) {
                std::uint16_t best = s.active[0];
                for (std::uint16_t g : s.active)
                    if (P.priority[g] > P.priority[best] || (P.priority[g] == P.priority[best] && g < best)) best = g;
                if (s.clear_behind[best]) ++s.segments, ++s.segments_transparent;
                else add_segment(value_at(best, z_prev), value_at(best, z), length);
            } else {  // sum of media: an empty grid adds none
                s.s0.clear();
                s.s1.clear();
                bool finite = true;
                for (std::uint16_t g : s.active) {
                    if (s.clear_behind[g]) continue;
                    s.s0.push_back(value_at(g, z_prev)), s.s1.push_back(value_at(g, z));
                    finite = finite && std::isfinite(s.s0.back()) && std::isfinite(s.s1.back());
                }
                ++s.segments;
                if (!finite || s.s0.empty()) {
                    ++s.segments_transparent;
                } else if (P.xray) {
                    for (std::size_t m = 0; m < s.s0.size(); ++m)
                        for (std::size_t r = 0; r < P.n_ramps; ++r)
                            out.xray[r] += xray_segment(P.ramps[r], s.s0[m], s.s1[m], length);
                } else {
                    integrate_media_segment(*P.tf, s.s0, s.s1, length, acc);
                }
            }
            if (acc.transmittance <= P.termination_transmittance) {
                ++s.rays_terminated;
                break;
            }
        }
        if (f.flags & frag_opaque) {
            opaque_hit(f);
            break;
        }
        if (f.part < G) {
            const std::size_t g = f.part;
            const bool was_inside = s.inside[g] > 0;
            if (f.flags & frag_enter) ++s.inside[g];
            else if ((f.flags & frag_exit) && s.inside[g] > 0) --s.inside[g];
            s.last_index[g] = static_cast<std::int32_t>(i);
            // Leaving a grid marks no span (see walk_one_grid).
            if (!(f.flags & frag_exit)) s.clear_behind[g] = (f.flags & frag_clear_behind) != 0;
            const bool now_inside = s.inside[g] > 0;
            if (now_inside && !was_inside) s.active.push_back(static_cast<std::uint16_t>(g));
            if (!now_inside && was_inside) s.active.erase(std::find(s.active.begin(), s.active.end(), static_cast<std::uint16_t>(g)));
        }
        z_prev = z;
    }
    out.color = acc.color;
    out.transmittance = acc.transmittance;
    return out;
}

}  // namespace

void composite_tile(const SceneCache& cache, const Frame& frame, const ShadeParams& P, int tile,
                    TileScratch& s, Image* image, XrayImage* xrays) {
    const int tx = tile % frame.tiles_x, ty = tile / frame.tiles_x;
    const int x0 = tx * tile_size, y0 = ty * tile_size;
    const int x1 = std::min(frame.camera.width, x0 + tile_size);
    const int y1 = std::min(frame.camera.height, y0 + tile_size);
    const std::size_t n = s.raw_count;
    s.fragments += n;
    // Counting sort of the fragments by pixel.
    constexpr std::size_t tile_pixels = tile_size * tile_size;
    s.pixel_start.assign(tile_pixels + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++s.pixel_start[s.raw[i].pixel + 1u];
    for (std::size_t i = 0; i < tile_pixels; ++i) s.pixel_start[i + 1] += s.pixel_start[i];
    s.keys.resize(n);
    if (s.by_pixel.size() < n) s.by_pixel.resize(n);  // pooled: only grows
    // by_pixel[pixel_start[p] ..] = the fragments of pixel p in arrival order, and per pixel
    // below keys[pixel_start[p] ..] = (depth, index among them): a pixel's sort and walk then
    // read a few kilobytes in cache, not the tile's fragments at random.
    const float near = std::max(0.0f, static_cast<float>(frame.camera.near));
    std::uint32_t cursor[tile_pixels];
    std::copy(s.pixel_start.begin(), s.pixel_start.end() - 1, cursor);
    for (std::uint32_t i = 0; i < n; ++i) {
        const Fragment& f = s.raw[i];
        s.by_pixel[cursor[f.pixel]++] = f;
    }
    const CameraFrame& cam = frame.camera;
    const bool one_grid = cache.parts.size() <= 1;
    for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
            const std::size_t p = static_cast<std::size_t>((y - y0) * tile_size + (x - x0));
            const std::uint32_t b = s.pixel_start[p], e = s.pixel_start[p + 1];
            s.max_pixel_fragments = std::max<std::size_t>(s.max_pixel_fragments, e - b);
            PixelResult r;
            if (e > b) {
                for (std::uint32_t i = b; i < e; ++i) s.keys[i] = sort_key(s.by_pixel[i].depth, near, i - b);
                sort_keys(s.keys.data() + b, e - b);
                double scale = 1.0;
                if (cam.perspective) {
                    const double u = (x + 0.5 - 0.5 * cam.width) / cam.scale_x;
                    const double v = (0.5 * cam.height - (y + 0.5)) / cam.scale_y;
                    scale = std::sqrt(1.0 + u * u + v * v);
                }
                const Fragment* frag = s.by_pixel.data() + b;
                const std::uint64_t* order = s.keys.data() + b;
                const std::size_t count = e - b;
                if (!one_grid) r = walk(cache, P, frag, order, count, scale, s);
                else if (!P.xray) r = walk_one_grid(P, frag, order, count, scale, s);
                else if (P.n_ramps == 1) r = walk_one_grid_xray<1>(P, frag, order, count, scale, s);
                else if (P.n_ramps == 2) r = walk_one_grid_xray<2>(P, frag, order, count, scale, s);
                else if (P.n_ramps == 3) r = walk_one_grid_xray<3>(P, frag, order, count, scale, s);
                else r = walk_one_grid_xray<4>(P, frag, order, count, scale, s);
            }
            if (image) {
                float* px = image->pixel(x, y);
                const glm::dvec3 c = r.color + r.transmittance * P.background;
                px[0] = static_cast<float>(c.x);
                px[1] = static_cast<float>(c.y);
                px[2] = static_cast<float>(c.z);
                px[3] = static_cast<float>(1.0 - r.transmittance);
            }
            for (std::size_t k = 0; xrays && k < P.n_ramps; ++k)
                xrays[k].value[static_cast<std::size_t>(y) * xrays[k].width + x] = static_cast<float>(r.xray[k]);
        }
    }
}

}  // namespace polyvol::render_detail
