// SPDX-License-Identifier: MIT
// polyvol tetrahedralize IN OUT: a tetrahedral mesh from a grid (split, no TetGen), a closed
// surface (TetGen quality mesh) or scattered points with values (TetGen Delaunay).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "note_log.hpp"
#include "polyvol/convert/notes.hpp"
#include "polyvol/convert/csv_points.hpp"
#include "polyvol/convert/scene_io.hpp"
#include "polyvol/convert/surface_io.hpp"
#include "polyvol/convert/tetgen.hpp"
#include "polyvol/convert/tetrahedralize.hpp"

namespace polyvol::cli {

namespace {

struct TetrahedralizeOptions {
    std::string input;
    std::string output;
    std::string split;  ///< "5", "6" or "" (blocks 5, unstructured grids the smallest-vertex rule)
    std::optional<double> quality;
    double min_dihedral = 0.0;
    double max_volume = 0.0;
    double time_limit = 0.0;
    bool points = false;
    bool merge = false;
    bool json = false;
};

enum class InputKind { grid, surface, points };

std::string lower_extension(const std::string& path) {
    std::string e = std::filesystem::path(path).extension().string();
    for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
    return e;
}

InputKind input_kind(const TetrahedralizeOptions& o) {
    if (o.points) return InputKind::points;
    const std::string e = lower_extension(o.input);
    if (e == ".csv") return InputKind::points;
    if (e == ".node") {  // a .node with its .ele is a mesh; alone it is a point set
        auto ele = std::filesystem::path(o.input).replace_extension(".ele");
        return std::filesystem::exists(ele) ? InputKind::grid : InputKind::points;
    }
    if (e == ".obj" || e == ".ply" || e == ".stl") return InputKind::surface;
    if (e == ".off") return is_surface_off(o.input) ? InputKind::surface : InputKind::grid;
    return InputKind::grid;
}

const char* kind_name(InputKind k) {
    switch (k) {
        case InputKind::grid: return "split";
        case InputKind::surface: return "surface";
        case InputKind::points: return "delaunay";
    }
    return "";
}

std::string grid_name(const std::string& path) { return std::filesystem::path(path).stem().string(); }

void run(const TetrahedralizeOptions& o) {
    const auto start = std::chrono::steady_clock::now();
    const InputKind kind = input_kind(o);
    const bool surface_out = lower_extension(o.output) != ".off" && has_surface_extension(o.output);
    std::optional<FileFormat> format;
    if (!surface_out) {
        format = format_from_extension(o.output);
        if (!format) throw Error("cannot tell the output format from the extension (.vtu, .vtk, .msh, .node, ...)", o.output);
        if (*format == FileFormat::plot3d || *format == FileFormat::off)
            throw Error("tetrahedralize writes tetrahedra, which this format cannot hold", o.output);
    }
    if (o.merge && kind != InputKind::points) throw Error("--merge-points is for point sets", o.input);
    // TetGen's own checks name its fields (max_radius_edge): the options are checked here first.
    const auto check_number = [](const char* option, double v) {
        if (!std::isfinite(v) || v < 0.0) throw Error(std::string(option) + " must be a finite number >= 0");
    };
    if (o.quality) check_number("--quality", *o.quality);
    check_number("--min-dihedral", o.min_dihedral);
    check_number("--max-volume", o.max_volume);
    check_number("--time-limit", o.time_limit);
    if (o.quality && *o.quality > 0.0 && *o.quality <= 1.0)
        throw Error("--quality: the radius-edge bound must be above 1 (or 0 for none): TetGen would not end");
    if (o.min_dihedral >= 70.0) throw Error("--min-dihedral must be below 70 degrees");
    if (o.min_dihedral > 0.0 && o.quality.value_or(kind == InputKind::surface ? 1.5 : 0.0) == 0.0)
        throw Error("--min-dihedral needs a --quality bound (quality meshing)");
    if (o.points) {
        TetrahedralizeOptions plain = o;
        plain.points = false;
        if (input_kind(plain) == InputKind::points) throw Error("--points: the input is a point set already", o.input);
    }
    if (kind == InputKind::grid && o.time_limit > 0.0)
        throw Error("--time-limit stops TetGen; a grid is split without TetGen", o.input);
    if (kind != InputKind::grid && !o.split.empty())
        throw Error("--split is for grids; the input is a " + std::string(kind == InputKind::points ? "point set" : "surface"),
                    o.input);

    TetgenOptions tetgen;
    tetgen.max_radius_edge = o.quality.value_or(kind == InputKind::surface ? 1.5 : 0.0);
    tetgen.min_dihedral_degrees = o.min_dihedral;
    tetgen.max_volume = o.max_volume;
    tetgen.time_limit_seconds = o.time_limit;

    Scene result;
    std::size_t input_points = 0, merged = 0, inverted = 0, flat = 0;  // inverted, flat: tetrahedra of a split
    std::string method;
    if (kind == InputKind::points) {
        PointSet set;
        const std::string e = lower_extension(o.input);
        if (o.points && e != ".csv" && e != ".node") {
            const Scene scene = load_scene(std::vector<std::string>{o.input});
            if (scene.size() != 1) throw Error("--points takes a file of one grid, not " + std::to_string(scene.size()), o.input);
            set = grid_points(scene.grids()[0]);
        } else {
            set = e == ".node" ? read_node_points(o.input) : read_csv_points(o.input);
        }
        input_points = set.positions.size();
        if (o.merge) merged = merge_repeated_points(set);
        TetgenOptions plain;
        method = tetgen_switches(plain, false);
        if (tetgen.max_radius_edge > 0.0 || tetgen.max_volume > 0.0)
            method += " then " + tetgen_switches(tetgen, true) + " in the convex hull";
        result.add(delaunay_tetrahedralize(set.positions, set.scalars(), tetgen, grid_name(o.input)));
    } else if (kind == InputKind::surface) {
        const Surface surface = read_surface(o.input);
        input_points = surface.positions.size();
        method = tetgen_switches(tetgen, true);
        try {
            result.add(tetrahedralize_surface(surface, tetgen, grid_name(o.input)));
        } catch (const Error& e) {
            throw Error(e.message(), o.input);
        }
    } else {
        if (o.quality || o.max_volume > 0 || o.min_dihedral > 0)
            throw Error("--quality, --min-dihedral and --max-volume are TetGen options, for surfaces and points; "
                        "a grid is split without TetGen", o.input);
        const Scene scene = load_scene(std::vector<std::string>{o.input});
        for (const Grid& g : scene.grids()) {
            input_points += g.n_vertices();
            std::optional<HexSplit> asked;
            if (o.split == "5") asked = HexSplit::five;
            if (o.split == "6") asked = HexSplit::six;
            CheckedSplit c = split_to_tetrahedra_checked(g, asked);
            method = c.split == HexSplit::five ? "5 per hexahedron (parity)"
                     : g.kind == GridKind::curvilinear ? "6 per hexahedron (Kuhn)"
                                                       : "smallest-vertex rule (hexahedra 5 or 6)";
            // Tetrahedra turned over by the split are said, with the other split's count
            // when it was tried (and kept when it turns over fewer).
            if (c.other && c.split == HexSplit::six)
                note(o.input, "grid '" + g.name + "': the 5 split turns " + std::to_string(c.other->inverted) +
                                  " tetrahedra over; split 6 per hexahedron instead (" + std::to_string(c.volumes.inverted) + ")");
            if (c.volumes.inverted > 0)
                note(o.input, "grid '" + g.name + "': " + std::to_string(c.volumes.inverted) + " of " +
                                  std::to_string(c.grid.topology.n_cells()) + " tetrahedra inverted (first: " +
                                  std::to_string(c.volumes.first_inverted) + ")" +
                                  (c.other ? "; the other split inverts as many or more"
                                   : g.kind == GridKind::curvilinear && asked ? "; try the other --split" : ""));
            inverted += c.volumes.inverted;
            flat += c.volumes.flat;
            result.add(std::move(c.grid));
        }
    }

    if (surface_out) {
        if (result.size() != 1) throw Error("a surface file holds one grid's boundary; write a .vtm", o.output);
        const Surface boundary = boundary_surface(result.grids()[0]);
        write_surface(o.output, boundary.positions, boundary.triangles, lower_extension(o.output) != ".obj");
    } else {
        write_scene(result, o.output, *format);
    }
    std::size_t vertices = 0, tets = 0;
    for (const Grid& g : result.grids()) vertices += g.n_vertices(), tets += g.topology.n_cells();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (o.json) {
        nlohmann::json j = {{"input", o.input},
                            {"output", o.output},
                            {"kind", kind_name(kind)},
                            {"grids", result.size()},
                            {"input_points", input_points},
                            {"output_vertices", vertices},
                            {"tetrahedra", tets},
                            {"seconds", seconds}};
        if (kind == InputKind::grid) j["split"] = method, j["inverted_tetrahedra"] = inverted, j["flat_tetrahedra"] = flat;
        else j["tetgen_switches"] = method;
        if (kind == InputKind::points) j["merged_points"] = merged;
        j["notes"] = notes_json();
        std::cout << j.dump(2) << "\n";
    } else {
        std::printf("wrote %s: %zu tetrahedra over %zu vertices from %zu input points (%s: %s), %.3f s\n",
                    o.output.c_str(), tets, vertices, input_points, kind_name(kind), method.c_str(), seconds);
    }
}

}  // namespace

void add_tetrahedralize_command(CLI::App& app) {
    auto* cmd = app.add_subcommand(
        "tetrahedralize",
        "Tetrahedral mesh from a grid (split, no TetGen), a closed surface .off/.obj/.ply/.stl "
        "(TetGen quality mesh) or points .csv/.node/--points (TetGen Delaunay)");
    auto o = std::make_shared<TetrahedralizeOptions>();
    cmd->add_option("input", o->input, "Grid spec, surface file or point set")->required();
    cmd->add_option("output", o->output, "Output mesh (.vtu .vtk .msh .node ...; .obj .ply .stl: its boundary surface)")
        ->required();
    cmd->add_option("--split", o->split,
                    "Grids: 5 (blocks, by parity) or 6 (blocks: Kuhn; unstructured: smallest-vertex rule); "
                    "default 5 on blocks, 6 otherwise")
        ->check(CLI::IsMember({"5", "6"}));
    cmd->add_option("--quality", o->quality,
                    "TetGen radius-edge bound (above 1; 0 = none); default 1.5 for surfaces, none for points");
    cmd->add_option("--min-dihedral", o->min_dihedral, "TetGen minimum dihedral angle in degrees, with --quality");
    cmd->add_option("--max-volume", o->max_volume, "TetGen largest tetrahedron volume (input units cubed)");
    cmd->add_option("--time-limit", o->time_limit, "Stop TetGen after this many seconds (0 = no limit)");
    cmd->add_flag("--points", o->points, "Use only the input mesh's vertices and vertex fields (Delaunay)");
    cmd->add_flag("--merge-points", o->merge,
                  "Point sets: keep the first of points at the same place (grids repeat collapsed points)");
    cmd->add_flag("--json", o->json, "Print counts as JSON");
    cmd->callback([o] { run(*o); });
}

}  // namespace polyvol::cli
