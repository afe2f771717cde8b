// SPDX-License-Identifier: MIT
// One frame: project, cull, bin, then tiles in parallel.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <atomic>
#include <chrono>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "frame.hpp"
#include "polyvol/mesh/error.hpp"

namespace polyvol {

using namespace render_detail;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// The tile pass's per-thread counts: cleared before it, added into the frame's stats after.
void clear_tile_counts(Frame& F) {
    for (auto& s : F.scratch) s.fragments = s.rays_terminated = s.segments = s.segments_transparent = s.max_pixel_fragments = 0;
}

void add_tile_counts(const Frame& F, FrameStats& st) {
    for (const auto& s : F.scratch) {
        st.fragments += s.fragments;
        st.rays_terminated += s.rays_terminated;
        st.segments += s.segments;
        st.segments_transparent += s.segments_transparent;
        st.max_pixel_fragments = std::max(st.max_pixel_fragments, s.max_pixel_fragments);
    }
}

FrameStats run_frame(Renderer::Impl& R, const Camera& camera, const ShadeParams& P, Image* image,
                     XrayImage* xrays) {
    const auto t0 = Clock::now();
    FrameStats st;
    Frame& F = R.frame;
    F.camera = camera_frame(camera);
    F.tiles_x = (camera.width + tile_size - 1) / tile_size;
    F.tiles_y = (camera.height + tile_size - 1) / tile_size;
    if (image) image->resize(camera.width, camera.height);
    for (std::size_t r = 0; xrays && r < P.n_ramps; ++r) xrays[r].resize(camera.width, camera.height);

    project_vertices(R.cache, F);
    const CullCounts cc =
        cull_and_setup(R.cache, F, P.skip_empty ? F.face_clear.data() : nullptr, P.max_stored_setup_bytes);
    st.project_seconds = seconds_since(t0);
    const auto t1 = Clock::now();
    bin_items(F);
    st.bin_seconds = seconds_since(t1);
    const auto t2 = Clock::now();

    clear_tile_counts(F);
    const int n_tiles = F.tiles_x * F.tiles_y;
    tbb::parallel_for(tbb::blocked_range<int>(0, n_tiles, 1), [&](const tbb::blocked_range<int>& r) {
        TileScratch& s = F.scratch.local();
        for (int tile = r.begin(); tile != r.end(); ++tile) {
            s.raw_count = 0;
            if (F.tile_start[static_cast<std::size_t>(tile)] != F.tile_start[static_cast<std::size_t>(tile) + 1])
                rasterize_tile(R.cache, F, tile, s);
            composite_tile(R.cache, F, P, tile, s, image, xrays);
        }
    });
    st.tile_seconds = seconds_since(t2);

    st.faces = R.cache.face_part.size();
    st.faces_drawn = cc.drawn;
    st.culled_empty = cc.empty;
    st.culled_inactive = cc.inactive;
    st.culled_behind = cc.behind;
    st.culled_outside = cc.outside;
    st.culled_no_pixel = cc.no_pixel;
    st.triangles_drawn = cc.triangles;
    st.faces_clipped = cc.clipped;
    st.cap_triangles = cc.cap_triangles;
    st.tiles = static_cast<std::size_t>(n_tiles);
    for (int i = 0; i < n_tiles; ++i)
        if (F.tile_start[static_cast<std::size_t>(i)] == F.tile_start[static_cast<std::size_t>(i) + 1]) ++st.tiles_empty;
    add_tile_counts(F, st);
    st.setups_stored = F.store_setups;
    st.total_seconds = seconds_since(t0);
    return st;
}

ShadeParams base_params(const Renderer::Impl& R, const RenderOptions& o) {
    ShadeParams P;
    P.overlap = o.overlap;
    const std::size_t G = R.cache.n_grids;
    if (!o.priority.empty() && o.priority.size() != G)
        throw Error("priority list has " + std::to_string(o.priority.size()) + " entries for " +
                    std::to_string(G) + " grids");
    P.priority.resize(G);
    for (std::size_t g = 0; g < G; ++g) P.priority[g] = o.priority.empty() ? -static_cast<int>(g) : o.priority[g];
    P.termination_transmittance = o.termination_opacity >= 1.0 ? -1.0 : 1.0 - o.termination_opacity;
    P.background = o.background;
    P.max_stored_setup_bytes = o.max_stored_setup_bytes;
    if (o.pixel_lanes != 1 && o.pixel_lanes != 4)
        throw Error("pixel lanes must be 1 or 4, got " + std::to_string(o.pixel_lanes));
    P.pixel_lanes = o.pixel_lanes;
    for (const Part& p : R.cache.parts) P.opaque_rgb.push_back(p.surface ? p.rgb : o.wall_rgb);
    return P;
}

/// Frame::face_clear for `tf` and the current masks, unless already built for both.
/// With a decimation mask the span behind a drawn face runs on through the faces the mask
/// removed, to the next drawn face: it stays inside the region of cells those faces join,
/// and its scalar (linear between two values of that region) stays inside the region's
/// range. So emptiness is decided per region: cells joined across inactive faces
/// (union-find), each region's range the union of its cells'. Without a mask every region
/// is one cell.
/// `key` identifies what decides emptiness (a tag, 0 colour or 1 x-ray, then the transfer
/// function's knots or the x-ray ramps); `empty_between(lo, hi)` says whether a scalar range
/// adds nothing.
template <class EmptyBetween>
void update_face_clear(const SceneCache& cache, Frame& F, std::vector<double> key, const EmptyBetween& empty_between) {
    key.push_back(static_cast<double>(cache.mask_version));
    if (key == F.face_clear_for && F.face_clear.size() == cache.face_cells.size()) return;
    const std::size_t n_cells = cache.cell_range.size();
    std::vector<Index> region(n_cells);
    for (std::size_t c = 0; c < n_cells; ++c) region[c] = static_cast<Index>(c);
    auto root = [&](Index c) {
        while (region[c] != c) c = region[c] = region[region[c]];  // path halving
        return c;
    };
    std::vector<std::array<float, 2>> range = cache.cell_range;
    if (cache.n_inactive > 0) {
        for (std::size_t f = 0; f < cache.face_cells.size(); ++f) {
            const auto [c0, c1] = cache.face_cells[f];
            if (cache.face_active[f] || c0 == invalid_index || c1 == invalid_index) continue;
            const Index a = root(c0), b = root(c1);
            if (a != b) region[std::max(a, b)] = std::min(a, b);
        }
        for (std::size_t c = 0; c < n_cells; ++c) {
            const Index r = root(static_cast<Index>(c));
            region[c] = r;  // flattened: every cell points at its root from here on
            if (r == c) continue;
            // NaN (a non-finite value) spreads: min/max with NaN first keep NaN.
            const float lo = range[c][0], hi = range[c][1];
            range[r][0] = std::isnan(lo) ? lo : std::min(range[r][0], lo);
            range[r][1] = std::isnan(hi) ? hi : std::max(range[r][1], hi);
        }
    }
    std::vector<std::uint8_t> region_clear(n_cells);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n_cells, 4096), [&](const auto& r) {
        for (std::size_t c = r.begin(); c != r.end(); ++c) {
            if (region[c] != c) continue;  // roots only
            const auto [lo, hi] = range[c];
            region_clear[c] = lo <= hi && empty_between(lo, hi);  // NaN: never empty
        }
    });
    F.face_clear.resize(cache.face_cells.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, F.face_clear.size(), 8192), [&](const auto& r) {
        for (std::size_t f = r.begin(); f != r.end(); ++f) {
            const auto [c0, c1] = cache.face_cells[f];
            // No cell (the outside): not empty. Boundary faces are never culled, and leaving
            // a grid marks no span.
            const bool clear0 = c0 != invalid_index && region_clear[region[c0]];
            const bool clear1 = c1 != invalid_index && region_clear[region[c1]];
            F.face_clear[f] = static_cast<std::uint8_t>(clear0 | (clear1 << 1));
        }
    });
    F.face_clear_for = std::move(key);
}

