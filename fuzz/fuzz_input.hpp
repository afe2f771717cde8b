// SPDX-License-Identifier: MIT
#pragma once
/// Shared by the libFuzzer targets: the readers take paths, so each input is written to a
/// file of this process's own directory under /tmp and read from there; polyvol::Error is the
/// expected outcome of a bad input, anything else (a crash, a sanitizer report, another
/// exception, a huge allocation) is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <string_view>

#include "polyvol/mesh/error.hpp"

namespace polyvol::fuzz {

/// /tmp/polyvol-fuzz-<pid>/, created on first use.
inline const std::filesystem::path& work_dir() {
    static const std::filesystem::path dir = [] {
        auto d = std::filesystem::temp_directory_path() / ("polyvol-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        return d;
    }();
    return dir;
}

/// Writes bytes to work_dir()/name and returns the path.
inline std::string put_file(const std::string& name, const std::uint8_t* data, std::size_t size) {
    const auto path = work_dir() / name;
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!f) {
        std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
        std::abort();
    }
    return path.string();
}
inline std::string put_file(const std::string& name, std::string_view text) {
    return put_file(name, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

/// Splits an input at the first line "@@\n" (several files in one input: TetGen's .node and
/// .ele, a mesh and its solution); without one, all of it is the first part.
inline std::pair<std::string_view, std::string_view> split_input(const std::uint8_t* data, std::size_t size) {
    const std::string_view all(reinterpret_cast<const char*>(data), size);
    const auto at = all.find("\n@@\n");
    if (at == std::string_view::npos) return {all, {}};
    return {all.substr(0, at + 1), all.substr(at + 4)};
}

/// Runs read(); polyvol::Error is the normal rejection. POLYVOL_FUZZ_VERBOSE=1 prints it.
template <class F>
int expect_error_or_success(F&& read) {
    try {
        read();
    } catch (const polyvol::Error& e) {
        static const bool verbose = std::getenv("POLYVOL_FUZZ_VERBOSE") != nullptr;
        if (verbose) std::cerr << "rejected: " << e.what() << "\n";
    }
    return 0;
}

}  // namespace polyvol::fuzz
