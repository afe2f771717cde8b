// SPDX-License-Identifier: MIT
// libFuzzer target: a VTK XML .vtu or .vts file (told by its VTKFile type).
#include "fuzz_input.hpp"
#include "polyvol/convert/vtk_xml.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = polyvol::fuzz::put_file("in.vtu", data, size);
    return polyvol::fuzz::expect_error_or_success([&] { (void)polyvol::read_vtk_xml(path); });
}
