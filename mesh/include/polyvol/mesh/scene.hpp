// SPDX-License-Identifier: MIT
#pragma once
/// The grids of one picture (several may overlap in space) and its opaque surfaces.
#include <string>
#include <string_view>
#include <vector>

#include "polyvol/mesh/grid.hpp"
#include "polyvol/mesh/surface.hpp"

namespace polyvol {

/// `name`, or when `taken(name)` the first of "name~2", "name~3", ... that is free: how a
/// scene (and convert's list of meshes) keeps grid names unique.
template <class Taken>
std::string unique_name(const std::string& name, Taken taken) {
    if (!taken(name)) return name;
    for (int n = 2;; ++n)
        if (std::string candidate = name + "~" + std::to_string(n); !taken(candidate)) return candidate;
}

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
    /// The box around every grid (surfaces not included; a zero box without grids).
    Bounds grid_bounds() const;

    /// Opaque surfaces (bodies, walls) drawn with the grids.
    Surface& add_surface(Surface surface);
    std::vector<Surface>& surfaces() { return surfaces_; }
    const std::vector<Surface>& surfaces() const { return surfaces_; }

private:
    std::vector<Grid> grids_;
    std::vector<Surface> surfaces_;
};

}  // namespace polyvol
