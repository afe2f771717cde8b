// SPDX-License-Identifier: MIT
// Per frame: drawn triangles to screen tiles (counting sort; each tile keeps triangle order).
// In parallel over fixed blocks of triangles: count per block and tile, offsets, fill.
#include <algorithm>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "frame.hpp"

namespace polyvol::render_detail {

namespace {
constexpr std::size_t bin_block = 16384;  // triangles per block: fixed, so the result never depends on threads
}

void bin_triangles(Frame& frame) {
    const std::size_t n_tiles = static_cast<std::size_t>(frame.tiles_x) * static_cast<std::size_t>(frame.tiles_y);
    const std::size_t n_tris = frame.tris.size();
    const std::size_t n_blocks = std::max<std::size_t>(1, (n_tris + bin_block - 1) / bin_block);
    // block_offset[b * n_tiles + tile]: counts, then where block b's triangles of the tile go.
    std::vector<std::uint32_t>& offset = frame.bin_offset;
    offset.assign(n_blocks * n_tiles, 0);
    auto for_each_tile = [&](const TriSetup& t, auto&& f) {
        const int tx0 = t.px0 / tile_size, tx1 = t.px1 / tile_size;
        const int ty0 = t.py0 / tile_size, ty1 = t.py1 / tile_size;
        for (int ty = ty0; ty <= ty1; ++ty)
            for (int tx = tx0; tx <= tx1; ++tx) f(static_cast<std::size_t>(ty * frame.tiles_x + tx));
    };
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n_blocks, 1), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t b = r.begin(); b != r.end(); ++b) {
            std::uint32_t* count = offset.data() + b * n_tiles;
            const std::size_t end = std::min(n_tris, (b + 1) * bin_block);
            for (std::size_t i = b * bin_block; i < end; ++i) for_each_tile(frame.tris[i], [&](std::size_t tile) { ++count[tile]; });
        }
    });
    auto& start = frame.tile_start;
    start.assign(n_tiles + 1, 0);
    std::uint32_t at = 0;
    for (std::size_t tile = 0; tile < n_tiles; ++tile) {
        start[tile] = at;
        for (std::size_t b = 0; b < n_blocks; ++b) {
            const std::uint32_t c = offset[b * n_tiles + tile];
            offset[b * n_tiles + tile] = at;
            at += c;
        }
    }
    start[n_tiles] = at;
    frame.tile_tris.resize(at);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n_blocks, 1), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t b = r.begin(); b != r.end(); ++b) {
            std::uint32_t* cursor = offset.data() + b * n_tiles;
            const std::size_t end = std::min(n_tris, (b + 1) * bin_block);
            for (std::size_t i = b * bin_block; i < end; ++i)
                for_each_tile(frame.tris[i], [&](std::size_t tile) { frame.tile_tris[cursor[tile]++] = static_cast<std::uint32_t>(i); });
        }
    });
}

}  // namespace polyvol::render_detail
