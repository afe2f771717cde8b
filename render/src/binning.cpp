// SPDX-License-Identifier: MIT
// Per frame: drawn triangles to screen tiles (counting sort; each tile keeps triangle order).
#include <algorithm>

#include "frame.hpp"

namespace polyvol::render_detail {

void bin_triangles(Frame& frame) {
    const int n_tiles = frame.tiles_x * frame.tiles_y;
    frame.tile_start.assign(static_cast<std::size_t>(n_tiles) + 1, 0);
    auto& start = frame.tile_start;
    for (const TriSetup& t : frame.tris) {
        const int tx0 = t.px0 / tile_size, tx1 = t.px1 / tile_size;
        const int ty0 = t.py0 / tile_size, ty1 = t.py1 / tile_size;
        for (int ty = ty0; ty <= ty1; ++ty)
            for (int tx = tx0; tx <= tx1; ++tx) ++start[static_cast<std::size_t>(ty * frame.tiles_x + tx) + 1];
    }
    for (int i = 0; i < n_tiles; ++i) start[static_cast<std::size_t>(i) + 1] += start[static_cast<std::size_t>(i)];
    frame.tile_tris.resize(start.back());
    // Fill with a moving cursor per tile, then restore the starts.
    std::vector<std::uint32_t>& cursor = start;
    for (std::uint32_t i = 0; i < frame.tris.size(); ++i) {
        const TriSetup& t = frame.tris[i];
        const int tx0 = t.px0 / tile_size, tx1 = t.px1 / tile_size;
        const int ty0 = t.py0 / tile_size, ty1 = t.py1 / tile_size;
        for (int ty = ty0; ty <= ty1; ++ty)
            for (int tx = tx0; tx <= tx1; ++tx) frame.tile_tris[cursor[static_cast<std::size_t>(ty * frame.tiles_x + tx)]++] = i;
    }
    for (int i = n_tiles; i > 0; --i) start[static_cast<std::size_t>(i)] = start[static_cast<std::size_t>(i) - 1];
    start[0] = 0;
}

}  // namespace polyvol::render_detail
