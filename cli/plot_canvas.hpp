// SPDX-License-Identifier: MIT
#pragma once
/// The RGB raster the PNG plots are drawn on (polyvol::write_png writes it out): filled
/// rectangles, thick lines, data markers and a 5 x 7 bitmap font, without antialiasing. A
/// few primitives are all a plot needs, and they keep the CLI free of a graphics library.
#include <array>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace polyvol::cli {

using Rgb = std::array<std::uint8_t, 3>;

enum class MarkerShape { circle, square, triangle, diamond };

class Canvas {
public:
    /// Font cell: 5 x 7 pixels of ink, one blank column between characters (times the scale).
    static constexpr int glyph_width = 5, glyph_height = 7, glyph_advance = 6;

    /// A white canvas.
    Canvas(int width, int height);

    int width() const { return width_; }
    int height() const { return height_; }

    /// Pixels outside the canvas are ignored by every primitive.
    void pixel(int x, int y, Rgb c);
    /// The pixels whose squares meet [x0, x1) x [y0, y1).
    void fill(double x0, double y0, double x1, double y1, Rgb c);
    /// A line w pixels thick, as a square brush stepped along it one pixel at a time.
    void line(double x0, double y0, double x1, double y1, double w, Rgb c);
    /// A filled marker centred on (x, y), `size` pixels across (the triangle points up).
    void marker(double x, double y, double size, MarkerShape shape, Rgb c);
    /// Printable ASCII with its top-left corner at (x, y), each font pixel scale x scale; a
    /// byte outside ' '..'~' draws as '?'.
    void text(int x, int y, std::string_view s, int scale, Rgb c);
    /// The width text(s, scale) inks, from the first column to the last (no trailing gap).
    static int text_width(std::string_view s, int scale);

    /// Rows of width x 3 bytes, top row first: what write_png takes with channels = 3.
    std::span<const std::uint8_t> data() const { return rgb_; }

private:
    int width_, height_;
    std::vector<std::uint8_t> rgb_;
};

}  // namespace polyvol::cli
