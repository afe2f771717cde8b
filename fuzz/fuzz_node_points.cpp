// SPDX-License-Identifier: MIT
// libFuzzer target: a TetGen .node file read as a point set.
#include "fuzz_input.hpp"
#include "polyvol/convert/csv_points.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = polyvol::fuzz::put_file("pts.node", data, size);
    return polyvol::fuzz::expect_error_or_success([&] { (void)polyvol::read_node_points(path); });
}
