// SPDX-License-Identifier: MIT
#pragma once
/// Rendered images: linear 0..1 float channels, row 0 at the top.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace polyvol {

/// A colour image: rgb composited over the background, and alpha = 1 - transmittance.
struct Image {
    int width = 0;
    int height = 0;
    std::vector<float> rgba;  ///< width x height x 4

    void resize(int w, int h) {
        width = w;
        height = h;
        rgba.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4, 0.0f);
    }
    float* pixel(int x, int y) { return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4; }
    const float* pixel(int x, int y) const {
        return rgba.data() + (static_cast<std::size_t>(y) * width + x) * 4;
    }
};

/// An x-ray image: the ramp's integral along each ray, in grid units (not normalised).
struct XrayImage {
    int width = 0;
    int height = 0;
    std::vector<float> value;  ///< width x height

    void resize(int w, int h) {
        width = w;
        height = h;
        value.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0.0f);
    }
};

/// One normalisation for a whole image set: the largest value of all of them (1 when every
/// value is 0), so that value / normalisation is in [0, 1] in every image of the set.
double xray_normalisation(std::span<const XrayImage> images);

/// The 8-bit RGB samples write_png() stores: rgb clamped to [0, 1], times 255, rounded.
std::vector<std::uint8_t> to_rgb8(const Image& image);
/// The 8-bit grey samples write_xray() stores: value / normalisation clamped to [0, 1].
std::vector<std::uint8_t> to_grey8(const XrayImage& image, double normalisation);
/// Writes a colour image as an 8-bit RGB PNG (rgb clamped to [0, 1], no gamma).
void write_png(const std::string& path, const Image& image);
/// Writes value / normalisation as a grey PNG of bit_depth 8 or 16, or, for a path ending
/// in ".pfm", as floats.
void write_xray(const std::string& path, const XrayImage& image, double normalisation,
                int bit_depth = 8);

/// Root mean square difference of rgb channels (colour) or of value / normalisation (x-ray).
double rms_difference(const Image& a, const Image& b);
double rms_difference(const XrayImage& a, const XrayImage& b, double normalisation);

}  // namespace polyvol
