// SPDX-License-Identifier: MIT
// Per tile: sort each pixel's fragments by depth and walk them front to back.
// The kernels (integration_kernels.hpp) take vectors by value only inside always_inline
// functions: no vector crosses a call, so GCC's note on the AVX calling convention does not
// apply.
#pragma GCC diagnostic ignored "-Wpsabi"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstring>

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

// ---- walk_one_grid for several pixels at once

// Four lanes of doubles and of 64-bit masks (GCC vector extensions), under AVX2. (Two lanes
// in SSE2 were slower than one pixel at a time: measured, BENCHMARKS.md.)
typedef double d4 __attribute__((vector_size(32)));
typedef std::int64_t i4 __attribute__((vector_size(32)));

/// One pixel's sorted fragments, as walk_one_grid takes them.
struct PixelWalk {
    const Fragment* frag = nullptr;
    const std::uint64_t* order = nullptr;
    std::size_t n = 0;
    double length_scale = 1.0;
};

/// Lane l of the result: the double at byte `at[l]` from `base`.
template <class D, class I>
[[gnu::always_inline]] inline D gather(const char* base, I at) {
    D out;
    for (int l = 0; l < int(sizeof(D) / sizeof(double)); ++l) {
        double v;
        std::memcpy(&v, base + at[l], sizeof v);
        out[l] = v;
    }
    return out;
}

/// sample_tf in lanes: the transfer function's piece at s (TransferFunction::interval_of:
/// how many knots are <= s, NaN below them all) and the extinction and colour there.
template <class D, class I>
struct LaneSample {
    I interval;
    D sigma, r, g, b;
};
template <class D, class I>
[[gnu::always_inline]] inline LaneSample<D, I> sample_tf_lanes(const TransferFunction& tf, const TfPieces& pieces, D s) {
    constexpr int W = sizeof(D) / sizeof(double);
    const D zero = D{} * 0.0;
    LaneSample<D, I> out;
    const std::vector<double>& knots = tf.knots();
    if (knots.size() <= 16) {
        I n = I{};
        for (double k : knots) n -= (zero + k) <= s;  // a true lane is -1
        out.interval = n;
    } else {
        for (int l = 0; l < W; ++l) out.interval[l] = static_cast<std::int64_t>(tf.interval_of(s[l]));
    }
    using Piece = TfPieces::Piece;
    const char* base = reinterpret_cast<const char*>(pieces.piece.data());
    const I at = out.interval * static_cast<std::int64_t>(sizeof(Piece));
    constexpr std::size_t lo = offsetof(Piece, lo), sigma = offsetof(Piece, sigma), dsigma = offsetof(Piece, dsigma);
    constexpr std::size_t rgb = offsetof(Piece, rgb), drgb = offsetof(Piece, drgb), next = sizeof(double);
    const D u = s - gather<D, I>(base + lo, at);
    out.sigma = gather<D, I>(base + sigma, at) + gather<D, I>(base + dsigma, at) * u;
    out.r = gather<D, I>(base + rgb, at) + gather<D, I>(base + drgb, at) * u;
    out.g = gather<D, I>(base + rgb + next, at) + gather<D, I>(base + drgb + next, at) * u;
    out.b = gather<D, I>(base + rgb + 2 * next, at) + gather<D, I>(base + drgb + 2 * next, at) * u;
    return out;
}

