// SPDX-License-Identifier: MIT
#pragma once
/// Internal state of the renderer: the view-independent cache (SceneCache) and the per-frame
/// pooled buffers (Frame), shared by projection.cpp, binning.cpp, rasterize.cpp and
/// composite.cpp.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <tbb/enumerable_thread_specific.h>

#include "polyvol/render/renderer.hpp"

namespace polyvol::render_detail {

inline constexpr int tile_size = 16;         // pixels a side: a pixel index fits one byte
// Vertices snap to 1/16384 pixel. With |coordinates| below guard_pixels * subpixel = 2^30,
// edge functions (products of two differences) stay below 2^62: exact in int64.
inline constexpr int subpixel_bits = 14;
inline constexpr std::int64_t subpixel = std::int64_t{1} << subpixel_bits;
inline constexpr double guard_pixels = 65536.0;  // |screen coordinate| beyond: culled as outside

enum FaceFlag : std::uint8_t { face_boundary = 1, face_opaque = 2 };
enum FragFlag : std::uint8_t { frag_enter = 1, frag_exit = 2, frag_opaque = 4 };

/// One volume grid or opaque surface ("part") of the scene.
struct Part {
    std::span<const glm::dvec3> positions;
    Index vertex_begin = 0;
    Index face_begin = 0;
    Index face_end = 0;
    bool surface = false;
    bool cell_constant = false;  // the field is constant per cell on this grid
    glm::dvec3 rgb{0.8};  // surfaces
};

/// What does not depend on the view: built once by the Renderer's constructor.
struct SceneCache {
    std::vector<Part> parts;      // grids first (scene order), then surfaces
    std::size_t n_grids = 0;
    std::vector<std::string> association;  // per grid
    // Per face (all parts, in order): its triangles tri_begin[f] .. tri_begin[f + 1].
    std::vector<Index> tri_begin;
    std::vector<std::uint16_t> face_part;
    std::vector<std::uint8_t> face_flags;
    std::vector<std::uint8_t> face_active;  // the decimation mask, 1 = draw
    /// Cell-constant data: values of the cells on side 0 and side 1 of each face (a boundary
    /// face repeats its one cell). Empty with vertex data.
    std::vector<std::array<float, 2>> face_side_value;
    std::vector<std::array<Index, 3>> tris;  // global vertex indices, the face's orientation
    std::vector<float> vertex_value;          // per global vertex (0 on surfaces)
    Index n_vertices = 0;
    double setup_seconds = 0.0;
};

struct ProjectedVertex {
    std::int32_t x, y;   // screen position, 1/subpixel pixel
    float depth;         // along the view direction, grid units
    float inv_depth;     // 1 / depth (perspective)
    std::uint8_t state;  // 0 ok, 1 behind the eye, 2 beyond the guard band
};

/// A triangle ready to rasterise, counter-clockwise on screen (y down: positive area).
struct TriSetup {
    std::int32_t x[3], y[3];
    float depth[3];   // orthographic: depth; perspective: 1 / depth
    float value[3];   // orthographic: value; perspective: value / depth
    float front, back;  // cell-constant values; `back` is the shade of an opaque triangle
    std::uint16_t part;
    std::uint8_t flags;     // FragFlag bits
    std::uint8_t interpolate;  // 1: value[] interpolates; 0: front / back are constant
    std::int16_t px0, px1, py0, py1;  // pixel range whose centres the bounding box holds
};

/// One fragment: 16 bytes.
struct Fragment {
    float depth;
    float front;   // scalar just in front of the face
    float back;    // scalar just behind it (the shade, when opaque)
    std::uint16_t part;
    std::uint8_t flags;
    std::uint8_t pixel;  // index within the tile
};

/// Per-thread pooled buffers for tile work.
struct TileScratch {
    std::vector<Fragment> raw;      // pooled: only the first raw_count are this tile's
    std::size_t raw_count = 0;
    std::vector<Fragment> sorted;
    std::vector<std::uint32_t> pixel_start;
    std::vector<std::uint64_t> keys;
    std::vector<std::int32_t> next_same;   // next fragment of the same part
    std::vector<std::int32_t> last_of_part;
    std::vector<std::int32_t> inside;
    std::vector<std::int32_t> last_index;
    std::vector<std::uint16_t> active;
    std::vector<double> s0, s1;
    std::size_t fragments = 0, rays_terminated = 0, segments = 0, segments_transparent = 0;
};

struct CullCounts {
    std::size_t drawn = 0, inactive = 0, behind = 0, outside = 0, no_pixel = 0, triangles = 0;
};

/// Per-frame pooled buffers.
struct Frame {
    CameraFrame camera;
    int tiles_x = 0, tiles_y = 0;
    std::vector<ProjectedVertex> vertices;
    std::vector<std::vector<TriSetup>> chunk_tris;  // per chunk of faces
    std::vector<CullCounts> chunk_counts;
    std::vector<TriSetup> tris;                      // all drawn triangles, in face order
    std::vector<std::uint32_t> tile_start;           // tiles + 1
    std::vector<std::uint32_t> tile_tris;            // triangle indices, per tile in order
    tbb::enumerable_thread_specific<TileScratch> scratch;
};

/// The transfer function's pieces as constants for the hot path: on interval i (values in
/// [knots[i-1], knots[i]), 0 below the first knot, n from the last on) extinction and colour
/// are base + slope * (s - lo). `clear`: zero extinction on the whole interval.
struct TfPieces {
    struct Piece {
        double lo, sigma, dsigma;
        glm::dvec3 rgb, drgb;
        bool clear;
    };
    std::vector<Piece> piece;  // knots + 1