/// Empty-space skipping applies with one grid, or where overlapping grids do not average
/// their scalars (averaged with another grid's value, an empty cell's span may matter).
bool skips_empty(const SceneCache& c, const RenderOptions& options) {
    return options.skip_empty && !c.cell_range.empty() && (c.n_grids == 1 || options.overlap != OverlapRule::average);
}

}  // namespace

OverlapRule parse_overlap_rule(std::string_view name) {
    if (name == "average") return OverlapRule::average;
    if (name == "sum") return OverlapRule::sum;
    if (name == "priority") return OverlapRule::priority;
    throw Error("overlap rule '" + std::string(name) + "': it is average, sum or priority");
}

namespace {

/// A colour frame's transfer function, checked against the renderer's setup.
void check_transfer_function(const Renderer::Impl& R, const TransferFunction& tf) {
    if (!tf.field().empty() && tf.field() != R.setup.field)
        throw Error("transfer function is for field '" + tf.field() + "', the renderer was set up for '" +
                    R.setup.field + "'");
    if (tf.knots().empty()) throw Error("transfer function has no control points");
}

/// Frame::face_clear for a colour frame with `tf` under the current masks, where empty space
/// is skipped (returned): a grid's span behind an empty cell adds nothing, alone, as the
/// priority grid, or as one of summed media; averaged with another grid's value it may.
bool update_colour_face_clear(Renderer::Impl& R, const TransferFunction& tf, const RenderOptions& options) {
    if (!skips_empty(R.cache, options)) return false;
    std::vector<double> key{0.0};  // colour, then the knots and their extinctions
    key.insert(key.end(), tf.knots().begin(), tf.knots().end());
    key.insert(key.end(), tf.knot_extinction().begin(), tf.knot_extinction().end());
    update_face_clear(R.cache, R.frame, std::move(key), [&](double lo, double hi) { return tf.transparent_between(lo, hi); });
    return true;
}

}  // namespace

