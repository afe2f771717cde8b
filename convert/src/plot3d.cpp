// SPDX-License-Identifier: MIT
#include "polyvol/convert/plot3d.hpp"
namespace polyvol {
std::vector<Grid> read_plot3d(const std::string& grid_path, const std::string&, std::span<const std::string>, const Plot3dOptions&) {
    throw Error("PLOT3D reader not built yet", grid_path);
}
}  // namespace polyvol
