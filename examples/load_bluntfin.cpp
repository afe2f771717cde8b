// SPDX-License-Identifier: MIT
// Loads the NASA blunt fin (PLOT3D grid + Q file) and prints what `polyvol info` prints.
// Usage: load_bluntfin DATA_DIR
#include <cstdio>
#include <string>
#include <vector>

#include "polyvol/convert.hpp"
#include "polyvol/mesh.hpp"

int main(int argc, char** argv) {
    const std::string dir = argc > 1 ? argv[1] : "examples/data";
    try {
        const std::vector<std::string> specs = {dir + "/bluntfinxyz.bin+" + dir + "/bluntfinq.bin"};
        polyvol::Scene scene = polyvol::load_scene(specs);
        for (polyvol::Grid& grid : scene.grids()) {
            grid.topology.build_vertex_neighbours();
            const polyvol::Topology& t = grid.topology;
            std::printf("%s: %u x %u x %u points\n", grid.name.c_str(), grid.dims[0], grid.dims[1], grid.dims[2]);
            std::printf("  vertices %u, faces %u (%u boundary), hexahedra %zu\n", t.n_vertices(), t.n_faces(),
                        t.n_boundary_faces(), t.cell_type_counts()[int(polyvol::CellType::hexahedron)]);
            const auto range = polyvol::value_range(grid.vertex_properties.get<double>("density"));
            std::printf("  density %.4f .. %.4f\n", range->min, range->max);
            std::printf("  memory %.2f MB\n", double(grid.bytes()) / 1e6);
        }
    } catch (const polyvol::Error& e) {
        std::fprintf(stderr, "load_bluntfin: %s\n", e.what());
        return 2;
    }
    return 0;
}
