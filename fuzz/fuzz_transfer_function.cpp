// SPDX-License-Identifier: MIT
// libFuzzer target: a transfer function, polyvol JSON or ParaView colour map JSON.
#include "fuzz_input.hpp"
#include <string_view>

#include "polyvol/render/transfer_function.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    return polyvol::fuzz::expect_error_or_success([&] { (void)polyvol::parse_transfer_function(text, "tf.json"); });
}
