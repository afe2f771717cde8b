// SPDX-License-Identifier: MIT
#pragma once
/// Image files. Every writer goes through a temporary file beside the target that is renamed
/// into place, so a failed write never leaves a half-written image; failures throw
/// polyvol::Error naming the file.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace polyvol {

/// Writes a PNG. data: height rows of width x channels samples, top row first, interleaved
/// (channels 1 = grey, 2 = grey + alpha, 3 = RGB, 4 = RGBA). bit_depth 8: one byte a sample;
/// bit_depth 16: two bytes a sample in native byte order (as a std::uint16_t array viewed as
/// bytes); data.size() must be width * height * channels * bit_depth / 8.
void write_png(const std::string& path, int width, int height, int channels,
               std::span<const std::uint8_t> data, int bit_depth = 8);
/// The PNG file write_png() writes, in memory (for a network front end). `path` only names
/// the output in messages.
std::vector<std::uint8_t> encode_png(int width, int height, int channels, std::span<const std::uint8_t> data,
                                     int bit_depth = 8, const std::string& path = "PNG image");

/// Writes a portable float map (".pfm": grey "Pf" for channels 1, colour "PF" for 3), the
/// float output of x-ray images. data: height rows of width x channels floats, top row first.
void write_pfm(const std::string& path, int width, int height, int channels,
               std::span<const float> data);

}  // namespace polyvol