    void build(const TransferFunction& tf) {
        const auto& kv = tf.knots();
        const auto& ks = tf.knot_extinction();
        const auto& kc = tf.knot_rgb();
        const auto& kinv = tf.knot_inverse_width();
        const std::size_t n = kv.size();
        piece.assign(n + 1, Piece{});
        piece[0] = {kv[0], ks[0], 0.0, kc[0], glm::dvec3(0.0), ks[0] <= 0.0};
        piece[n] = {kv[n - 1], ks[n - 1], 0.0, kc[n - 1], glm::dvec3(0.0), ks[n - 1] <= 0.0};
        for (std::size_t i = 1; i < n; ++i)
            piece[i] = {kv[i - 1], ks[i - 1], (ks[i] - ks[i - 1]) * kinv[i], kc[i - 1], (kc[i] - kc[i - 1]) * kinv[i],
                        ks[i - 1] <= 0.0 && ks[i] <= 0.0};
    }
};

/// integrate_segment (segment_integration.hpp) with its common case inlined: both ends in one
/// transfer-function piece. A clear piece costs a table look-up; optical depth up to 0.01
/// (most segments of a fine grid) is integrated here by the same cubic Taylor series as
/// integrate_linear_piece, without a division; everything else goes to the library
/// functions. Returns the number of pieces with extinction, as integrate_segment does.
/// `last_s` / `last_i`: the previous segment's end value and its interval, reused when this
/// segment starts at that value (consecutive segments of a ray usually do).
inline int integrate_segment_fast(const TransferFunction& tf, const TfPieces& pieces, double s0, double s1,
                                  double length, RayAccumulator& acc, double& last_s, std::size_t& last_i) {
    if (!(length > 0.0)) return 0;
    const std::size_t i0 = s0 == last_s ? last_i : tf.interval_of(s0), i1 = tf.interval_of(s1);
    last_s = s1;
    last_i = i1;
    if (i0 != i1) return integrate_segment(tf, s0, s1, length, acc);
    const TfPieces::Piece& p = pieces.piece[i0];
    if (p.clear) return 0;
    const double u0 = s0 - p.lo, u1 = s1 - p.lo;
    const double a = p.sigma + p.dsigma * u0, b = p.sigma + p.dsigma * u1;  // extinction at the ends
    if (a <= 0.0 && b <= 0.0) return 0;
    const glm::dvec3 c0 = p.rgb + p.drgb * u0, c1 = p.rgb + p.drgb * u1;
    const double L = length;
    const double tau_total = 0.5 * (a + b) * L;
    if (!(tau_total <= 0.01)) {  // segment_integration.cpp's small_depth
        integrate_linear_piece(a, b, c0, c1, L, acc);
        return 1;
    }
    // 1 - T = -(e^-tau - 1) to tau^6 (relative truncation below 2e-16 at tau <= 0.01).
    const double x = -tau_total, x2 = x * x;
    const double em1 = x * ((1.0 + x * 0.5) + x2 * ((1.0 / 6.0 + x * (1.0 / 24.0)) + x2 * (1.0 / 120.0 + x * (1.0 / 720.0))));
    // (1 / L) integral_0^L (e^-tau - 1) dt with tau = a t + H t^2 / L, cubic Taylor series.
    const double H = 0.5 * (b - a);
    const double j1 = L * (a * 0.5 + H * (1.0 / 3.0));
    const double j2 = L * L * (a * a * (1.0 / 3.0) + a * H * 0.5 + H * H * 0.2);
    const double j3 = L * L * L * (a * a * a * 0.25 + a * a * H * 0.6 + a * H * H * 0.5 + H * H * H * (1.0 / 7.0));
    const double mean_em1 = -j1 + j2 * 0.5 - j3 * (1.0 / 6.0);
    const glm::dvec3 emission = c1 * (-em1) + (c1 - c0) * mean_em1;
    acc.color += acc.transmittance * emission;
    acc.transmittance *= 1.0 + em1;
    return 1;
}

/// What the compositor needs to know about the frame.
struct ShadeParams {
    bool xray = false;
    const TransferFunction* tf = nullptr;
    TfPieces tf_pieces;
    XrayRamp ramp;
    OverlapRule overlap = OverlapRule::average;
    std::vector<int> priority;  // per grid
    double termination_transmittance = 0.0;
    glm::dvec3 background{0.0};
    std::vector<glm::dvec3> opaque_rgb;  // per part
};

// projection.cpp
void project_vertices(const SceneCache& cache, Frame& frame);
CullCounts cull_and_setup(const SceneCache& cache, Frame& frame);
// binning.cpp
void bin_triangles(Frame& frame);
// rasterize.cpp: the fragments of one tile into scratch.raw[0, raw_count); returns raw_count.
std::size_t rasterize_tile(const Frame& frame, int tile, TileScratch& scratch);
// composite.cpp: sorts scratch.raw[0, raw_count) per pixel and writes the tile's pixels.
void composite_tile(const SceneCache& cache, const Frame& frame, const ShadeParams& params,
                    int tile, TileScratch& scratch, Image* image, XrayImage* xray);

}  // namespace polyvol::render_detail

namespace polyvol {
struct Renderer::Impl {
    const Scene* scene = nullptr;
    RenderSetup setup;
    render_detail::SceneCache cache;
    render_detail::Frame frame;
};
}  // namespace polyvol
