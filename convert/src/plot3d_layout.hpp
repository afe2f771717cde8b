// SPDX-License-Identifier: MIT
#pragma once
/// Internal to the PLOT3D reader: headers, and the choice of a layout that fits a file.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "plot3d_stream.hpp"
#include "polyvol/convert/plot3d.hpp"

namespace polyvol::plot3d {

struct BlockHeader {
    std::array<std::int64_t, 3> dims{1, 1, 1};
    std::int64_t nvar = 0;  ///< function files only
    std::uint64_t points = 0;
    std::uint64_t dims_unit = 0;  ///< where the block's dimensions are in the stream
};

/// A file's header as a layout reads it. `problem` is set when the header itself is not
/// sane (zero, negative or absurd dimensions); `expected` is the payload the layout needs
/// (saturating), even when the header is cut off.
struct Header {
    std::vector<BlockHeader> blocks;
    std::uint64_t data_unit = 0;
    std::uint64_t expected = 0;
    std::uint64_t largest_array = 0;  ///< units of one array of the largest block
    std::string problem;
    std::uint64_t problem_unit = 0;
};

/// Reads the header from the start of `s`, leaving `s` at the first block's data.
Header parse_header(ValueStream& s, int ndim, const Plot3dLayout& layout, Plot3dFileKind kind);

/// "40 x 32 x 32" (", 3 variables" for function files).
std::string describe_dims(const BlockHeader& b, int ndim);

/// "40 x 32 x 32", or "2 blocks: 8 x 12 x 12, 8 x 12 x 12".
std::string describe_blocks(const Header& h, int ndim);

struct Detection {
    Plot3dLayout layout;
    ValueStream stream;
    Header header;
    std::uint64_t trailing = 0;
};

/// Chooses the layout (see plot3d.hpp) or throws polyvol::Error naming `path`.
Detection detect(std::span<const std::uint8_t> bytes, const std::string& path, Plot3dFileKind kind,
                 const Plot3dOptions& options);

}  // namespace polyvol::plot3d