/// walk_one_grid for the W pixels `px` at once, their fragments in lockstep: lane l does
/// what walk_one_grid does for px[l], operation for operation (the same bits). The common
/// segment -- both ends in one transfer-function piece, optical depth at most sub_depth --
/// is integrated in the lanes; the others (a piece boundary crossed, a deeper segment, a
/// wall) by the scalar code for their lane alone.
template <class D, class I>
[[gnu::always_inline]] inline void walk_one_grid_lanes(const ShadeParams& P, const PixelWalk* px, PixelResult* out,
                                                       TileScratch& s) {
    constexpr int W = sizeof(D) / sizeof(double);
    static_assert(W == 4, "the fragment load below transposes 4 x 4");
    const TransferFunction& tf = *P.tf;
    const TfPieces& pieces = P.tf_pieces;
    const D zero = D{} * 0.0, one = zero + 1.0;
    D T = one, cr = zero, cg = zero, cb = zero;  // the accumulators
    D z_prev = zero, scale = zero;
    // The sample behind the previous fragment (start.value always; the rest when sampled).
    D start_value = zero, start_sigma = zero, start_r = zero, start_g = zero, start_b = zero;
    I start_interval = I{}, start_sampled = I{}, clear = I{}, inside = I{}, done = I{};
    std::size_t n_max = 0;
    I n = I{};
    for (int l = 0; l < W; ++l) {
        scale[l] = px[l].length_scale;
        n[l] = static_cast<std::int64_t>(px[l].n);
        n_max = std::max(n_max, px[l].n);
    }
    // Per lane, counted as -1 a time (a true mask lane is -1).
    I segments = I{}, transparent = I{}, terminated = I{};
    auto any = [](I m) {
        std::int64_t a = 0;
        for (int l = 0; l < W; ++l) a |= m[l];
        return a != 0;
    };
    static constexpr Fragment none_left{};  // what a lane whose walk has ended reads
    for (std::size_t j = 0; j < n_max; ++j) {
        const I active = ~done & (static_cast<std::int64_t>(j) < n);
        if (!any(active)) break;
        const Fragment* at[W];
        for (int l = 0; l < W; ++l)
            at[l] = active[l] ? px[l].frag + static_cast<std::uint32_t>(px[l].order[j]) : &none_left;
        // The four fragments as rows of 4 floats, transposed: depth, front, back, and the
        // part | flags << 16 | pixel << 24 word (Fragment's layout, little-endian).
        typedef float f4 __attribute__((vector_size(16)));
        typedef std::uint32_t u4 __attribute__((vector_size(16)));
        f4 r[4];
        for (int l = 0; l < 4; ++l) std::memcpy(&r[l], at[l], sizeof(f4));
        const f4 t0 = __builtin_shufflevector(r[0], r[1], 0, 4, 1, 5), t1 = __builtin_shufflevector(r[2], r[3], 0, 4, 1, 5);
        const f4 t2 = __builtin_shufflevector(r[0], r[1], 2, 6, 3, 7), t3 = __builtin_shufflevector(r[2], r[3], 2, 6, 3, 7);
        const D z = __builtin_convertvector(__builtin_shufflevector(t0, t1, 0, 1, 4, 5), D);
        const D front = __builtin_convertvector(__builtin_shufflevector(t0, t1, 2, 3, 6, 7), D);
        const D back = __builtin_convertvector(__builtin_shufflevector(t2, t3, 0, 1, 4, 5), D);
        const u4 tail = reinterpret_cast<u4>(__builtin_shufflevector(t2, t3, 2, 3, 6, 7));
        const I flags = __builtin_convertvector((tail >> 16) & 0xffu, I);
        const I seg = active & (inside > 0) & (z > z_prev);
        const I finite_start = (start_value - start_value) == zero, finite_front = (front - front) == zero;
        const I trans = seg & (clear | ~finite_start | ~finite_front);
        const I integ = seg & ~trans;  // end_sampled, in walk_one_grid's words
        segments += seg;
        transparent += trans;
        // The samples: behind the previous fragment where not yet taken, in front of this one.
        const I resample = integ & ~start_sampled;
        if (any(resample)) {
            const LaneSample<D, I> a = sample_tf_lanes<D, I>(tf, pieces, start_value);
            start_interval = resample ? a.interval : start_interval;
            start_sigma = resample ? a.sigma : start_sigma;
            start_r = resample ? a.r : start_r;
            start_g = resample ? a.g : start_g;
            start_b = resample ? a.b : start_b;
        }
        const LaneSample<D, I> e = sample_tf_lanes<D, I>(tf, pieces, integ ? front : zero);
        const I end_interval = e.interval;
        const D end_sigma = e.sigma, end_r = e.r, end_g = e.g, end_b = e.b;
        I clear_piece = I{};
        for (int l = 0; l < W; ++l) clear_piece[l] = pieces.piece[static_cast<std::size_t>(end_interval[l])].clear ? -1 : 0;
        // integrate_sampled_segment, lane by lane.
        const D length = (z - z_prev) * scale;
        const I positive = integ & (length > zero);
        const I same = positive & (start_interval == end_interval);
        const I split = positive & ~same;
        const I none = same & (clear_piece | ((start_sigma <= zero) & (end_sigma <= zero)));
        const I piece = same & ~none;
        transparent += (integ & ~positive) + none;
        // integrate_shallow_piece
        const D alpha = start_sigma * length, eta = 0.5 * (end_sigma - start_sigma) * length;
        const D tau = alpha + eta;
        const I tiny = tau <= small_depth, small = ~tiny & (tau <= sub_depth);
        const I shallow = piece & (tiny | small);
        const I slow = split | (piece & ~shallow);
        if (any(shallow)) {
            const D em1 = tiny ? expm1_tiny(-tau) : expm1_small(-tau);
            const D mean = tiny ? mean_expm1_series(alpha, eta) : mean_expm1_lobatto(alpha, eta, em1);
            const D w1 = mean - em1, w0 = -mean;
            cr = shallow ? cr + T * (end_r * w1 + start_r * w0) : cr;
            cg = shallow ? cg + T * (end_g * w1 + start_g * w0) : cg;
            cb = shallow ? cb + T * (end_b * w1 + start_b * w0) : cb;
            T = shallow ? T + T * em1 : T;
        }
        for (int l = 0; l < W; ++l) {
            if (!slow[l]) continue;
            RayAccumulator acc;
            acc.color = {cr[l], cg[l], cb[l]};
            acc.transmittance = T[l];
            TfSample a, b;
            a.value = start_value[l], a.interval = static_cast<std::size_t>(start_interval[l]), a.sigma = start_sigma[l];
            a.rgb = {start_r[l], start_g[l], start_b[l]};
            b.value = front[l], b.interval = static_cast<std::size_t>(end_interval[l]), b.sigma = end_sigma[l];
            b.rgb = {end_r[l], end_g[l], end_b[l]};
            if (integrate_sampled_segment(pieces, a, b, length[l], acc) == 0) --transparent[l];
            cr[l] = acc.color.r, cg[l] = acc.color.g, cb[l] = acc.color.b, T[l] = acc.transmittance;
        }
        // A wall ends its lane's ray.
        const I opaque = active & ((flags & std::int64_t{frag_opaque}) != 0);
        for (int l = 0; l < W; ++l) {
            if (!opaque[l]) continue;
            const glm::dvec3 c = T[l] * static_cast<double>(at[l]->back) * P.opaque_rgb[at[l]->part];
            cr[l] += c.r, cg[l] += c.g, cb[l] += c.b;
            T[l] = 0.0;
            --terminated[l];
        }
        done |= opaque;
        const I go = active & ~opaque;
        const I enter = go & ((flags & std::int64_t{frag_enter}) != 0);
        const I leave = go & ~enter & ((flags & std::int64_t{frag_exit}) != 0) & (inside > 0);
        inside = inside + (enter & 1) - (leave & 1);
        z_prev = go ? z : z_prev;
        const I not_exit = go & ((flags & std::int64_t{frag_exit}) == 0);
        clear = not_exit ? (flags & std::int64_t{frag_clear_behind}) != 0 : clear;
        const I keep_end = go & integ & (back == front);
        const I restart = go & ~keep_end;
        start_value = keep_end ? front : restart ? back : start_value;
        start_interval = keep_end ? end_interval : start_interval;
        start_sigma = keep_end ? end_sigma : start_sigma;
        start_r = keep_end ? end_r : start_r;
        start_g = keep_end ? end_g : start_g;
        start_b = keep_end ? end_b : start_b;
        start_sampled = keep_end ? keep_end : restart ? I{} : start_sampled;
        const I stop = go & (T <= zero + P.termination_transmittance);
        terminated += stop;
        done |= stop;
    }
    for (int l = 0; l < W; ++l) {
        s.segments += static_cast<std::size_t>(-segments[l]);
        s.segments_transparent += static_cast<std::size_t>(-transparent[l]);
        s.rays_terminated += static_cast<std::size_t>(-terminated[l]);
    }
    for (int l = 0; l < W; ++l) {
        out[l] = PixelResult{};
        out[l].color = {cr[l], cg[l], cb[l]};
        out[l].transmittance = T[l];
    }
}

