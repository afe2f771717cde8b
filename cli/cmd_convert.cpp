// SPDX-License-Identifier: MIT
// polyvol convert IN... OUT: read a scene, write it in the format OUT's extension names.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <future>
#include <iostream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "note_log.hpp"
#include "polyvol/convert/notes.hpp"
#include "polyvol/convert/scene_io.hpp"
#include "polyvol/mesh/cell_volume.hpp"
#include "option_checks.hpp"
#include "scene_options.hpp"

namespace polyvol::cli {

namespace {

struct ConvertOptions {
    std::vector<std::string> files;  ///< inputs, then the output last
    std::vector<std::string> fields;
    std::string format;        ///< output format; "" = by OUT's extension
    SceneOptions input;        ///< how to read the inputs (--from, PLOT3D layout)
    std::string encoding = "binary";
    int gmsh_version = 41;
    int vtk_header = 8;
    int compression_level = WriteOptions{}.compression_level;
    bool vtk_inline = false;
    bool json = false;
};

nlohmann::json summary(const MeshView& g, const RepeatedVertexCheck& repeated, const CellVolumeCheck& volumes) {
    std::array<std::size_t, n_cell_types> counts{};
    for (CellType t : g.cells.type) ++counts[static_cast<std::size_t>(t)];
    nlohmann::json cells = nlohmann::json::object();
    for (int c = 0; c < n_cell_types; ++c)
        if (counts[c]) cells[std::string(cell_type_name(static_cast<CellType>(c)))] = counts[c];
    nlohmann::json j = {{"name", g.name},
            {"vertices", g.positions.size()},
            {"cells", cells},
            {"cells_with_repeated_vertices", repeated.count},
            {"cell_volumes",
             {{"positive", volumes.positive}, {"flat", volumes.flat}, {"inverted", volumes.inverted}, {"total", volumes.total}}},
            {"vertex_fields", g.vertex_properties.names()},
            {"cell_fields", g.cell_properties.names()}};
    if (!g.read_counts.empty()) j["read_counts"] = g.read_counts;
    return j;
}

/// The encodings a format writes: VTK XML all three; text formats (TetGen, tetrahedral OFF,
/// .mesh, .obj and .off surfaces) ascii only; .meshb binary only; the others ascii or binary.
std::vector<std::string> encodings_of(FileFormat format, const std::string& ext) {
    switch (format) {
        case FileFormat::vtu:
        case FileFormat::vts:
        case FileFormat::vtm: return {"ascii", "binary", "compressed"};
        case FileFormat::tetgen:
        case FileFormat::openfoam:  // read only: writing one is refused
        case FileFormat::off: return {"ascii"};
        case FileFormat::medit:
            if (ext == ".mesh") return {"ascii"};
            if (ext == ".meshb") return {"binary"};
            return {"ascii", "binary"};
        case FileFormat::surface:
            if (ext == ".stl" || ext == ".ply") return {"ascii", "binary"};
            return {"ascii"};
        case FileFormat::cgns:
        case FileFormat::exodus: return {"binary"};
        case FileFormat::vtk_legacy:
        case FileFormat::gmsh:
        case FileFormat::plot3d: return {"ascii", "binary"};
    }
    return {"ascii", "binary"};
}

/// The writer options this output uses; one given that it would ignore is refused, naming
/// it. Returns the encoding the file is written in.
std::string check_write_options(const ConvertOptions& o, const CLI::App& cmd, FileFormat format, const std::string& out) {
    const std::string ext = lower_extension(out);
    const std::string what = std::string(format_name(format)) + (ext.empty() ? "" : " (" + ext + ")");
    const std::vector<std::string> encodings = encodings_of(format, ext);
    std::string encoding = o.encoding;
    if (std::find(encodings.begin(), encodings.end(), encoding) == encodings.end()) {
        if (given(cmd, "--encoding")) {
            std::string list;
            for (const std::string& e : encodings) list += (list.empty() ? "" : " or ") + e;
            throw Error("--encoding " + o.encoding + ": a " + what + " file is written " + list +
                        (o.encoding == "compressed" ? " (zlib compression is VTK XML's: .vtu .vts .vtm)" : "") +
                        (format == FileFormat::medit ? " (.mesh is text, .meshb binary)" : ""));
        }
        encoding = encodings.front();  // the default "binary" where the format has none
    }
    const bool xml = format == FileFormat::vtu || format == FileFormat::vts || format == FileFormat::vtm;
    refuse_if_given(cmd, "--compression-level", encoding != "compressed", "goes with --encoding compressed (VTK XML)");
    refuse_if_given(cmd, "--vtk-header", !xml, "sizes VTK XML's binary headers; a " + what + " file has none");
    refuse_if_given(cmd, "--vtk-header", xml && encoding == "ascii", "sizes binary data headers; --encoding ascii has none");
    refuse_if_given(cmd, "--vtk-inline", !xml, "places VTK XML's binary data; a " + what + " file has no such choice");
    refuse_if_given(cmd, "--vtk-inline", xml && encoding == "ascii", "places binary data; --encoding ascii is inline text");
    refuse_if_given(cmd, "--gmsh-version", format != FileFormat::gmsh, "is for Gmsh output (.msh), not " + what);
    refuse_if_given(cmd, "--field", format == FileFormat::surface,
                    "selects the fields written; a " + what + " file holds points and triangles, no field");
    return encoding;
}

void run(ConvertOptions& o, const CLI::App& cmd) {
    const auto start = std::chrono::steady_clock::now();
    const std::string& out = o.files.back();
    const std::vector<std::string> inputs(o.files.begin(), o.files.end() - 1);
    o.input.inputs = inputs;
    std::optional<FileFormat> format = o.format.empty() ? format_from_extension(out) : format_from_name(o.format);
    if (!format) throw Error("cannot tell the output format from the extension; give --format", out);
    if (o.format.empty() && *format == FileFormat::off) format = FileFormat::surface;  // an existing tetrahedral .off overwritten: OFF is written as a surface
    const std::string encoding = check_write_options(o, cmd, *format, out);

    WriteOptions w;
    w.encoding = encoding == "ascii" ? Encoding::ascii : encoding == "compressed" ? Encoding::compressed : Encoding::binary;
    w.fields = o.fields;
    w.gmsh_version = o.gmsh_version;
    w.vtk_header_bytes = o.vtk_header;
    w.vtk_appended = !o.vtk_inline;
    w.compression_level = o.compression_level;

    // Meshes pass through without faces, which only PLOT3D and surface output need.
    // Degenerate and inverted cells pass through a conversion unchanged: said, not refused.
    // The cell checks (volumes, repeated vertices) run on a second thread beside the writer:
    // on two cores they add no wall time to a million tetrahedra (bench/convert_ab.sh,
    // BENCHMARKS.md).
    Scene scene;
    std::vector<MeshData> meshes;
    std::vector<MeshView> views;
    struct CellChecks {
        std::vector<CellVolumeCheck> volumes;
        std::vector<RepeatedVertexCheck> repeated;
    };
    const auto check_cells = [&views] {
        CellChecks r;
        for (const MeshView& g : views) {
            r.volumes.push_back(check_cell_volumes(g.positions, g.cells));
            r.repeated.push_back(check_repeated_vertices(g.cells));
        }
        return r;
    };
    std::future<CellChecks> checks_future;
    std::vector<Surface> surfaces;  // surface files among the inputs, 2D cells beside a volume
    WriteSummary written;
    if (*format == FileFormat::plot3d || *format == FileFormat::surface) {
        scene = pipeline::load(o.input.request());
        views = std::vector<MeshView>(scene.grids().begin(), scene.grids().end());
        checks_future = std::async(std::launch::async, check_cells);
        written = write_scene(scene, out, *format, w);
    } else {
        meshes = load_meshes(o.input.inputs, o.input.load_options(), &surfaces);
        if (meshes.empty())
            throw Error("the inputs hold no volume grid to write, only surfaces; write a surface (.obj .ply .stl .off)", out);
        // A .vtm holds the surfaces as PolyData blocks; the other volume formats name them
        // as not written.
        views = std::vector<MeshView>(meshes.begin(), meshes.end());
        checks_future = std::async(std::launch::async, check_cells);
        written = write_meshes(views, out, *format, w, surfaces);
    }
    const auto [volumes, repeated] = checks_future.get();
    for (std::size_t i = 0; i < views.size(); ++i) {
        const MeshView& g = views[i];
        if (repeated[i].count)
            note(out, "warning: grid '" + g.name + "' has " + std::to_string(repeated[i].count) +
                          " cells that list a vertex twice (the first: cell " + std::to_string(repeated[i].first) + ")");
        if (volumes[i].inverted)
            note(out, "warning: grid '" + g.name + "' has " + std::to_string(volumes[i].inverted) +
                          " inverted cells, of negative volume (the first: cell " + std::to_string(volumes[i].first_inverted) + ")");
        if (volumes[i].flat)
            note(out, "warning: grid '" + g.name + "' has " + std::to_string(volumes[i].flat) +
                          " cells of zero volume (the first: cell " + std::to_string(volumes[i].first_flat) + ")");
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (o.json) {
        nlohmann::json grids = nlohmann::json::array();
        for (std::size_t i = 0; i < views.size(); ++i) grids.push_back(summary(views[i], repeated[i], volumes[i]));
        nlohmann::json left_out = nlohmann::json::array();
        for (const SurfaceLeftOut& l : written.surfaces_not_written)
            left_out.push_back({{"name", l.name}, {"points", l.points}, {"triangles", l.triangles}});
        nlohmann::json j = {{"inputs", inputs},
                            {"output", out},
                            {"surfaces_not_written", left_out},
                            {"format", std::string(format_name(*format))},
                            {"encoding", encoding},
                            {"grids", grids},
                            {"notes", notes_json()},
                            {"seconds", seconds}};
        // A surface file holds the grids' boundary (or the scene's surfaces), x, y, z only.
        if (*format == FileFormat::surface)
            j["surface_written"] = {{"points", written.surface_points}, {"triangles", written.surface_triangles},
                                    {"of", views.empty() ? "surfaces" : "boundary"}};
        std::cout << j.dump(2) << "\n";
    } else if (*format == FileFormat::surface) {
        const std::size_t n = scene.surfaces().size();
        const std::string of = !views.empty() ? "the boundary of " + std::to_string(views.size()) + (views.size() == 1 ? " grid" : " grids")
                               : std::to_string(n) + (n == 1 ? " surface" : " surfaces");
        std::printf("wrote %s (surface): %s, %zu points, %zu triangles\n", out.c_str(), of.c_str(), written.surface_points,
                    written.surface_triangles);
    } else {
        std::size_t cells = 0, vertices = 0;
        for (const MeshView& g : views) cells += g.n_cells(), vertices += g.positions.size();
        const std::size_t n = *format == FileFormat::vtm ? surfaces.size() : 0;  // a .vtm's PolyData blocks
        std::printf("wrote %s (%s): %zu grid%s, %zu vertices, %zu cells%s\n", out.c_str(),
                    std::string(format_name(*format)).c_str(), views.size(), views.size() == 1 ? "" : "s", vertices, cells,
                    n == 0 ? "" : (", " + std::to_string(n) + (n == 1 ? " surface" : " surfaces")).c_str());
    }
}

}  // namespace

void add_convert_command(CLI::App& app) {
    auto* cmd = app.add_subcommand("convert", "Convert mesh files: inputs first, the output last");
    auto o = std::make_shared<ConvertOptions>();
    std::vector<std::string> names(format_names().begin(), format_names().end());
    cmd->add_option("files", o->files, "Input specs (grid.xyz+grid.q, mesh.vtu, ...), then the output file")
        ->required()
        ->expected(2, -1);
    cmd->add_option("--field", o->fields, "Write only these fields (vertex or cell; repeat the option)");
    cmd->add_option("--format", o->format, "Output format; by the output's extension otherwise")
        ->check(CLI::IsMember(names));
    o->input.add_to(*cmd, false);
    cmd->add_option("--encoding", o->encoding, "ascii, binary or compressed (zlib, VTK XML only)")
        ->check(CLI::IsMember({"ascii", "binary", "compressed"}));
    cmd->add_option("--compression-level", o->compression_level,
                    "zlib level for --encoding compressed: 0 (stored) to 12 (smallest, slowest)")
        ->check(CLI::Range(0, 12))
        ->capture_default_str();
    cmd->add_option("--gmsh-version", o->gmsh_version, "MSH version written: 41 or 22")->check(CLI::IsMember({41, 22}));
    cmd->add_option("--vtk-header", o->vtk_header, "VTK XML binary header bytes: 4 (UInt32) or 8 (UInt64)")
        ->check(CLI::IsMember({4, 8}));
    cmd->add_flag("--vtk-inline", o->vtk_inline, "VTK XML: inline base64 data instead of one appended section");
    cmd->add_flag("--json", o->json, "Print a JSON summary");
    cmd->callback([o, cmd] { run(*o, *cmd); });
}

}  // namespace polyvol::cli
