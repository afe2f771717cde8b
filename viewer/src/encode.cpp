// SPDX-License-Identifier: MIT
#include "encode.hpp"

#include <turbojpeg.h>

#include <memory>

#include "polyvol/mesh/error.hpp"
#include "polyvol/render/image_io.hpp"

namespace polyvol::viewer {

std::string encode_jpeg(int width, int height, int channels, std::span<const std::uint8_t> pixels, int quality) {
    if (channels != 1 && channels != 3) throw Error("JPEG frames are grey or RGB");
    if (pixels.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * static_cast<std::size_t>(channels))
        throw Error("JPEG frame has the wrong number of samples");
    const std::unique_ptr<void, int (*)(tjhandle)> tj(tjInitCompress(), tjDestroy);
    if (!tj) throw Error("libturbojpeg: cannot start a compressor");
    unsigned char* out = nullptr;
    unsigned long size = 0;
    const int rc = tjCompress2(tj.get(), pixels.data(), width, 0, height, channels == 1 ? TJPF_GRAY : TJPF_RGB, &out,
                               &size, channels == 1 ? TJSAMP_GRAY : TJSAMP_420, quality, TJFLAG_FASTDCT);
    const std::unique_ptr<unsigned char, void (*)(unsigned char*)> owned(out, tjFree);
    if (rc != 0) throw Error(std::string("libturbojpeg: ") + tjGetErrorStr2(tj.get()));
    return std::string(reinterpret_cast<const char*>(out), size);
}

std::string encode_png_bytes(int width, int height, int channels, std::span<const std::uint8_t> pixels) {
    const std::vector<std::uint8_t> png = encode_png(width, height, channels, pixels, 8, "frame");
    return std::string(reinterpret_cast<const char*>(png.data()), png.size());
}

}  // namespace polyvol::viewer
