// SPDX-License-Identifier: MIT
// The pipeline's public header alone: load the blunt fin, decimate it to 60% of its faces
// removed, render it full and decimated, and print the paper's x-ray error of that level.
//   pipeline_bluntfin DATA_DIR [OUT_DIR]   (OUT_DIR: write full.png and decimated.png there)
#include <cstdio>
#include <string>

#include "polyvol/pipeline.hpp"

namespace pl = polyvol::pipeline;

int main(int argc, char** argv) try {
    const std::string dir = argc > 1 ? argv[1] : "examples/data";
    const std::string out = argc > 2 ? argv[2] : "";

    pl::SceneRequest scene;
    scene.specs = {dir + "/bluntfinxyz.bin+" + dir + "/bluntfinq.bin"};
    pl::Session session(pl::load_grids(scene), pl::SessionSetup("density"));

    pl::LevelRequest sixty;
    sixty.strategy = "features";
    sixty.target = 0.6;
    sixty.check("strategy", false);
    const pl::Level level = session.decimate(sixty);
    std::printf("features N=%d: %.1f%% of %zu faces removed\n", *level.n, 100.0 * level.decimation(), level.faces());

    const polyvol::TransferFunction tf = polyvol::read_transfer_function(dir + "/bluntfin_density_tf.json");
    pl::RenderRequest view;
    view.tf = &tf;
    view.width = view.height = 300;
    auto save_as = [&](const char* name) {
        return [&out, name](int, const polyvol::Image& image) {
            if (!out.empty()) polyvol::write_png(out + "/" + name, image);
        };
    };
    const pl::RenderResult full = session.render(view, save_as("full.png"));
    session.show(level);
    const pl::RenderResult decimated = session.render(view, save_as("decimated.png"));
    std::printf("faces drawn: full %zu, decimated %zu\n", full.frames[0].faces_drawn, decimated.frames[0].faces_drawn);

    pl::MetricRequest metric;
    metric.views = 16;
    metric.size = 200;
    const polyvol::XrayError e = session.error(level, metric);
    std::printf("x-ray error %.4f over %zu image pairs (max view error %.4f)\n", e.error, e.views.size(),
                e.max_view_error);
    return 0;
} catch (const polyvol::Error& e) {
    std::fprintf(stderr, "pipeline_bluntfin: %s\n", e.what());
    return 2;
}
