// SPDX-License-Identifier: MIT
#pragma once
/// What a reader set aside or read differently from how its file lists it, counted by name:
/// {"surface_triangles": 240, "lines_dropped": 12, "points_dropped": 8}. Readers fill it
/// beside their one-line note on stderr; `info --json` and `convert --json` report it as
/// "read_counts", so scripts never parse stderr. Empty when the file was read as it is.
#include <cstddef>
#include <map>
#include <string>

namespace polyvol {

using ReadCounts = std::map<std::string, std::size_t, std::less<>>;

}  // namespace polyvol