FrameStats Renderer::render(const Camera& camera, const TransferFunction& tf,
                            const RenderOptions& options, Image& out) {
    check_transfer_function(*impl_, tf);
    const auto t_start = Clock::now();
    ShadeParams P = base_params(*impl_, options);
    P.tf = &tf;
    P.tf_pieces.build(tf);
    P.skip_empty = update_colour_face_clear(*impl_, tf, options);
    const double empty_space_seconds = seconds_since(t_start);
    FrameStats st = run_frame(*impl_, camera, P, &out, nullptr);
    st.empty_space_seconds = empty_space_seconds;
    st.total_seconds += empty_space_seconds;
    return st;
}

FrameStats Renderer::render_xray(const Camera& camera, const XrayRamp& ramp,
                                 const RenderOptions& options, XrayImage& out) {
    return render_xray(camera, std::span<const XrayRamp>(&ramp, 1), options, std::span<XrayImage>(&out, 1));
}

namespace {

/// The x-ray frame's parameters, after checking the ramps, with Frame::face_clear built
/// for them and the current masks where empty space is skipped.
ShadeParams xray_params(Renderer::Impl& R, std::span<const XrayRamp> ramps, const RenderOptions& options,
                        std::size_t n_images) {
    if (ramps.empty() || ramps.size() > Renderer::max_xray_ramps)
        throw Error("x-ray needs 1 to " + std::to_string(Renderer::max_xray_ramps) + " ramps, not " +
                    std::to_string(ramps.size()));
    if (n_images != ramps.size())
        throw Error(std::to_string(ramps.size()) + " x-ray ramps for " + std::to_string(n_images) + " images");
    for (const XrayRamp& ramp : ramps)
        if (!std::isfinite(ramp.lo) || !std::isfinite(ramp.hi) || ramp.hi == ramp.lo)
            throw Error("x-ray ramp needs finite LO and HI, LO != HI");
    ShadeParams P = base_params(R, options);
    P.xray = true;
    std::copy(ramps.begin(), ramps.end(), P.ramps.begin());
    P.n_ramps = ramps.size();
    P.termination_transmittance = -1.0;
    // Empty-space skipping as in colour: a cell range on which every ramp is 0 adds exactly
    // 0 to every image, whether its faces are drawn or not (the CFD free stream, both ramps'
    // zero, is most of the blunt fin's faces).
    P.skip_empty = skips_empty(R.cache, options);
    if (P.skip_empty) {
        std::vector<double> key{1.0};  // x-ray, then the ramps
        for (const XrayRamp& r : ramps) key.insert(key.end(), {r.lo, r.hi});
        update_face_clear(R.cache, R.frame, std::move(key), [&](double lo, double hi) {
            for (const XrayRamp& r : ramps)
                if (r.hi > r.lo ? hi > r.lo : lo < r.lo) return false;  // rising: 0 up to lo; falling: 0 from lo
            return true;
        });
    }
    return P;
}

/// The cull pass's empty-space test (cull_and_setup): interior faces between two empty cells.
inline bool culled_as_empty(const SceneCache& c, const std::uint8_t* face_clear, Index f) {
    return face_clear && face_clear[f] == 3 && !(c.face_flags[f] & (face_boundary | face_opaque));
}

/// Frame::face_clear_used is set back to null when this goes: the buffer a pass over every
/// face was given dies with its caller, and the pointer must not outlive it.
struct ForgetFaceClear {
    Frame& F;
    ~ForgetFaceClear() { F.face_clear_used = nullptr; }
};

/// `camera`'s frame with every face active (the masks set aside for the pass), projected and
/// culled with `face_clear` as the cull pass takes it, in R.frame (the caller holds a
/// ForgetFaceClear while it rasterises). Returns false, with nothing culled, when a vertex
/// is behind the near plane. `all_active` holds a 1 a face.
bool cull_every_face(Renderer::Impl& R, const Camera& camera, const std::uint8_t* face_clear,
                     std::vector<std::uint8_t>& all_active, CullCounts& cc) {
    SceneCache& c = R.cache;
    Frame& F = R.frame;
    F.camera = camera_frame(camera);
    F.tiles_x = (camera.width + tile_size - 1) / tile_size;
    F.tiles_y = (camera.height + tile_size - 1) / tile_size;
    std::swap(c.face_active, all_active);
    bool behind = false;
    try {
        project_vertices(c, F);
        // A vertex behind the near plane: faces clipped or culled as behind, caps (which
        // read the frame's own empty cells).
        for (const std::size_t n : F.part_behind) behind |= n > 0;
        if (!behind) cc = cull_and_setup(c, F, face_clear, 0);
    } catch (...) {
        std::swap(c.face_active, all_active);
        throw;
    }
    std::swap(c.face_active, all_active);
    return !behind;
}

/// View `bit`'s frame of keep_views (every face active, no empty space culled), its drawn
/// triangles marked with `bit` in `triangle_views`.
/// `all_active` and `side0` hold a 1 a face (buffers of keep_views).
KeptView keep_view(Renderer::Impl& R, const Camera& camera, std::uint16_t bit, std::vector<std::uint16_t>& triangle_views,
                   std::vector<std::uint8_t>& all_active, const std::vector<std::uint8_t>& side0) {
    SceneCache& c = R.cache;
    Frame& F = R.frame;
    KeptView K;
    K.camera = camera;
    // Side 0 "empty" on every face: no face is culled, and frag_clear_behind marks the
    // fragments whose ray goes on into side 0. Not kept: a view the near plane cuts.
    CullCounts cc;
    const ForgetFaceClear forget{F};
    const bool culled = cull_every_face(R, camera, side0.data(), all_active, cc);
    K.frame = F.camera;
    K.tiles_x = F.tiles_x;
    K.tiles_y = F.tiles_y;
    if (!culled) return K;
    if (cc.clipped || cc.cap_triangles || cc.behind || cc.outside || !F.extra.empty()) return K;
    tbb::parallel_for(std::size_t(0), F.chunk_items.size(), [&](std::size_t chunk) {
        for (const BinItem& item : F.chunk_items[chunk]) {
            const Index f = static_cast<Index>(item.ref);
            mark_drawn_triangles(c, F, f, bit, triangle_views.data() + c.first_tri(f));
        }
    });
    bin_items(F);
    const int n_tiles = K.tiles_x * K.tiles_y;
    std::vector<std::vector<Fragment>> tile_fragments(static_cast<std::size_t>(n_tiles));
    std::vector<std::vector<std::uint32_t>> tile_ends(static_cast<std::size_t>(n_tiles));
    tbb::parallel_for(tbb::blocked_range<int>(0, n_tiles, 1), [&](const tbb::blocked_range<int>& r) {
        TileScratch& s = F.scratch.local();
        for (int tile = r.begin(); tile != r.end(); ++tile) {
            const std::size_t t = static_cast<std::size_t>(tile);
            s.raw_count = 0;
            if (F.tile_start[t] != F.tile_start[t + 1]) rasterize_tile(c, F, tile, s, &tile_ends[t]);
            tile_fragments[t].assign(s.raw.begin(), s.raw.begin() + static_cast<std::ptrdiff_t>(s.raw_count));
        }
    });
    // Per tile the items that made fragments (most faces of a large mesh cover a pixel
    // centre's box and no centre): the others add nothing to any image. Counted per tile,
    // then each tile's part filled in place, in parallel.
    const std::size_t n_t = tile_fragments.size();
    std::vector<std::size_t> item_at(n_t + 1, 0), fragment_at(n_t + 1, 0);
    tbb::parallel_for(std::size_t(0), n_t, [&](std::size_t t) {
        std::size_t n = 0;
        std::uint32_t prev = 0;
        for (const std::uint32_t end : tile_ends[t]) n += end != prev, prev = end;
        item_at[t + 1] = n;
        fragment_at[t + 1] = tile_fragments[t].size();
    });
    for (std::size_t t = 0; t < n_t; ++t) item_at[t + 1] += item_at[t], fragment_at[t + 1] += fragment_at[t];
    if (fragment_at[n_t] > UINT32_MAX) {  // beyond 32-bit offsets: not kept
        KeptView none;
        none.camera = camera;
        return none;
    }
    K.item_face.resize(item_at[n_t]);
    K.item_fragment_start.resize(item_at[n_t] + 1);
    K.item_fragment_start[0] = 0;
    K.fragments.resize(fragment_at[n_t]);
    K.tile_item_start.resize(n_t + 1);
    for (std::size_t t = 0; t <= n_t; ++t) K.tile_item_start[t] = static_cast<std::uint32_t>(item_at[t]);
    tbb::parallel_for(std::size_t(0), n_t, [&](std::size_t t) {
        const auto base = static_cast<std::uint32_t>(fragment_at[t]);
        std::size_t out = item_at[t];
        std::uint32_t prev = 0;
        for (std::uint32_t k = F.tile_start[t], i = 0; k < F.tile_start[t + 1]; ++k, ++i) {
            const std::uint32_t end = tile_ends[t][i];
            if (end == prev) continue;
            K.item_face[out] = static_cast<Index>(F.tile_items[k]);
            K.item_fragment_start[++out] = base + end;
            prev = end;
        }
        std::copy(tile_fragments[t].begin(), tile_fragments[t].end(),
                  K.fragments.begin() + static_cast<std::ptrdiff_t>(fragment_at[t]));
    });
    K.kept = true;
    return K;
}

/// KeptViews' face counts for the current masks and `face_clear` (null: no empty space
/// culled), unless counted for them already.
void update_kept_counts(const SceneCache& c, const Frame& F, KeptViews& kv, const std::uint8_t* face_clear) {
    std::vector<double> key = face_clear ? F.face_clear_for : std::vector<double>{-1.0, double(c.mask_version)};
    if (key == kv.counts_for) return;
    struct Counts {
        std::size_t empty = 0;
        std::array<std::size_t, KeptViews::max_views> faces{}, triangles{};
    };
    const Index n_faces = static_cast<Index>(c.face_active.size());
    const std::uint16_t* tv = kv.triangle_views.data();
    const Counts total = tbb::parallel_reduce(
        tbb::blocked_range<Index>(0, n_faces, 16384), Counts{},
        [&](const tbb::blocked_range<Index>& r, Counts n) {
            for (Index f = r.begin(); f != r.end(); ++f) {
                if (!c.face_active[f]) continue;
                if (culled_as_empty(c, face_clear, f)) {
                    ++n.empty;
                    continue;
                }
                std::uint16_t any = 0;
                for (Index t = c.first_tri(f); t < c.end_tri(f); ++t) {
                    any |= tv[t];
                    for (unsigned b = tv[t]; b; b &= b - 1) ++n.triangles[std::size_t(std::countr_zero(b))];
                }
                for (unsigned b = any; b; b &= b - 1) ++n.faces[std::size_t(std::countr_zero(b))];
            }
            return n;
        },
        [](Counts a, const Counts& b) {
            a.empty += b.empty;
            for (std::size_t v = 0; v < KeptViews::max_views; ++v) a.faces[v] += b.faces[v], a.triangles[v] += b.triangles[v];
            return a;
        });
    kv.empty_faces = total.empty;
    kv.faces_drawn = total.faces;
    kv.triangles_drawn = total.triangles;
    kv.counts_for = std::move(key);
}

}  // namespace

