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

#include "integration_kernels.hpp"
#include "polyvol/render/renderer.hpp"

namespace polyvol::render_detail {

inline constexpr int tile_size = 16;         // pixels a side: a pixel index fits one byte
// Vertices snap to 1/16384 pixel. With |coordinates| below guard_pixels * subpixel = 2^30,
// edge functions (products of two differences) stay below 2^62: exact in int64.
inline constexpr int subpixel_bits = 14;
inline constexpr std::int64_t subpixel = std::int64_t{1} << subpixel_bits;
inline constexpr double guard_pixels = 65536.0;  // |screen coordinate| beyond: culled as outside

enum FaceFlag : std::uint8_t { face_boundary = 1, face_opaque = 2 };
/// frag_clear_behind: the cell the ray enters through this fragment has zero extinction
/// over its whole value range, so the span to the next fragment is empty (faces between
/// two such cells are not drawn at all).
enum FragFlag : std::uint8_t { frag_enter = 1, frag_exit = 2, frag_opaque = 4, frag_clear_behind = 8 };

/// One volume grid or opaque surface ("part") of the scene.
struct Part {
    std::span<const glm::dvec3> positions;
    const Topology* topology = nullptr;  // grids: for near-plane caps (cell cross-sections)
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
    std::vector<std::size_t> nonfinite;    // per grid: NaN or infinite values of the field
    // Per face (all parts, in order): its triangles first_tri(f) .. end_tri(f). When every
    // face has the same number (a tetrahedral mesh: one; hexahedral: two) that is
    // tris_per_face and tri_begin is empty: a face's triangles are found without a read that
    // the cull and tile passes would wait on for each face.
    std::vector<Index> tri_begin;
    Index tris_per_face = 0;
    Index first_tri(Index f) const { return tris_per_face ? f * tris_per_face : tri_begin[f]; }
    Index end_tri(Index f) const { return tris_per_face ? (f + 1) * tris_per_face : tri_begin[f + 1]; }
    std::vector<std::uint16_t> face_part;
    std::vector<std::uint8_t> face_flags;
    std::vector<std::uint8_t> face_active;  // the decimation mask, 1 = draw
    /// Cell-constant data: values of the cells on side 0 and side 1 of each face (a boundary
    /// face repeats its one cell). Empty with vertex data.
    std::vector<std::array<float, 2>> face_side_value;
    std::vector<std::array<Index, 3>> tris;  // global vertex indices, the face's orientation
    /// Empty-space skipping: per face the cells on its sides 0 and 1 (scene-wide cell
    /// numbers, invalid_index on the boundary and for surfaces), and per cell the range of
    /// the field over it (NaN when a value is not finite: never empty).
    std::vector<std::array<Index, 2>> face_cells;
    std::vector<std::array<float, 2>> cell_range;
    std::size_t n_inactive = 0;  // faces off in the decimation masks
    std::uint64_t mask_version = 0;  // counts set_face_active calls
    std::vector<float> vertex_value;          // per global vertex (0 on surfaces)
    /// Cell-constant data: per grid, the value of each cell (near-plane caps). Else empty.
    std::vector<std::vector<float>> cell_value;
    Index n_vertices = 0;
    double setup_seconds = 0.0;
};

enum VertexState : std::uint8_t { vertex_ok = 0, vertex_behind = 1, vertex_beyond_guard = 2 };

struct ProjectedVertex {
    std::int32_t x, y;   // screen position, 1/subpixel pixel
    float depth;         // along the view direction, grid units
    float inv_depth;     // 1 / depth (perspective)
    float value;         // SceneCache::vertex_value, beside the rest: one cache line a vertex
    std::uint8_t state;  // VertexState: behind the near plane, or beyond the guard band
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
    std::vector<Fragment> by_pixel; // pooled: the tile's fragments grouped by pixel (composite_tile)
    std::size_t raw_count = 0;
    std::vector<std::uint32_t> pixel_start;
    std::vector<std::uint64_t> keys;
    std::vector<std::int32_t> next_same;   // next fragment of the same part
    std::vector<std::int32_t> last_of_part;
    std::vector<std::int32_t> inside;
    std::vector<std::int32_t> last_index;
    std::vector<std::uint8_t> clear_behind;
    std::vector<std::uint16_t> active;
    std::vector<double> s0, s1;
    std::size_t fragments = 0, rays_terminated = 0, segments = 0, segments_transparent = 0;
    std::size_t max_pixel_fragments = 0;
};

/// A drawn face, or one triangle set up ahead (a near-plane cap, a piece of a clipped face),
/// and the tiles it covers.
struct BinItem {
    std::uint32_t ref;  // face index, or extra_bit | index into Frame::extra
    std::uint16_t tx0, tx1, ty0, ty1;
};
inline constexpr std::uint32_t extra_bit = 0x80000000u;

/// Calls f(tile) for each tile the item covers, row by row (`tiles_x` tiles a row).
template <class F>
inline void for_each_tile(const BinItem& item, int tiles_x, F&& f) {
    for (int ty = item.ty0; ty <= item.ty1; ++ty)
        for (int tx = item.tx0; tx <= item.tx1; ++tx) f(static_cast<std::size_t>(ty * tiles_x + tx));
}

struct CullCounts {
    std::size_t drawn = 0, empty = 0, inactive = 0, behind = 0, outside = 0, no_pixel = 0, triangles = 0;
    std::size_t clipped = 0, cap_triangles = 0;
};

/// Per-frame pooled buffers.
struct Frame {
    CameraFrame camera;
    int tiles_x = 0, tiles_y = 0;
    std::vector<ProjectedVertex> vertices;
    /// Per part: vertices behind the near plane this frame (a grid with some behind and some
    /// in front gets near-plane caps).
    std::vector<std::size_t> part_behind;
    std::vector<std::vector<TriSetup>> cap_tris;     // per grid and chunk of cells
    /// Per chunk of faces, in face order: an item per drawn face, or per triangle of a face
    /// the clipper cut or of every face while store_setups (its set-up in chunk_extra, then
    /// in `extra`). Faces without stored set-ups are set up again in each tile they cover,
    /// so what a frame holds for them is one 12-byte item and its tile entries.
    std::vector<std::vector<BinItem>> chunk_items;
    std::vector<std::vector<TriSetup>> chunk_extra;
    std::vector<BinItem> cap_items;                  // the caps, ahead of every face
    std::vector<TriSetup> extra;                     // caps, then each chunk's kept set-ups
    const std::uint8_t* face_clear_used = nullptr;   // what cull_and_setup was given
    bool store_setups = true;                        // this frame keeps every triangle's set-up
    std::vector<CullCounts> chunk_counts;
    std::vector<std::uint32_t> tile_start;           // tiles + 1
    std::vector<std::uint32_t> tile_items;           // BinItem refs, per tile in order
    /// Binning: the cull pass works on groups of consecutive chunks, group g being chunks
    /// bin_group_begin[g] .. bin_group_begin[g + 1], and counts each group's items per tile
    /// while they are in cache: bin_offset[(g + 1) * tiles + tile] (row 0: the caps).
    /// bin_items turns the counts into offsets and fills.
    std::vector<std::uint32_t> bin_group_begin;
    std::vector<std::uint32_t> bin_offset;
    /// Empty-space skipping, rebuilt when the transfer function's opacity changes: per face,
    /// bit s set when the cell on side s is empty (zero extinction over its value range, or
    /// no cell). `face_clear_for` holds the knots and extinctions it was built for.
    std::vector<std::uint8_t> face_clear;
    std::vector<double> face_clear_for;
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

/// The transfer function at one scalar value: its interval (TransferFunction::interval_of)
/// and the extinction and colour there.
struct TfSample {
    double value = 0.0;
    std::size_t interval = 0;
    double sigma = 0.0;
    glm::dvec3 rgb{0.0};
};

inline TfSample sample_tf(const TransferFunction& tf, const TfPieces& pieces, double s) {
    TfSample out;
    out.value = s;
    out.interval = tf.interval_of(s);
    const TfPieces::Piece& p = pieces.piece[out.interval];
    const double u = s - p.lo;
    out.sigma = p.sigma + p.dsigma * u;
    out.rgb = p.rgb + p.drgb * u;
    return out;
}

/// One linear piece (extinction a -> b, colour c0 -> c1, length L), inline when shallow.
inline void integrate_piece(double a, double b, const glm::dvec3& c0, const glm::dvec3& c1, double L,
                            RayAccumulator& acc) {
    if (!integrate_shallow_piece(a, b, c0, c1, L, acc)) {
        RayAccumulator deep = acc;  // a copy: acc's address must not escape the hot loop
        integrate_linear_piece(a, b, c0, c1, L, deep);
        acc = deep;
    }
}

/// integrate_segment for a segment whose ends lie in different intervals, inline: split
/// where the scalar crosses the knots between them, in the order the segment meets them.
/// Returns the number of pieces with extinction.
inline int integrate_split_segment(const TfPieces& pieces, const TfSample& s0, const TfSample& s1, double length,
                                   RayAccumulator& acc) {
    // Knot k is where piece k + 1 starts: value lo, extinction sigma, colour rgb.
    const TfPieces::Piece* knot = pieces.piece.data() + 1;
    const double t_per_value = length / (s1.value - s0.value);
    double t_prev = 0.0, sigma = s0.sigma;
    glm::dvec3 rgb = s0.rgb;
    int n = 0;
    auto piece_to = [&](double t, double sigma_next, const glm::dvec3& rgb_next) {
        const double L = t - t_prev;
        if ((sigma > 0.0 || sigma_next > 0.0) && L > 0.0) {
            integrate_piece(sigma, sigma_next, rgb, rgb_next, L, acc);
            ++n;
        }
        t_prev = t;
        sigma = sigma_next;
        rgb = rgb_next;
    };
    if (s1.interval > s0.interval) {
        for (std::size_t k = s0.interval; k < s1.interval; ++k)
            piece_to((knot[k].lo - s0.value) * t_per_value, knot[k].sigma, knot[k].rgb);
    } else {
        for (std::size_t k = s0.interval; k-- > s1.interval;)
            piece_to((knot[k].lo - s0.value) * t_per_value, knot[k].sigma, knot[k].rgb);
    }
    piece_to(length, s1.sigma, s1.rgb);
    return n;
}

/// integrate_segment (segment_integration.hpp) from the samples at its ends, with its
/// common case inline: both ends in one transfer-function piece (a clear piece costs a
/// table look-up) of optical depth <= 0.5 (integration_kernels.hpp, the same kernels as the
/// library). Returns the number of pieces with extinction, as integrate_segment does.
inline int integrate_sampled_segment(const TfPieces& pieces, const TfSample& s0, const TfSample& s1, double length,
                                     RayAccumulator& acc) {
    if (!(length > 0.0)) return 0;
    if (s0.interval != s1.interval) return integrate_split_segment(pieces, s0, s1, length, acc);
    if (pieces.piece[s1.interval].clear || (s0.sigma <= 0.0 && s1.sigma <= 0.0)) return 0;
    integrate_piece(s0.sigma, s1.sigma, s0.rgb, s1.rgb, length, acc);
    return 1;
}

/// What the compositor needs to know about the frame.
struct ShadeParams {
    bool xray = false;
    bool skip_empty = false;  // Frame::face_clear is valid and fragments carry frag_clear_behind
    const TransferFunction* tf = nullptr;
    TfPieces tf_pieces;
    std::array<XrayRamp, Renderer::max_xray_ramps> ramps{};
    std::size_t n_ramps = 0;
    OverlapRule overlap = OverlapRule::average;
    std::vector<int> priority;  // per grid
    double termination_transmittance = 0.0;
    glm::dvec3 background{0.0};
    std::vector<glm::dvec3> opaque_rgb;  // per part
    std::size_t max_stored_setup_bytes = 0;
    int pixel_lanes = 4;  // RenderOptions::pixel_lanes
};

// projection.cpp
void project_vertices(const SceneCache& cache, Frame& frame);
/// Culls faces and makes their bin items; faces crossing the near plane or the guard band
/// are clipped, and grids cut by the near plane get caps (their cells' cross-sections at
/// the near plane, fragments that enter the grid there), first in the bins.
/// `face_clear` (Frame::face_clear, or null: no empty-space skipping): interior faces with
/// both sides empty are culled, the others mark fragments frag_clear_behind.
CullCounts cull_and_setup(const SceneCache& cache, Frame& frame, const std::uint8_t* face_clear,
                          std::size_t max_stored_setup_bytes);
// binning.cpp: the items to screen tiles, each tile keeping the items' order, from the
// counts cull_and_setup made (Frame::bin_offset).
void bin_items(Frame& frame);
/// ORs `bit` into out[t - first triangle of f] for each triangle t of face f that
/// cull_and_setup draws, in a frame that needs no clipping.
void mark_drawn_triangles(const SceneCache& cache, const Frame& frame, Index f, std::uint16_t bit, std::uint16_t* out);
// rasterize.cpp: the fragments of one tile into scratch.raw[0, raw_count); returns raw_count.
// `item_ends`, when given, receives after each of the tile's items the fragment count so far.
std::size_t rasterize_tile(const SceneCache& cache, const Frame& frame, int tile, TileScratch& scratch,
                           std::vector<std::uint32_t>* item_ends = nullptr);
// composite.cpp: sorts scratch.raw[0, raw_count) per pixel and writes the tile's pixels.
void composite_tile(const SceneCache& cache, const Frame& frame, const ShadeParams& params,
                    int tile, TileScratch& scratch, Image* image, XrayImage* xrays);

}  // namespace polyvol::render_detail

namespace polyvol::render_detail {
/// One view of Renderer::keep_views: its frame rasterised with every face drawn and no
/// empty-space culling. Fragments carry frag_clear_behind where the ray goes on into the
/// face's side 0 (render_kept_xray sets the bit from the current empty cells); per tile,
/// its items that made fragments (faces, in bin order) and each item's fragments.
struct KeptView {
    Camera camera;
    bool kept = false;  // false: rendered afresh
    CameraFrame frame;
    int tiles_x = 0, tiles_y = 0;
    std::vector<std::uint32_t> tile_item_start;  // tiles + 1, into item_face
    std::vector<Index> item_face;
    std::vector<std::uint32_t> item_fragment_start;  // items + 1, into fragments
    std::vector<Fragment> fragments;
    std::size_t bytes() const {
        return fragments.size() * sizeof(Fragment) + item_face.size() * 8 + tile_item_start.size() * 4;
    }
};

struct KeptViews {
    static constexpr std::size_t max_views = 16;  // bits of triangle_views
    std::vector<KeptView> views;
    std::uint64_t id = 0;
    /// Per triangle, bit v: view v's frame (every face active) draws it. The face counts of
    /// a kept frame come from these.
    std::vector<std::uint16_t> triangle_views;
    /// The counts under the current masks and empty cells, and what they were counted for
    /// (Frame::face_clear_for, or the mask version without empty-space skipping).
    std::vector<double> counts_for;
    std::size_t empty_faces = 0;
    std::array<std::size_t, max_views> faces_drawn{}, triangles_drawn{};
    std::size_t bytes() const {
        std::size_t b = triangle_views.size() * sizeof(std::uint16_t);
        for (const KeptView& K : views) b += K.bytes();
        return b;
    }
};
}  // namespace polyvol::render_detail

namespace polyvol {
struct Renderer::Impl {
    const Scene* scene = nullptr;
    RenderSetup setup;
    render_detail::SceneCache cache;
    render_detail::Frame frame;
    render_detail::KeptViews kept;
};
}  // namespace polyvol
