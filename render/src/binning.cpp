// SPDX-License-Identifier: MIT
// Per frame: bin items (drawn faces, and triangles set up ahead) to screen tiles by a
// counting sort; each tile keeps the items' order (caps, then faces in order). The cull pass
// counted each group of consecutive chunks' items per tile while they were in cache; here
// the caps are counted, the counts become offsets, and the groups fill in parallel. The
// result does not depend on the grouping, only the work split does.
#include <algorithm>

#include <tbb/parallel_for.h>

#include "frame.hpp"

namespace polyvol::render_detail {

void bin_items(Frame& frame) {
    const std::size_t n_tiles = static_cast<std::size_t>(frame.tiles_x) * static_cast<std::size_t>(frame.tiles_y);
    const std::size_t rows = frame.bin_group_begin.size();  // the caps, then each group
    std::vector<std::uint32_t>& offset = frame.bin_offset;  // offset[row * n_tiles + tile]
    for (const BinItem& item : frame.cap_items)
        for_each_tile(item, frame.tiles_x, [&](std::size_t tile) { ++offset[tile]; });
    auto& start = frame.tile_start;
    start.assign(n_tiles + 1, 0);
    std::uint32_t at = 0;
    for (std::size_t tile = 0; tile < n_tiles; ++tile) {
        start[tile] = at;
        for (std::size_t row = 0; row < rows; ++row) {
            const std::uint32_t c = offset[row * n_tiles + tile];
            offset[row * n_tiles + tile] = at;
            at += c;
        }
    }
    start[n_tiles] = at;
    frame.tile_items.resize(at);
    tbb::parallel_for(std::size_t{0}, rows, [&](std::size_t row) {
        std::uint32_t* cursor = offset.data() + row * n_tiles;
        auto fill = [&](const std::vector<BinItem>& items) {
            for (const BinItem& item : items)
                for_each_tile(item, frame.tiles_x, [&](std::size_t tile) { frame.tile_items[cursor[tile]++] = item.ref; });
        };
        if (row == 0) {
            fill(frame.cap_items);
            return;
        }
        for (std::uint32_t chunk = frame.bin_group_begin[row - 1]; chunk < frame.bin_group_begin[row]; ++chunk)
            fill(frame.chunk_items[chunk]);
    });
}

}  // namespace polyvol::render_detail
