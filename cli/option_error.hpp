// SPDX-License-Identifier: MIT
#pragma once
/// Library checks do not know which command-line option a value came from; this puts the
/// option's name in front of their message ("--size: image size must be WxH ...").
#include <string>
#include <utility>

#include "polyvol/mesh/error.hpp"

namespace polyvol::cli {

template <class F>
decltype(auto) naming_option(const std::string& option, F&& f) {
    try {
        return std::forward<F>(f)();
    } catch (const Error& e) {
        if (!e.file().empty()) throw;  // about a file: it already says where
        if (e.message().rfind(option, 0) == 0) throw;  // names the option already
        throw Error(option + ": " + e.message());
    }
}

}  // namespace polyvol::cli
