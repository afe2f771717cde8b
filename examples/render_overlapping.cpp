// SPDX-License-Identifier: MIT
// Renders the two overlapping PLOT3D blocks of multi-bin.xyz + multi-bin.q in one pass,
// once per overlap rule, and writes the images to the temporary folder.
// Usage: render_overlapping DATA_DIR
#include <cstdio>
#include <filesystem>
#include <string>

#include <glm/common.hpp>

#include "polyvol/convert/scene_io.hpp"
#include "polyvol/render.hpp"

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s DATA_DIR\n", argv[0]);
        return 2;
    }
    try {
        const std::string dir = argv[1];
        const std::string spec = dir + "/multi-bin.xyz+" + dir + "/multi-bin.q";
        const polyvol::Scene scene = polyvol::load_scene(std::span<const std::string>(&spec, 1));
        polyvol::Bounds b = scene.grids()[0].bounds();
        for (const auto& g : scene.grids()) {
            b.min = glm::min(b.min, g.bounds().min);
            b.max = glm::max(b.max, g.bounds().max);
        }
        // A transfer function over the density range of both grids together.
        double lo = 1e300, hi = -1e300;
        for (const auto& g : scene.grids()) {
            const auto r = polyvol::value_range(g.vertex_properties.get<double>("density"));
            lo = std::min(lo, r->min), hi = std::max(hi, r->max);
        }
        const double mid = 0.5 * (lo + hi), span = hi - lo;
        const polyvol::TransferFunction tf(
            "density", {{lo, {0.1, 0.3, 1.0}}, {mid, {0.2, 0.9, 0.4}}, {hi, {1.0, 0.3, 0.1}}},
            {{lo, 0.5 / span}, {mid, 0.1 / span}, {hi, 2.0 / span}});
        polyvol::Renderer renderer(scene, {});
        const polyvol::Camera cam = polyvol::orbit_camera(b, 30, 25, 1.0, 300, 300);
        const auto out_dir = std::filesystem::temp_directory_path();
        const std::pair<polyvol::OverlapRule, const char*> rules[] = {
            {polyvol::OverlapRule::average, "average"}, {polyvol::OverlapRule::sum, "sum"},
            {polyvol::OverlapRule::priority, "priority"}};
        for (const auto& [rule, name] : rules) {
            polyvol::RenderOptions o;
            o.overlap = rule;
            polyvol::Image image;
            const polyvol::FrameStats st = renderer.render(cam, tf, o, image);
            const std::string path = (out_dir / (std::string("polyvol_overlap_") + name + ".png")).string();
            polyvol::write_png(path, image);
            std::printf("%-8s %zu grids, %zu of %zu faces drawn, %zu fragments, %.2f ms -> %s\n", name, scene.size(),
                        st.faces_drawn, st.faces, st.fragments, 1e3 * st.total_seconds, path.c_str());
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "render_overlapping: %s\n", e.what());
        return 1;
    }
}
