// SPDX-License-Identifier: MIT
#pragma once
// The page, shipped inside the program (viewer/web/, embedded at build time).
#include <cstddef>
#include <string_view>

namespace polyvol::viewer {

struct WebAsset {
    const char* path;          ///< "/index.html"
    const char* content_type;
    const char* data;
    std::size_t size;
};

/// The asset at `path`, or nullptr.
const WebAsset* find_web_asset(std::string_view path);

}  // namespace polyvol::viewer
