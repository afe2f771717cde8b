// SPDX-License-Identifier: MIT
// libFuzzer target: a Medit .mesh/.meshb (told by content), optionally a line "@@" then its .sol/.solb.
#include "fuzz_input.hpp"
#include <filesystem>

#include "polyvol/convert/medit.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto [mesh, sol] = polyvol::fuzz::split_input(data, size);
    const std::string path = polyvol::fuzz::put_file("in.mesh", mesh);
    std::string sol_path;
    if (!sol.empty()) sol_path = polyvol::fuzz::put_file("sol.sol", sol);
    return polyvol::fuzz::expect_error_or_success([&] { (void)polyvol::read_medit(path, sol_path); });
}
