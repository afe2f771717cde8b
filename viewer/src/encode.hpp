// SPDX-License-Identifier: MIT
#pragma once
// Frames as image files in memory: JPEG (libturbojpeg) while moving, PNG when still.
#include <cstdint>
#include <span>
#include <string>

namespace polyvol::viewer {

/// channels 1 (grey) or 3 (RGB), 8 bits, top row first; quality 1..100.
std::string encode_jpeg(int width, int height, int channels, std::span<const std::uint8_t> pixels, int quality);
/// The bytes write_png() would write.
std::string encode_png_bytes(int width, int height, int channels, std::span<const std::uint8_t> pixels);

}  // namespace polyvol::viewer
