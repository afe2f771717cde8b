// SPDX-License-Identifier: MIT
// Scenes from specs, walls from their specs, the field a command works on, thread limits.
#include <algorithm>
#include <optional>

#include <tbb/global_control.h>

#include "polyvol/convert/tetrahedralize.hpp"
#include "polyvol/pipeline.hpp"

namespace polyvol::pipeline {

Scene load(const SceneRequest& request) { return load_scene(request.specs, request.load); }

Scene load_grids(const SceneRequest& request) {
    Scene scene = load(request);
    if (scene.size() == 0) throw Error("the scene has no grid");
    if (!request.tetrahedra) return scene;
    // Every option acts or is refused: with no block to split, --tetrahedra would do nothing.
    if (std::none_of(scene.grids().begin(), scene.grids().end(),
                     [](const Grid& g) { return g.kind == GridKind::curvilinear; }))
        throw Error("--tetrahedra splits curvilinear blocks into tetrahedra; the scene has none (its grids are "
                    "unstructured already)");
    Scene tets;
    for (const Grid& g : scene.grids()) tets.add(g.kind == GridKind::curvilinear ? split_to_tetrahedra(g) : Grid(g));
    for (const Surface& s : scene.surfaces()) tets.add_surface(s);
    return tets;
}

std::vector<std::vector<std::uint8_t>> wall_flags(const Scene& scene, std::span<const std::string> specs) {
    std::vector<std::vector<std::uint8_t>> walls(scene.size());
    for (const auto& spec : specs) {
        std::string face = spec;
        std::optional<std::size_t> only;
        if (const auto colon = spec.find(':'); colon != std::string::npos) {
            try {
                only = std::stoul(spec.substr(0, colon)) - 1;
            } catch (...) {
                throw Error("--wall '" + spec + "': the grid number before ':' is not a number");
            }
            if (*only >= scene.size()) throw Error("--wall '" + spec + "': the scene has " + std::to_string(scene.size()) +
                                                      (scene.size() == 1 ? " grid" : " grids"));
            face = spec.substr(colon + 1);
        }
        bool any_block = false;
        for (std::size_t g = 0; g < scene.size(); ++g) {
            if (only && *only != g) continue;
            const Grid& grid = scene.grids()[g];
            if (grid.kind != GridKind::curvilinear) {
                if (only) throw Error("--wall '" + spec + "': grid '" + grid.name + "' is not a curvilinear block");
                continue;
            }
            any_block = true;
            auto f = block_wall_faces(grid, face);
            if (walls[g].empty()) walls[g].assign(f.size(), 0);
            for (std::size_t i = 0; i < f.size(); ++i) walls[g][i] |= f[i];
        }
        // A wall on no block would be accepted and ignored.
        if (!any_block)
            throw Error("--wall '" + spec + "': walls are faces of curvilinear blocks (i, j, k); the scene has no "
                        "block (unstructured grids, or blocks split by --tetrahedra)");
    }
    return walls;
}

std::string field_for(const std::string& requested, const TransferFunction* tf) {
    if (!requested.empty()) return requested;
    if (tf && !tf->field().empty()) return tf->field();
    return "density";
}

struct ThreadLimit::Impl {
    std::optional<tbb::global_control> control;
};

ThreadLimit::ThreadLimit(int threads) : impl_(std::make_unique<Impl>()) {
    if (threads > 0) impl_->control.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
}

ThreadLimit::~ThreadLimit() = default;

}  // namespace polyvol::pipeline