FrameStats Renderer::render_xray(const Camera& camera, std::span<const XrayRamp> ramps,
                                 const RenderOptions& options, std::span<XrayImage> out) {
    const auto t_start = Clock::now();
    const ShadeParams P = xray_params(*impl_, ramps, options, out.size());
    const double empty_space_seconds = seconds_since(t_start);
    FrameStats st = run_frame(*impl_, camera, P, nullptr, out.data());
    st.empty_space_seconds = empty_space_seconds;
    st.total_seconds += empty_space_seconds;
    return st;
}

std::size_t Renderer::keep_views(std::span<const Camera> cameras, std::size_t max_bytes) {
    KeptViews& kv = impl_->kept;
    const std::uint64_t id = kv.id + 1;
    kv = KeptViews{};
    kv.id = id;
    if (cameras.empty()) return 0;
    kv.triangle_views.assign(impl_->cache.tris.size(), 0);
    std::vector<std::uint8_t> all_active(impl_->cache.face_active.size(), 1);
    const std::vector<std::uint8_t> side0(impl_->cache.face_active.size(), 1);
    std::size_t bytes = kv.bytes(), kept = 0;
    for (std::size_t v = 0; v < cameras.size(); ++v) {
        KeptView K;
        K.camera = cameras[v];
        if (v < KeptViews::max_views) {
            const auto bit = static_cast<std::uint16_t>(1u << v);
            K = keep_view(*impl_, cameras[v], bit, kv.triangle_views, all_active, side0);
            if (K.kept && bytes + K.bytes() > max_bytes) {  // rendered afresh: its marks are never read
                K = KeptView{};
                K.camera = cameras[v];
            }
        }
        bytes += K.bytes();
        kept += K.kept;
        kv.views.push_back(std::move(K));
    }
    if (kept == 0) kv.triangle_views = {};
    return kept;
}

