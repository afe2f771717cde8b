// SPDX-License-Identifier: MIT
// libFuzzer target: a CSV point set.
#include "fuzz_input.hpp"
#include "polyvol/convert/csv_points.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = polyvol::fuzz::put_file("in.csv", data, size);
    return polyvol::fuzz::expect_error_or_success([&] { (void)polyvol::read_csv_points(path); });
}
