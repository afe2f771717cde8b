// SPDX-License-Identifier: MIT
// libFuzzer target: TetGen .node and .ele files: the input is the .node, a line "@@", then the .ele.
#include "fuzz_input.hpp"
#include "polyvol/convert/tetgen_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto [node, ele] = polyvol::fuzz::split_input(data, size);
    const std::string path = polyvol::fuzz::put_file("in.node", node);
    polyvol::fuzz::put_file("in.ele", ele);
    return polyvol::fuzz::expect_error_or_success([&] { (void)polyvol::read_tetgen(path); });
}
