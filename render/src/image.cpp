// SPDX-License-Identifier: MIT
#include "polyvol/render/image.hpp"

#include <algorithm>
#include <cmath>

#include "polyvol/mesh/error.hpp"
#include "polyvol/render/image_io.hpp"

namespace polyvol {

double xray_normalisation(std::span<const XrayImage> images) {
    double m = 0.0;
    for (const auto& im : images)
        for (float v : im.value) m = std::max(m, static_cast<double>(v));
    return m > 0.0 ? m : 1.0;
}

std::vector<std::uint8_t> to_rgb8(const Image& image) {
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(image.width) * image.height * 3);
    for (std::size_t i = 0, n = bytes.size() / 3; i < n; ++i)
        for (std::size_t c = 0; c < 3; ++c)
            bytes[3 * i + c] = static_cast<std::uint8_t>(
                std::lround(std::clamp(image.rgba[4 * i + c], 0.0f, 1.0f) * 255.0f));
    return bytes;
}

std::vector<std::uint8_t> to_grey8(const XrayImage& image, double normalisation) {
    const double inv = normalisation > 0.0 ? 1.0 / normalisation : 1.0;
    std::vector<std::uint8_t> v(image.value.size());
    for (std::size_t i = 0; i < v.size(); ++i)
        v[i] = static_cast<std::uint8_t>(std::lround(std::clamp(image.value[i] * inv, 0.0, 1.0) * 255.0));
    return v;
}

void write_png(const std::string& path, const Image& image) {
    write_png(path, image.width, image.height, 3, to_rgb8(image), 8);
}

void write_xray(const std::string& path, const XrayImage& image, double normalisation,
                int bit_depth) {
    const std::size_t n = image.value.size();
    const double inv = normalisation > 0.0 ? 1.0 / normalisation : 1.0;
    if (path.size() >= 4 && path.compare(path.size() - 4, 4, ".pfm") == 0) {
        std::vector<float> v(n);
        for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<float>(image.value[i] * inv);
        write_pfm(path, image.width, image.height, 1, v);
        return;
    }
    if (bit_depth == 16) {
        std::vector<std::uint16_t> v(n);
        for (std::size_t i = 0; i < n; ++i)
            v[i] = static_cast<std::uint16_t>(std::lround(std::clamp(image.value[i] * inv, 0.0, 1.0) * 65535.0));
        write_png(path, image.width, image.height, 1,
                  std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(v.data()), 2 * n), 16);
        return;
    }
    if (bit_depth != 8) throw Error("x-ray bit depth must be 8 or 16", path);
    write_png(path, image.width, image.height, 1, to_grey8(image, normalisation), 8);
}

double rms_difference(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height) throw Error("images differ in size");
    double sum = 0.0;
    const std::size_t n = a.rgba.size() / 4;
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t c = 0; c < 3; ++c) {
            const double d = static_cast<double>(a.rgba[4 * i + c]) - b.rgba[4 * i + c];
            sum += d * d;
        }
    return n ? std::sqrt(sum / (3.0 * static_cast<double>(n))) : 0.0;
}

double rms_difference(const XrayImage& a, const XrayImage& b, double normalisation) {
    if (a.width != b.width || a.height != b.height) throw Error("images differ in size");
    double sum = 0.0;
    for (std::size_t i = 0; i < a.value.size(); ++i) {
        const double d = (static_cast<double>(a.value[i]) - b.value[i]) / normalisation;
        sum += d * d;
    }
    return a.value.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(a.value.size()));
}

}  // namespace polyvol