std::size_t Renderer::kept_view_count() const { return impl_->kept.views.size(); }

std::size_t Renderer::kept_view_bytes() const { return impl_->kept.bytes(); }

std::uint64_t Renderer::kept_views_id() const { return impl_->kept.id; }

FrameStats Renderer::render_kept_xray(std::size_t view, std::span<const XrayRamp> ramps, const RenderOptions& options,
                                      std::span<XrayImage> out) {
    KeptViews& kv = impl_->kept;
    if (view >= kv.views.size())
        throw Error("kept view " + std::to_string(view) + " of " + std::to_string(kv.views.size()));
    const KeptView& K = kv.views[view];
    if (!K.kept) return render_xray(K.camera, ramps, options, out);
    const auto t0 = Clock::now();
    const ShadeParams P = xray_params(*impl_, ramps, options, out.size());
    const SceneCache& c = impl_->cache;
    Frame& F = impl_->frame;
    const std::uint8_t* face_clear = P.skip_empty ? F.face_clear.data() : nullptr;
    update_kept_counts(c, F, kv, face_clear);
    FrameStats st;
    st.empty_space_seconds = seconds_since(t0);
    const auto t1 = Clock::now();
    F.camera = K.frame;
    F.tiles_x = K.tiles_x;
    F.tiles_y = K.tiles_y;
    for (std::size_t r = 0; r < P.n_ramps; ++r) out[r].resize(K.camera.width, K.camera.height);
    clear_tile_counts(F);
    const int n_tiles = K.tiles_x * K.tiles_y;
    std::vector<std::uint8_t> tile_empty(static_cast<std::size_t>(n_tiles));
    tbb::parallel_for(tbb::blocked_range<int>(0, n_tiles, 1), [&](const tbb::blocked_range<int>& range) {
        TileScratch& s = F.scratch.local();
        for (int tile = range.begin(); tile != range.end(); ++tile) {
            const std::size_t t = static_cast<std::size_t>(tile);
            // The fragments of the tile's faces the masks draw, in the order the tile's
            // rasteriser would make them, flagged as the cull pass would flag them.
            std::size_t n = 0;
            bool any = false;
            for (std::uint32_t k = K.tile_item_start[t]; k < K.tile_item_start[t + 1]; ++k) {
                const Index f = K.item_face[k];
                if (!c.face_active[f] || culled_as_empty(c, face_clear, f)) continue;
                any = true;
                const std::uint32_t b = K.item_fragment_start[k], e = K.item_fragment_start[k + 1];
                if (s.raw.size() < n + (e - b)) s.raw.resize(std::max(2 * s.raw.size(), n + (e - b)));
                const std::uint8_t clear = face_clear ? face_clear[f] : 0;
                for (std::uint32_t i = b; i < e; ++i) {
                    Fragment g = K.fragments[i];
                    if (!(g.flags & frag_opaque)) {
                        const int side = (g.flags & frag_clear_behind) ? 0 : 1;
                        g.flags = static_cast<std::uint8_t>((g.flags & ~frag_clear_behind) |
                                                            (((clear >> side) & 1) ? frag_clear_behind : 0));
                    }
                    s.raw[n++] = g;
                }
            }
            s.raw_count = n;
            tile_empty[t] = !any;
            composite_tile(c, F, P, tile, s, nullptr, out.data());
        }
    });
    st.tile_seconds = seconds_since(t1);
    st.faces = c.face_part.size();
    st.culled_inactive = c.n_inactive;
    st.culled_empty = kv.empty_faces;
    st.faces_drawn = kv.faces_drawn[view];
    st.triangles_drawn = kv.triangles_drawn[view];
    st.culled_no_pixel = st.faces - st.culled_inactive - st.culled_empty - st.faces_drawn;
    st.setups_stored = false;
    st.tiles = static_cast<std::size_t>(n_tiles);
    st.tiles_empty = static_cast<std::size_t>(std::count(tile_empty.begin(), tile_empty.end(), std::uint8_t{1}));
    add_tile_counts(F, st);
    st.total_seconds = seconds_since(t0);
    return st;
}

