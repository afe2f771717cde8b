// SPDX-License-Identifier: MIT
// Loads the blunt fin, splits it into tetrahedra, decimates it by histogram features and
// prints what is kept. Usage: decimate_tetrahedral DATA_DIR
#include <cstdio>
#include <string>

#include "polyvol/convert/scene_io.hpp"
#include "polyvol/convert/tetrahedralize.hpp"
#include "polyvol/decimate.hpp"

int main(int argc, char** argv) {
    const std::string dir = argc > 1 ? argv[1] : "examples/data";
    try {
        const std::string spec[1] = {dir + "/bluntfinxyz.bin+" + dir + "/bluntfinq.bin"};
        const polyvol::Scene scene = polyvol::load_scene(spec);
        polyvol::Grid tets = polyvol::split_to_tetrahedra(scene.grids().front());
        tets.topology.build_vertex_neighbours();  // tetrahedra: explicit neighbour lists

        const polyvol::Histogram h = polyvol::make_histogram(tets, "density");
        const auto boundaries = polyvol::feature_boundaries(h, 8);
        const polyvol::Mask mask = polyvol::decimate(tets, "density", boundaries);

        std::printf("%s as tetrahedra: %u cells\n", tets.name.c_str(), tets.topology.n_cells());
        std::printf("boundaries:");
        for (double b : boundaries) std::printf(" %.4g", b);
        std::printf("\nvertices kept %zu of %zu, faces kept %zu of %zu: %.1f%% of faces decimated\n",
                    mask.vertices_kept, mask.n_vertices(), mask.faces_kept, mask.n_faces(),
                    100.0 * mask.decimation());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "decimate_tetrahedral: %s\n", e.what());
        return 1;
    }
    return 0;
}
