// SPDX-License-Identifier: MIT
// Per frame: bin items (drawn faces, and triangles set up ahead) to screen tiles by a
// counting sort; each tile keeps the items' order (caps, then faces in order). In parallel
// over groups of consecutive item lists: count per group and tile, offsets, fill. The
// result does not depend on the grouping, only the work split does.
#include <algorithm>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "frame.hpp"

namespace polyvol::render_detail {

namespace {
// Few groups: the per-group, per-tile counters are groups x tiles words (a 4000 x 4000 image
// has 62,500 tiles).
constexpr std::size_t max_groups = 32;
}  // namespace

void bin_items(Frame& frame) {
    const std::size_t n_tiles = static_cast<std::size_t>(frame.tiles_x) * static_cast<std::size_t>(frame.tiles_y);
    std::vector<std::span<const BinItem>> lists;
    lists.emplace_back(frame.cap_items);
    for (const auto& items : frame.chunk_items)
        if (!items.empty()) lists.emplace_back(items);
    std::size_t n_items = 0;
    for (const auto& l : lists) n_items += l.size();
    // Groups of consecutive lists of about equal item counts.
    const std::size_t n_groups = std::min(max_groups, lists.size());
    std::vector<std::size_t> group_begin{0};
    for (std::size_t i = 0, seen = 0; i < lists.size(); ++i) {
        seen += lists[i].size();
        if (group_begin.size() < n_groups && seen * n_groups >= n_items * group_begin.size()) group_begin.push_back(i + 1);
    }
    if (group_begin.back() != lists.size()) group_begin.push_back(lists.size());
    const std::size_t groups = group_begin.size() - 1;

    std::vector<std::uint32_t>& offset = frame.bin_offset;  // offset[g * n_tiles + tile]
    offset.assign(groups * n_tiles, 0);
    auto for_each_tile = [&](const BinItem& item, auto&& f) {
        for (int ty = item.ty0; ty <= item.ty1; ++ty)
            for (int tx = item.tx0; tx <= item.tx1; ++tx) f(static_cast<std::size_t>(ty * frame.tiles_x + tx));
    };
    tbb::parallel_for(std::size_t{0}, groups, [&](std::size_t g) {
        std::uint32_t* count = offset.data() + g * n_tiles;
        for (std::size_t l = group_begin[g]; l < group_begin[g + 1]; ++l)
            for (const BinItem& item : lists[l]) for_each_tile(item, [&](std::size_t tile) { ++count[tile]; });
    });
    auto& start = frame.tile_start;
    start.assign(n_tiles + 1, 0);
    std::uint32_t at = 0;
    for (std::size_t tile = 0; tile < n_tiles; ++tile) {
        start[tile] = at;
        for (std::size_t g = 0; g < groups; ++g) {
            const std::uint32_t c = offset[g * n_tiles + tile];
            offset[g * n_tiles + tile] = at;
            at += c;
        }
    }
    start[n_tiles] = at;
    frame.tile_items.resize(at);
    tbb::parallel_for(std::size_t{0}, groups, [&](std::size_t g) {
        std::uint32_t* cursor = offset.data() + g * n_tiles;
        for (std::size_t l = group_begin[g]; l < group_begin[g + 1]; ++l)
            for (const BinItem& item : lists[l])
                for_each_tile(item, [&](std::size_t tile) { frame.tile_items[cursor[tile]++] = item.ref; });
    });
}

}  // namespace polyvol::render_detail