FaceFootprint Renderer::face_footprint(const Camera& camera) {
    Impl& R = *impl_;
    const SceneCache& c = R.cache;
    Frame& F = R.frame;
    std::vector<std::uint8_t> all_active(c.face_active.size(), 1);
    CullCounts cc;
    const ForgetFaceClear forget{F};
    // A face the near plane or the guard band cuts is drawn through the clipper, whose
    // triangles do not say their face: such a view has no footprint.
    if (!cull_every_face(R, camera, nullptr, all_active, cc) || cc.clipped || cc.cap_triangles || !F.extra.empty())
        throw Error("this view cuts faces at the near plane or far off the image, so what each face draws cannot be "
                    "counted apart: zoom out or move the eye back");
    FaceFootprint out;
    out.camera = camera;
    out.fragments.assign(c.face_active.size(), 0);
    out.drawn.assign(c.face_active.size(), 0);
    for (const auto& chunk : F.chunk_items)
        for (const BinItem& item : chunk) out.drawn[item.ref] = 1;  // one item a face drawn
    bin_items(F);
    const int n_tiles = F.tiles_x * F.tiles_y;
    tbb::parallel_for(tbb::blocked_range<int>(0, n_tiles, 1), [&](const tbb::blocked_range<int>& r) {
        TileScratch& s = F.scratch.local();
        std::vector<std::uint32_t> ends;
        for (int tile = r.begin(); tile != r.end(); ++tile) {
            const std::size_t t = static_cast<std::size_t>(tile);
            if (F.tile_start[t] == F.tile_start[t + 1]) continue;
            s.raw_count = 0;
            ends.clear();
            rasterize_tile(c, F, tile, s, &ends);
            // A face's fragments in each tile it covers: tiles run in parallel.
            std::uint32_t prev = 0;
            for (std::uint32_t k = F.tile_start[t], i = 0; k < F.tile_start[t + 1]; ++k, ++i) {
                if (ends[i] != prev)
                    std::atomic_ref<std::uint32_t>(out.fragments[F.tile_items[k]]).fetch_add(ends[i] - prev,
                                                                                              std::memory_order_relaxed);
                prev = ends[i];
            }
        }
    });
    return out;
}

