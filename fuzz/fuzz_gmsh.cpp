// SPDX-License-Identifier: MIT
// libFuzzer target: a Gmsh .msh file, 2.2 or 4.1, ASCII or binary.
#include "fuzz_input.hpp"
#include "polyvol/convert/gmsh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = polyvol::fuzz::put_file("in.msh", data, size);
    return polyvol::fuzz::expect_error_or_success([&] { (void)polyvol::read_gmsh(path); });
}
