// SPDX-License-Identifier: MIT
#pragma once
// Shared by the renderer's tests that compare two ways of making one image: a scene from
// one file spec, and bit-for-bit equality of two float images.
#include <cstring>
#include <string>
#include <vector>

#include "polyvol/convert/scene_io.hpp"
#include "polyvol/mesh/scene.hpp"

namespace polyvol::test {

inline Scene load(const std::string& spec) {
    const std::string specs[1] = {spec};
    return load_scene(specs);
}

inline bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

}  // namespace polyvol::test
