// SPDX-License-Identifier: MIT
#pragma once
/// The grids of one picture; several may overlap in space.
#include <string>
#include <string_view>
#include <vector>

#include "polyvol/mesh/grid.hpp"

namespace polyvol {

class Scene {
public:
    /// Adds a grid; a name already taken gets a suffix "~2", "~3", ... Returns the grid.
    Grid& add(Grid grid);
    std::vector<Grid>& grids() { return grids_; }
    const std::vector<Grid>& grids() const { return grids_; }
    std::size_t size() const { return grids_.size(); }
    /// Throws polyvol::Error listing the grid names when `name` is not there.
    const Grid& grid(std::string_view name) const;
    Grid& grid(std::string_view name);
    const Grid* find(std::string_view name) const;

private:
    std::vector<Grid> grids_;
};

}  // namespace polyvol
