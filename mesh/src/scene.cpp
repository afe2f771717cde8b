// SPDX-License-Identifier: MIT
#include "polyvol/mesh/scene.hpp"

#include <glm/common.hpp>

namespace polyvol {

Grid& Scene::add(Grid grid) {
    grid.name = unique_name(grid.name, [&](const std::string& n) { return find(n) != nullptr; });
    grids_.push_back(std::move(grid));
    return grids_.back();
}

Surface& Scene::add_surface(Surface surface) {
    surfaces_.push_back(std::move(surface));
    return surfaces_.back();
}

const Grid* Scene::find(std::string_view name) const {
    for (const auto& g : grids_)
        if (g.name == name) return &g;
    return nullptr;
}

Bounds Scene::grid_bounds() const {
    if (grids_.empty()) return {};
    Bounds b = grids_.front().bounds();
    for (const auto& g : grids_) {
        const Bounds gb = g.bounds();
        b.min = glm::min(b.min, gb.min);
        b.max = glm::max(b.max, gb.max);
    }
    return b;
}

const Grid& Scene::grid(std::string_view name) const {
    if (const Grid* g = find(name)) return *g;
    std::string have;
    for (const auto& g : grids_) have += (have.empty() ? "" : ", ") + g.name;
    throw Error("no grid '" + std::string(name) + "' in the scene (there are: " + have + ")");
}

Grid& Scene::grid(std::string_view name) {
    return const_cast<Grid&>(static_cast<const Scene&>(*this).grid(name));
}

}  // namespace polyvol
