// SPDX-License-Identifier: MIT
#include <cmath>
#include <cstdio>
#include <iostream>

#include <glm/common.hpp>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "polyvol/mesh/cell_volume.hpp"
#include "scene_options.hpp"

namespace polyvol::cli {

namespace {

nlohmann::json describe(const Grid& g) {
    using nlohmann::json;
    const Topology& t = g.topology;
    json cells = json::object();
    const auto counts = t.cell_type_counts();
    for (int c = 0; c < n_cell_types; ++c)
        if (counts[c]) cells[std::string(cell_type_name(static_cast<CellType>(c)))] = counts[c];
    json fields = json::object();
    // Cell fields render averaged to vertices unless `render --cell-data constant` asks
    // otherwise (render/README.md): say so where users look first.
    auto add_fields = [&](const PropertySet& set, const char* association) {
        for (const auto& [name, array] : set.all()) {
            std::optional<ValueRange> r;
            std::string type;
            std::size_t nonfinite = 0;
            if (auto* s = std::get_if<std::vector<double>>(&array)) {
                r = value_range(*s), type = "scalar";
                for (double v : *s) nonfinite += !std::isfinite(v);
            } else if (auto* v = std::get_if<std::vector<glm::dvec3>>(&array)) {
                r = magnitude_range(*v), type = "vector";
                for (const glm::dvec3& x : *v) nonfinite += !(std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z));
            } else {
                continue;  // integer flags such as iblank are not fields
            }
            json f = {{"type", type}, {"association", association}, {"nonfinite", nonfinite}};
            if (std::string_view(association) == "cell") f["rendered"] = "averaged to vertices (render --cell-data constant: per cell)";
            if (r) f["min"] = r->min, f["max"] = r->max;
            else f["min"] = nullptr, f["max"] = nullptr;
            // A name on both vertices and cells keeps both, the cell one suffixed.
            fields[fields.contains(name) ? name + " (cell)" : name] = f;
        }
    };
    add_fields(g.vertex_properties, "vertex");
    add_fields(g.cell_properties, "cell");
    const CellVolumeCheck volumes = check_cell_volumes(g);
    const Bounds b = g.bounds();
    json j = {{"name", g.name},
              {"kind", g.kind == GridKind::curvilinear ? "curvilinear" : "unstructured"},
              {"vertices", t.n_vertices()},
              {"faces", t.n_faces()},
              {"boundary_faces", t.n_boundary_faces()},
              {"cells", cells},
              {"fields", fields},
              {"bounds", {{"min", {b.min.x, b.min.y, b.min.z}}, {"max", {b.max.x, b.max.y, b.max.z}}}},
              {"cell_volumes",
               {{"positive", volumes.positive}, {"flat", volumes.flat}, {"inverted", volumes.inverted}, {"total", volumes.total}}},
              {"bytes", g.bytes()}};
    if (g.kind == GridKind::curvilinear) j["dims"] = g.dims;
    if (!g.attributes.empty()) j["attributes"] = g.attributes;
    return j;
}

nlohmann::json describe(const Surface& s) {
    Bounds b;
    if (!s.positions.empty()) b.min = b.max = s.positions[0];
    for (const auto& p : s.positions) b.min = glm::min(b.min, p), b.max = glm::max(b.max, p);
    return {{"name", s.name},
            {"points", s.positions.size()},
            {"triangles", s.triangles.size()},
            {"area", s.area()},
            {"bounds", {{"min", {b.min.x, b.min.y, b.min.z}}, {"max", {b.max.x, b.max.y, b.max.z}}}}};
}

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
            else
                std::printf("  %-20s %s %.6g .. %.6g", name.c_str(),
                            f["type"] == "vector" ? "|v|" : "   ", f["min"].get<double>(), f["max"].get<double>());
            if (f["association"] == "cell") std::printf("  per cell, rendered averaged to vertices");
            if (f["nonfinite"].get<std::size_t>() > 0)
                std::printf("  (%zu NaN or infinite: decimation keeps them, rendering treats them as transparent)",
                            f["nonfinite"].get<std::size_t>());
            std::printf("\n");
        }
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
        Scene scene = scene_options->load();
        nlohmann::json grids = nlohmann::json::array();
        for (Grid& g : scene.grids()) {
            // Counted in "bytes": unstructured decimation needs them (whole blocks could do without).
            g.topology.build_vertex_neighbours();
            grids.push_back(describe(g));
        }
        nlohmann::json surfaces = nlohmann::json::array();
        for (const Surface& s : scene.surfaces()) surfaces.push_back(describe(s));
        if (*json_out) {
            std::cout << nlohmann::json{{"grids", grids}, {"surfaces", surfaces}}.dump(2) << "\n";
            return;
        }
        print_text(grids);
        for (const auto& s : surfaces)
            std::printf("%s: opaque surface, %zu points, %zu triangles, area %g\n",
                        s["name"].get<std::string>().c_str(), s["points"].get<std::size_t>(),
                        s["triangles"].get<std::size_t>(), s["area"].get<double>());
    });
}

}  // namespace polyvol::cli