[[gnu::target("avx2")]] void walk_one_grid_4(const ShadeParams& P, const PixelWalk* px, PixelResult* out,
                                             TileScratch& s) {
    walk_one_grid_lanes<d4, i4>(P, px, out, s);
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
    // Sorts pixel (x, y)'s fragments; its walk's input.
    auto prepare = [&](int x, int y) {
        const std::size_t p = static_cast<std::size_t>((y - y0) * tile_size + (x - x0));
        const std::uint32_t b = s.pixel_start[p], e = s.pixel_start[p + 1];
        s.max_pixel_fragments = std::max<std::size_t>(s.max_pixel_fragments, e - b);
        PixelWalk w;
        if (e == b) return w;
        for (std::uint32_t i = b; i < e; ++i) s.keys[i] = sort_key(s.by_pixel[i].depth, near, i - b);
        sort_keys(s.keys.data() + b, e - b);
        if (cam.perspective) {
            const double u = (x + 0.5 - 0.5 * cam.width) / cam.scale_x;
            const double v = (0.5 * cam.height - (y + 0.5)) / cam.scale_y;
            w.length_scale = std::sqrt(1.0 + u * u + v * v);
        }
        w.frag = s.by_pixel.data() + b;
        w.order = s.keys.data() + b;
        w.n = e - b;
        return w;
    };
    auto write = [&](int x, int y, const PixelResult& r) {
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
    };
    static const bool have_avx2 = __builtin_cpu_supports("avx2");
    if (one_grid && !P.xray && P.pixel_lanes == 4 && have_avx2) {
        // A row's pixels 4 at a time (past the image's edge, empty lanes).
        PixelWalk walks[4];
        PixelResult results[4];
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; x += 4) {
                for (int l = 0; l < 4; ++l) walks[l] = x + l < x1 ? prepare(x + l, y) : PixelWalk{};
                walk_one_grid_4(P, walks, results, s);
                for (int l = 0; l < 4 && x + l < x1; ++l) write(x + l, y, results[l]);
            }
        return;
    }
    for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
            const PixelWalk w = prepare(x, y);
            PixelResult r;
            if (w.n) {
                if (!one_grid) r = walk(cache, P, w.frag, w.order, w.n, w.length_scale, s);
                else if (!P.xray) r = walk_one_grid(P, w.frag, w.order, w.n, w.length_scale, s);
                else if (P.n_ramps == 1) r = walk_one_grid_xray<1>(P, w.frag, w.order, w.n, w.length_scale, s);
                else if (P.n_ramps == 2) r = walk_one_grid_xray<2>(P, w.frag, w.order, w.n, w.length_scale, s);
                else if (P.n_ramps == 3) r = walk_one_grid_xray<3>(P, w.frag, w.order, w.n, w.length_scale, s);
                else r = walk_one_grid_xray<4>(P, w.frag, w.order, w.n, w.length_scale, s);
            }
            write(x, y, r);
        }
    }
}

}  // namespace polyvol::render_detail
