// SPDX-License-Identifier: MIT
// One frame: project, cull, bin, then tiles in parallel.
#include <algorithm>
#include <cmath>
#include <chrono>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "frame.hpp"
#include "polyvol/mesh/error.hpp"

namespace polyvol {

using namespace render_detail;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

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

    for (auto& s : F.scratch) s.fragments = s.rays_terminated = s.segments = s.segments_transparent = s.max_pixel_fragments = 0;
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
    for (const auto& s : F.scratch) {
        st.fragments += s.fragments;
        st.rays_terminated += s.rays_terminated;
        st.segments += s.segments;
        st.segments_transparent += s.segments_transparent;
        st.max_pixel_fragments = std::max(st.max_pixel_fragments, s.max_pixel_fragments);
    }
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

FrameStats Renderer::render(const Camera& camera, const TransferFunction& tf,
                            const RenderOptions& options, Image& out) {
    if (!tf.field().empty() && tf.field() != impl_->setup.field)
        throw Error("transfer function is for field '" + tf.field() + "', the renderer was set up for '" +
                    impl_->setup.field + "'");
    if (tf.knots().empty()) throw Error("transfer function has no control points");
    const auto t_start = Clock::now();
    ShadeParams P = base_params(*impl_, options);
    P.tf = &tf;
    P.tf_pieces.build(tf);
    // Empty-space skipping: a grid's span behind an empty cell adds nothing, alone, as the
    // priority grid, or as one of summed media; averaged with another grid's value it may.
    const SceneCache& c = impl_->cache;
    P.skip_empty = skips_empty(c, options);
    if (P.skip_empty) {
        std::vector<double> key{0.0};  // colour, then the knots and their extinctions
        key.insert(key.end(), tf.knots().begin(), tf.knots().end());
        key.insert(key.end(), tf.knot_extinction().begin(), tf.knot_extinction().end());
        update_face_clear(c, impl_->frame, std::move(key),
                          [&](double lo, double hi) { return tf.transparent_between(lo, hi); });
    }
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

FrameStats Renderer::render_xray(const Camera& camera, std::span<const XrayRamp> ramps,
                                 const RenderOptions& options, std::span<XrayImage> out) {
    if (ramps.empty() || ramps.size() > max_xray_ramps)
        throw Error("x-ray needs 1 to " + std::to_string(max_xray_ramps) + " ramps, not " + std::to_string(ramps.size()));
    if (out.size() != ramps.size())
        throw Error(std::to_string(ramps.size()) + " x-ray ramps for " + std::to_string(out.size()) + " images");
    for (const XrayRamp& ramp : ramps)
        if (!std::isfinite(ramp.lo) || !std::isfinite(ramp.hi) || ramp.hi == ramp.lo)
            throw Error("x-ray ramp needs finite LO and HI, LO != HI");
    const auto t_start = Clock::now();
    ShadeParams P = base_params(*impl_, options);
    P.xray = true;
    std::copy(ramps.begin(), ramps.end(), P.ramps.begin());
    P.n_ramps = ramps.size();
    P.termination_transmittance = -1.0;
    // Empty-space skipping as in colour: a cell range on which every ramp is 0 adds exactly
    // 0 to every image, whether its faces are drawn or not (the CFD free stream, both ramps'
    // zero, is most of the blunt fin's faces).
    P.skip_empty = skips_empty(impl_->cache, options);
    if (P.skip_empty) {
        std::vector<double> key{1.0};  // x-ray, then the ramps
        for (const XrayRamp& r : ramps) key.insert(key.end(), {r.lo, r.hi});
        update_face_clear(impl_->cache, impl_->frame, std::move(key), [&](double lo, double hi) {
            for (const XrayRamp& r : ramps)
                if (r.hi > r.lo ? hi > r.lo : lo < r.lo) return false;  // rising: 0 up to lo; falling: 0 from lo
            return true;
        });
    }
    const double empty_space_seconds = seconds_since(t_start);
    FrameStats st = run_frame(*impl_, camera, P, nullptr, out.data());
    st.empty_space_seconds = empty_space_seconds;
    st.total_seconds += empty_space_seconds;
    return st;
}

}  // namespace polyvol
