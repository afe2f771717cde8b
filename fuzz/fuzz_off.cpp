// SPDX-License-Identifier: MIT
// libFuzzer target: a tetrahedral OFF file.
#include "fuzz_input.hpp"
#include "polyvol/convert/off.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = polyvol::fuzz::put_file("in.off", data, size);
    return polyvol::fuzz::expect_error_or_success([&] { (void)polyvol::read_off_tetrahedra(path); });
}
