// SPDX-License-Identifier: MIT
// libFuzzer target: a PLOT3D grid file (layout detection, binary and ASCII).
#include "fuzz_input.hpp"
#include "polyvol/convert/plot3d.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = polyvol::fuzz::put_file("in.xyz", data, size);
    return polyvol::fuzz::expect_error_or_success([&] { (void)polyvol::read_plot3d(path, "", {}); });
}
