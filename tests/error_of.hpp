// SPDX-License-Identifier: MIT
#pragma once
/// The message of the polyvol::Error a call throws, or "(no error)", for tests that check
/// what an error says.
#include <functional>
#include <string>

#include "polyvol/mesh/error.hpp"

namespace polyvol {

inline std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

}  // namespace polyvol
