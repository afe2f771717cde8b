// SPDX-License-Identifier: MIT
#pragma once
/// A fixed 3 x 2 x 2 PLOT3D grid (little-endian, whole file, float32), for the targets that
/// fuzz the files read along with a grid (Q and function files).
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz_input.hpp"

namespace polyvol::fuzz {

inline const std::string& tiny_grid_path() {
    static const std::string path = [] {
        const std::int32_t dims[3] = {3, 2, 2};
        std::vector<float> xyz;
        for (int axis = 0; axis < 3; ++axis)
            for (int k = 0; k < 2; ++k)
                for (int j = 0; j < 2; ++j)
                    for (int i = 0; i < 3; ++i)
                        xyz.push_back(static_cast<float>(axis == 0 ? i : axis == 1 ? j + 0.1 * i : k));
        std::vector<std::uint8_t> bytes(sizeof dims + xyz.size() * sizeof(float));
        std::memcpy(bytes.data(), dims, sizeof dims);
        std::memcpy(bytes.data() + sizeof dims, xyz.data(), xyz.size() * sizeof(float));
        return put_file("grid.xyz", bytes.data(), bytes.size());
    }();
    return path;
}

}  // namespace polyvol::fuzz
