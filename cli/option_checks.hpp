// SPDX-License-Identifier: MIT
#pragma once
/// Every option either acts or is refused (README, "Options"): what the commands share to
/// refuse, before any work, an option that the rest of their command line would ignore.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "polyvol/mesh/error.hpp"

namespace polyvol::cli {

inline bool given(const CLI::App& cmd, const std::string& option) { return cmd.count(option) > 0; }

/// Throws "OPTION WHY" when `option` was given although `ignored` says it would do nothing.
inline void refuse_if_given(const CLI::App& cmd, const std::string& option, bool ignored, const std::string& why) {
    if (ignored && given(cmd, option)) throw Error(option + " " + why);
}

/// ".PNG" -> ".png": extensions are compared without case everywhere.
inline std::string lower_extension(const std::string& path) {
    std::string e = std::filesystem::path(path).extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return e;
}

/// A ParaView colour map (an array of maps, or an object with "RGBPoints"), whose opacity
/// needs a unit length from the command line; polyvol's JSON carries its own. False for
/// what does not parse: reading the transfer function says why.
inline bool is_paraview_colour_map(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded()) return false;
    const nlohmann::json& map = j.is_array() && !j.empty() ? j[0] : j;
    return map.is_object() && map.contains("RGBPoints");
}

}  // namespace polyvol::cli
