// SPDX-License-Identifier: MIT
#pragma once
/// printf-style formatting of one number, for the pipeline's labels and messages.
#include <cstdio>
#include <string>

namespace polyvol::pipeline::detail {

inline std::string format(const char* fmt, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, v);
    return buf;
}

}  // namespace polyvol::pipeline::detail
