// SPDX-License-Identifier: MIT
// libFuzzer target: a VTK legacy file, ASCII or BINARY.
#include "fuzz_input.hpp"
#include "polyvol/convert/vtk_legacy.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = polyvol::fuzz::put_file("in.vtk", data, size);
    return polyvol::fuzz::expect_error_or_success([&] { (void)polyvol::read_vtk_legacy(path); });
}
