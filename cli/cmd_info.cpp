// SPDX-License-Identifier: MIT
// polyvol info: what each grid and surface of a scene is (the pipeline's info report).
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "note_log.hpp"
#include "polyvol/pipeline/report.hpp"
#include "scene_options.hpp"

namespace polyvol::cli {

namespace {

void print_text(const nlohmann::json& grids) {
    for (const auto& g : grids) {
        std::printf("%s: %s", g["name"].get<std::string>().c_str(), g["kind"].get<std::string>().c_str());
        if (g.contains("dims"))
            std::printf(" %d x %d x %d", g["dims"][0].get<int>(), g["dims"][1].get<int>(), g["dims"][2].get<int>());
        std::printf("\n  vertices %zu, faces %zu (%zu on the boundary), cells",
                    g["vertices"].get<std::size_t>(), g["faces"].get<std::size_t>(),
                    g["boundary_faces"].get<std::size_t>());
        for (const auto& [type, n] : g["cells"].items()) std::printf(" %s %zu", type.c_str(), n.get<std::size_t>());
        const auto& b = g["bounds"];
        std::printf("\n  bounds [%g, %g] x [%g, %g] x [%g, %g]\n", b["min"][0].get<double>(),
                    b["max"][0].get<double>(), b["min"][1].get<double>(), b["max"][1].get<double>(),
                    b["min"][2].get<double>(), b["max"][2].get<double>());
        for (const auto& [name, f] : g["fields"].items()) {
            if (f["min"].is_null()) std::printf("  %-20s (no finite value)", name.c_str());
            else if (f["type"] == "tuple")
                std::printf("  %-20s [%d] %.6g .. %.6g  %d components (range of every one); a field by one: %s_0 .. %s_%d",
                            name.c_str(), f["components"].get<int>(), f["min"].get<double>(), f["max"].get<double>(),
                            f["components"].get<int>(), name.c_str(), name.c_str(), f["components"].get<int>() - 1);
            else
                std::printf("  %-20s %s %.6g .. %.6g", name.c_str(),
                            f["type"] == "vector" ? "|v|" : f["type"] == "integer" ? "int" : "   ",
                            f["min"].get<double>(), f["max"].get<double>());
            if (f["type"] == "integer") std::printf("  integer labels, not a field to render or decimate by");
            if (f["association"] == "cell") std::printf("  per cell, rendered averaged to vertices");
            if (f["nonfinite"].get<std::size_t>() > 0)
                std::printf("  (%zu NaN or infinite: decimation keeps them, rendering treats them as transparent)",
                            f["nonfinite"].get<std::size_t>());
            std::printf("\n");
        }
        if (g.contains("dataset_arrays"))
            for (const auto& a : g["dataset_arrays"])
                std::printf("  %-20s %s, %zu x %d, about the whole grid\n", a["name"].get<std::string>().c_str(),
                            a["type"].get<std::string>().c_str(), a["tuples"].get<std::size_t>(), a["components"].get<int>());
        const auto& v = g["cell_volumes"];
        if (v["flat"].get<std::size_t>() > 0 || v["inverted"].get<std::size_t>() > 0)
            std::printf("  cells of zero volume %zu, inverted %zu (see polyvol/mesh/cell_volume.hpp)\n",
                        v["flat"].get<std::size_t>(), v["inverted"].get<std::size_t>());
        std::printf("  memory %.2f MB\n", g["bytes"].get<double>() / 1e6);
    }
}

}  // namespace

void add_info_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("info", "Describe each grid of a scene");
    auto scene_options = std::make_shared<SceneOptions>();
    auto json_out = std::make_shared<bool>(false);
    scene_options->add_to(*cmd);
    cmd->add_flag("--json", *json_out, "Print one JSON object");
    cmd->callback([scene_options, json_out] {
        Scene scene = pipeline::load(scene_options->request());
        nlohmann::json report = pipeline::info_report(scene);
        if (*json_out) {
            report["notes"] = notes_json();
            std::cout << report.dump(2) << "\n";
            return;
        }
        print_text(report["grids"]);
        for (const auto& s : report["surfaces"])
            std::printf("%s: opaque surface, %zu points, %zu triangles, area %g\n",
                        s["name"].get<std::string>().c_str(), s["points"].get<std::size_t>(),
                        s["triangles"].get<std::size_t>(), s["area"].get<double>());
    });
}

}  // namespace polyvol::cli