FrameCounts Renderer::count_frame(const FaceFootprint& footprint, const TransferFunction& tf,
                                  const RenderOptions& options) {
    Impl& R = *impl_;
    const SceneCache& c = R.cache;
    if (footprint.fragments.size() != c.face_active.size() || footprint.drawn.size() != c.face_active.size())
        throw Error("a face footprint of " + std::to_string(footprint.drawn.size()) + " faces for a scene of " +
                    std::to_string(c.face_active.size()));
    check_transfer_function(R, tf);
    const std::uint8_t* face_clear = update_colour_face_clear(R, tf, options) ? R.frame.face_clear.data() : nullptr;
    const Index n_faces = static_cast<Index>(c.face_active.size());
    return tbb::parallel_reduce(
        tbb::blocked_range<Index>(0, n_faces, 16384), FrameCounts{},
        [&](const tbb::blocked_range<Index>& r, FrameCounts n) {
            for (Index f = r.begin(); f != r.end(); ++f) {
                if (!c.face_active[f] || !footprint.drawn[f] || culled_as_empty(c, face_clear, f)) continue;
                ++n.faces_drawn;
                n.fragments += footprint.fragments[f];
            }
            return n;
        },
        [](FrameCounts a, const FrameCounts& b) {
            a.faces_drawn += b.faces_drawn;
            a.fragments += b.fragments;
            return a;
        });
}

}  // namespace polyvol
