// SPDX-License-Identifier: MIT
#include "polyvol/render/image_io.hpp"

#include <png.h>

#include <bit>
#include <cstdio>
#include <vector>

#include "polyvol/mesh/atomic_file.hpp"
#include "polyvol/mesh/error.hpp"

namespace polyvol {

namespace {

struct PngWriteContext {
    std::string error;
};

void png_error_handler(png_structp png, png_const_charp message) {
    auto* ctx = static_cast<PngWriteContext*>(png_get_error_ptr(png));
    ctx->error = message ? message : "libpng error";
    png_longjmp(png, 1);
}
void png_warning_handler(png_structp, png_const_charp) {}

void png_append(png_structp png, png_bytep data, png_size_t length) {
    auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
    out->insert(out->end(), data, data + length);
}
void png_flush(png_structp) {}

/// Runs libpng in a function of its own: setjmp must not share a frame with C++ objects
/// whose destructors would be skipped by the longjmp.
bool png_encode(std::vector<std::uint8_t>* out, int width, int height, int color_type, int bit_depth,
                png_bytep* rows, PngWriteContext* ctx) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, ctx, png_error_handler,
                                              png_warning_handler);
    if (!png) return false;
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_write_struct(&png, nullptr);
        return false;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return false;
    }
    png_set_write_fn(png, out, png_append, png_flush);
    png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height),
                 bit_depth, color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 3);
    png_write_info(png, info);
    if (bit_depth == 16 && std::endian::native == std::endian::little) png_set_swap(png);
    png_write_image(png, rows);
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    return true;
}

}  // namespace

std::vector<std::uint8_t> encode_png(int width, int height, int channels, std::span<const std::uint8_t> data,
                                     int bit_depth, const std::string& path) {
    if (width <= 0 || height <= 0) throw Error("PNG size must be positive", path);
    if (channels < 1 || channels > 4) throw Error("PNG channels must be 1 to 4", path);
    if (bit_depth != 8 && bit_depth != 16) throw Error("PNG bit depth must be 8 or 16", path);
    const std::size_t row_bytes = static_cast<std::size_t>(width) * static_cast<std::size_t>(channels) *
                                  static_cast<std::size_t>(bit_depth / 8);
    if (data.size() != row_bytes * static_cast<std::size_t>(height))
        throw Error("PNG data has " + std::to_string(data.size()) + " bytes, expected " +
                        std::to_string(row_bytes * static_cast<std::size_t>(height)),
                    path);
    static constexpr int color_types[4] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA,
                                           PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_RGB_ALPHA};
    std::vector<png_bytep> rows(static_cast<std::size_t>(height));
    for (std::size_t y = 0; y < rows.size(); ++y)
        rows[y] = const_cast<png_bytep>(data.data() + y * row_bytes);
    std::vector<std::uint8_t> out;
    out.reserve(data.size() / 2 + 1024);
    PngWriteContext ctx;
    if (!png_encode(&out, width, height, color_types[channels - 1], bit_depth, rows.data(), &ctx))
        throw Error("PNG encoding failed: " + (ctx.error.empty() ? std::string("libpng") : ctx.error), path);
    return out;
}

void write_png(const std::string& path, int width, int height, int channels,
               std::span<const std::uint8_t> data, int bit_depth) {
    const std::vector<std::uint8_t> png = encode_png(width, height, channels, data, bit_depth, path);
    write_file_atomically(path, [&](std::FILE* f) {
        if (std::fwrite(png.data(), 1, png.size(), f) != png.size()) throw Error("write failed", path);
    });
}

void write_pfm(const std::string& path, int width, int height, int channels,
               std::span<const float> data) {
    if (width <= 0 || height <= 0) throw Error("PFM size must be positive", path);
    if (channels != 1 && channels != 3) throw Error("PFM channels must be 1 or 3", path);
    const std::size_t row = static_cast<std::size_t>(width) * static_cast<std::size_t>(channels);
    if (data.size() != row * static_cast<std::size_t>(height))
        throw Error("PFM data has the wrong size", path);
    write_file_atomically(path, [&](std::FILE* f) {
        // A negative scale says little-endian; PFM stores the bottom row first.
        const bool little = std::endian::native == std::endian::little;
        std::fprintf(f, "%s\n%d %d\n%s\n", channels == 1 ? "Pf" : "PF", width, height,
                     little ? "-1.0" : "1.0");
        for (int y = height - 1; y >= 0; --y)
            if (std::fwrite(data.data() + static_cast<std::size_t>(y) * row, sizeof(float), row, f) != row)
                throw Error("write failed", path);
    });
}

}  // namespace polyvol
