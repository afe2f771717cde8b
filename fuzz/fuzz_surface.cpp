// SPDX-License-Identifier: MIT
// libFuzzer target: a triangle surface through OpenMesh; the first byte picks .off .obj .ply or .stl.
#include "fuzz_input.hpp"
#include "polyvol/convert/surface_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    static const char* const names[] = {"in.off", "in.obj", "in.ply", "in.stl"};
    const std::string path = polyvol::fuzz::put_file(names[data[0] % 4], data + 1, size - 1);
    return polyvol::fuzz::expect_error_or_success([&] { (void)polyvol::read_surface(path); });
}
