// SPDX-License-Identifier: MIT
// libFuzzer target: a PLOT3D function file read with a fixed 3 x 2 x 2 grid (tiny_grid.hpp).
#include <array>

#include "fuzz_input.hpp"
#include "polyvol/convert/plot3d.hpp"
#include "tiny_grid.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string& grid = polyvol::fuzz::tiny_grid_path();
    const std::array<std::string, 1> f{polyvol::fuzz::put_file("in.f", data, size)};
    return polyvol::fuzz::expect_error_or_success([&] { (void)polyvol::read_plot3d(grid, "", f); });
}
