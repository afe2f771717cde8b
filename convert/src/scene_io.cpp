// SPDX-License-Identifier: MIT
#include "polyvol/convert/scene_io.hpp"
#include "polyvol/convert/notes.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <functional>

#include "polyvol/convert/cgns.hpp"
#include "polyvol/convert/exodus.hpp"
#include "polyvol/convert/gmsh.hpp"
#include "polyvol/convert/medit.hpp"
#include "polyvol/convert/off.hpp"
#include "polyvol/convert/openfoam.hpp"
#include "polyvol/convert/surface_io.hpp"
#include "polyvol/convert/tetgen_files.hpp"
#include "polyvol/convert/vtk_legacy.hpp"
#include "polyvol/convert/vtk_xml.hpp"

#include "set_aside.hpp"

namespace polyvol {

namespace {

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext;
}

std::vector<std::string> split_spec(const std::string& spec) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    while (true) {
        const std::size_t plus = spec.find('+', start);
        parts.push_back(spec.substr(start, plus - start));
        if (plus == std::string::npos) break;
        start = plus + 1;
    }
    for (const auto& p : parts)
        if (p.empty()) throw Error("input '" + spec + "': empty file name in a '+'-joined spec");
    return parts;
}

bool is_function_file(const std::string& path) {
    const std::string ext = lower_extension(path);
    return ext == ".f" || ext == ".fun" || ext == ".func";
}

struct FormatInfo {
    FileFormat format;
    std::string_view name;
};
constexpr std::array<FormatInfo, 13> formats{{{FileFormat::plot3d, "plot3d"},
                                             {FileFormat::vtk_legacy, "vtk"},
                                             {FileFormat::vtu, "vtu"},
                                             {FileFormat::vts, "vts"},
                                             {FileFormat::vtm, "vtm"},
                                             {FileFormat::gmsh, "gmsh"},
                                             {FileFormat::tetgen, "tetgen"},
                                             {FileFormat::off, "off"},
                                             {FileFormat::medit, "medit"},
                                             {FileFormat::surface, "surface"},
                                             {FileFormat::openfoam, "openfoam"},
                                             {FileFormat::cgns, "cgns"},
                                             {FileFormat::exodus, "exodus"}}};
constexpr std::array<std::string_view, 13> names{"plot3d", "vtk",     "vtu",      "vts",  "vtm",   "gmsh", "tetgen",
                                                 "off",    "medit",   "surface",  "openfoam", "cgns", "exodus"};

/// The first bytes of a file (up to n).
std::string head(const std::string& path, std::size_t n) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw Error("cannot open", path);
    std::string s(n, '\0');
    s.resize(std::fread(s.data(), 1, n, f));
    std::fclose(f);
    return s;
}

void only_one_file(const std::vector<std::string>& parts, std::string_view what) {
    if (parts.size() > 1)
        throw Error("a " + std::string(what) + " file takes no '+' files; " + parts[1] + " was given", parts[0]);
}

}  // namespace

std::string_view format_name(FileFormat f) {
    for (const auto& i : formats)
        if (i.format == f) return i.name;
    return "?";
}

std::optional<FileFormat> format_from_name(std::string_view name) {
    for (const auto& i : formats)
        if (i.name == name) return i.format;
    return std::nullopt;
}

std::span<const std::string_view> format_names() { return names; }

std::optional<FileFormat> format_from_extension(const std::string& path) {
    static const char* plot3d_ext[] = {".xyz", ".x", ".g", ".grd", ".p3d", ".bin", ".q", ".f", ".fun"};
    const std::string ext = lower_extension(path);
    for (const char* e : plot3d_ext)
        if (ext == e) return FileFormat::plot3d;
    if (ext == ".vtk") return FileFormat::vtk_legacy;
    if (ext == ".vtu") return FileFormat::vtu;
    if (ext == ".vts") return FileFormat::vts;
    if (ext == ".vtm") return FileFormat::vtm;
    if (ext == ".msh") return FileFormat::gmsh;
    if (ext == ".node" || ext == ".ele" || ext == ".face") return FileFormat::tetgen;
    if (ext == ".obj" || ext == ".ply" || ext == ".stl") return FileFormat::surface;
    // .off is both a surface and a tetrahedral format: the counts line tells them apart. A
    // file not there yet is one to write, and so a surface (tetrahedral OFF is read only).
    if (ext == ".off") return !std::filesystem::exists(path) || is_surface_off(path) ? FileFormat::surface : FileFormat::off;
    if (ext == ".mesh" || ext == ".meshb") return FileFormat::medit;
    // A case directory (with constant/polyMesh), its system/controlDict, or a .foam marker.
    if (openfoam_case_directory(path)) return FileFormat::openfoam;
    if (ext == ".cgns") return FileFormat::cgns;
    if (ext == ".exo" || ext == ".e" || ext == ".ex2") return FileFormat::exodus;
    return std::nullopt;
}

void check_magic(const std::string& path, FileFormat format) {
    auto expect = [&](bool ok, const std::string& what) {
        if (!ok)
            throw Error::at_byte("the file does not start like a " + std::string(format_name(format)) + " file (" + what +
                                     "); force another format with --from",
                                 path, 0);
    };
    switch (format) {
        case FileFormat::plot3d:
        case FileFormat::surface:  // OpenMesh checks its own formats
        case FileFormat::tetgen:  // no signature
        case FileFormat::openfoam: return;  // a directory: its reader checks each file's FoamFile header
        case FileFormat::off: {
            std::string h = head(path, 64);
            h.erase(0, h.find_first_not_of(" \t\r\n"));
            expect(!h.empty() && (std::isdigit(static_cast<unsigned char>(h[0])) || h[0] == '#' || h.rfind("OFF", 0) == 0 ||
                                  h.rfind("TOFF", 0) == 0),
                   "'OFF' or the vertex and tetrahedron counts expected");
            return;
        }
        case FileFormat::vtk_legacy: {
            expect(head(path, 22) == "# vtk DataFile Version", "'# vtk DataFile Version' expected");
            return;
        }
        case FileFormat::vtu:
        case FileFormat::vts:
        case FileFormat::vtm: {
            const std::string h = head(path, 1024);
            const std::size_t at = h.find("<VTKFile");
            expect(at != std::string::npos, "no <VTKFile> element in its first 1024 bytes");
            static constexpr std::string_view type[] = {"UnstructuredGrid", "StructuredGrid", "vtkMultiBlockDataSet"};
            const auto& want = type[format == FileFormat::vtu ? 0 : format == FileFormat::vts ? 1 : 2];
            const std::size_t t = h.find("type=\"", at);
            expect(t != std::string::npos && h.compare(t + 6, want.size() + 1, std::string(want) + "\"") == 0,
                   "VTKFile type=\"" + std::string(want) + "\" expected");
            return;
        }
        case FileFormat::medit: {
            std::string h = head(path, 4096);
            if (h.size() >= 4 && (h.compare(0, 4, std::string("\1\0\0\0", 4)) == 0 || h.compare(0, 4, std::string("\0\0\0\1", 4)) == 0))
                return;  // .meshb: the int32 1 that tells the byte order
            std::size_t at = 0;
            while (at < h.size()) {  // past blank lines and comments
                at = h.find_first_not_of(" \t\r\n", at);
                if (at == std::string::npos || h[at] != '#') break;
                at = h.find('\n', at);
            }
            std::string word = at == std::string::npos ? std::string() : h.substr(at, 20);
            std::transform(word.begin(), word.end(), word.begin(), [](unsigned char c) { return std::tolower(c); });
            expect(word == "meshversionformatted", "'MeshVersionFormatted' or the binary mark 1 expected");
            return;
        }
        case FileFormat::gmsh: {
            std::string h = head(path, 64);
            h.erase(0, h.find_first_not_of(" \t\r\n"));
            expect(h.rfind("$MeshFormat", 0) == 0, "'$MeshFormat' expected");
            return;
        }
        case FileFormat::cgns: {  // HDF5, or the older ADF
            const std::string h = head(path, 32);
            // ADF: "@(#)" (each byte with its high bit set), then "ADF Database Version".
            expect(h.rfind("\x89HDF\r\n\x1a\n", 0) == 0 || (h.size() >= 16 && h.compare(4, 12, "ADF Database") == 0),
                   "the HDF5 signature or an ADF header expected");
            return;
        }
        case FileFormat::exodus: {  // netCDF classic, 64-bit offset or CDF-5; or netCDF-4 (HDF5)
            const std::string h = head(path, 8);
            expect((h.size() >= 4 && h.compare(0, 3, "CDF") == 0 && (h[3] == 1 || h[3] == 2 || h[3] == 5)) ||
                       h.rfind("\x89HDF\r\n\x1a\n", 0) == 0,
                   "a netCDF ('CDF') or HDF5 signature expected");
            return;
        }
    }
}

namespace {

/// Where load_spec puts what it reads: grids from readers that build faces, meshes (no
/// faces) from those that can leave them out, and opaque surfaces.
struct SpecSink {
    std::function<void(Grid)> grid;
    std::function<void(MeshData, const std::string& file)> mesh;
    std::function<void(Surface)> surface;
};

/// A mesh to the sink, with what its reader set aside: the 2D cells as a surface of the
/// scene (a file of 2D cells only is a surface, not a grid), the counts in read_counts.
void sink_mesh(const SpecSink& sink, MeshData m, const std::string& file) {
    std::optional<Surface> surface = detail::set_aside_surface(m, file);
    if (surface && m.cells.size() == 0) {
        surface->read_counts = std::move(m.read_counts);
        return sink.surface(std::move(*surface));
    }
    if (surface) sink.surface(std::move(*surface));
    sink.mesh(std::move(m), file);
}

/// The one dispatch from a spec to its reader, for load_scene and load_meshes.
void load_spec(const std::string& spec, const LoadOptions& options, const SpecSink& sink) {
    {
        const auto parts = split_spec(spec);
        const std::string& main_file = parts[0];
        const auto format = options.format ? options.format : format_from_extension(main_file);
        if (!format)
            throw Error("unknown file format (by extension); force one with --from", main_file);
        check_magic(main_file, *format);
        switch (*format) {
            case FileFormat::plot3d: {
                std::string q;
                std::vector<std::string> functions;
                for (std::size_t i = 1; i < parts.size(); ++i) {
                    if (is_function_file(parts[i])) functions.push_back(parts[i]);
                    else if (q.empty()) q = parts[i];
                    else throw Error("a PLOT3D grid takes one Q file; a second one is given", parts[i]);
                }
                for (MeshData& m : read_plot3d_meshes(main_file, q, functions, options.plot3d))
                    sink_mesh(sink, std::move(m), main_file);
                break;
            }
            case FileFormat::vtk_legacy:
                only_one_file(parts, "VTK");
                if (is_vtk_polydata(main_file)) sink.surface(read_vtk_polydata(main_file));  // an opaque surface
                else sink_mesh(sink, read_vtk_legacy_data(main_file), main_file);
                break;
            case FileFormat::vtu:
            case FileFormat::vts:
                only_one_file(parts, "VTK XML");
                sink_mesh(sink, read_vtk_xml_data(main_file), main_file);
                break;
            case FileFormat::vtm: {
                only_one_file(parts, "VTK multi-block");
                std::vector<Surface> surfaces;
                for (MeshData& m : read_vtm_data(main_file, &surfaces)) sink_mesh(sink, std::move(m), main_file);
                for (Surface& surface : surfaces) sink.surface(std::move(surface));
                break;
            }
            case FileFormat::gmsh:
                only_one_file(parts, "Gmsh");
                sink_mesh(sink, read_gmsh_data(main_file), main_file);
                break;
            case FileFormat::tetgen:
                // "a.node+a.ele" names the pair explicitly; either one alone finds the other.
                for (std::size_t i = 1; i < parts.size(); ++i)
                    if (std::filesystem::path(parts[i]).replace_extension() != std::filesystem::path(main_file).replace_extension())
                        throw Error("TetGen files of one mesh share their base name; " + parts[i] + " does not", main_file);
                sink.grid(read_tetgen(main_file));
                break;
            case FileFormat::off:
                only_one_file(parts, "OFF");
                sink_mesh(sink, read_off_tetrahedra_data(main_file), main_file);
                break;
            case FileFormat::medit:
                if (parts.size() > 2) throw Error("a Medit mesh takes one solution file", main_file);
                sink_mesh(sink, read_medit_data(main_file, parts.size() == 2 ? parts[1] : std::string()), main_file);
                break;
            case FileFormat::openfoam:
                only_one_file(parts, "OpenFOAM case");
                sink_mesh(sink, read_openfoam_data(main_file, options.time), main_file);
                break;
            case FileFormat::cgns:
                only_one_file(parts, "CGNS");
                for (MeshData& m : read_cgns_meshes(main_file)) sink_mesh(sink, std::move(m), main_file);
                break;
            case FileFormat::exodus:
                only_one_file(parts, "Exodus II");
                for (MeshData& m : read_exodus_meshes(main_file, options.time)) sink_mesh(sink, std::move(m), main_file);
                break;
            case FileFormat::surface: {
                only_one_file(parts, "surface");
                Surface s = read_surface(main_file);
                s.name = std::filesystem::path(main_file).stem().string();
                sink.surface(std::move(s));
                break;
            }
        }
    }
}

}  // namespace

namespace {
/// --time names a time of formats that hold several; refused where no input has any.
void check_time_option(std::span<const std::string> specs, const LoadOptions& options) {
    if (options.time.empty()) return;
    for (const std::string& spec : specs) {
        const auto format = options.format ? options.format : format_from_extension(split_spec(spec)[0]);
        if (format && takes_time(*format)) return;
    }
    throw Error("--time " + options.time + ": no input holds several times (OpenFOAM cases and Exodus files do)");
}
}  // namespace

bool takes_time(FileFormat format) {
    switch (format) {
        case FileFormat::openfoam:
        case FileFormat::exodus: return true;
        default: return false;
    }
}

Scene load_scene(std::span<const std::string> specs, const LoadOptions& options) {
    check_time_option(specs, options);
    Scene scene;
    const SpecSink sink{[&](Grid g) { scene.add(std::move(g)); },
                        [&](MeshData m, const std::string& file) { scene.add(to_grid(std::move(m), file)); },
                        [&](Surface s) { scene.add_surface(std::move(s)); }};
    for (const std::string& spec : specs) load_spec(spec, options, sink);
    return scene;
}

std::vector<MeshData> load_meshes(std::span<const std::string> specs, const LoadOptions& options,
                                  std::vector<Surface>* surfaces) {
    check_time_option(specs, options);
    std::vector<MeshData> meshes;
    auto add = [&](MeshData m) {  // names made unique as Scene::add makes them
        m.name = unique_name(m.name, [&](const std::string& n) {
            return std::any_of(meshes.begin(), meshes.end(), [&](const MeshData& o) { return o.name == n; });
        });
        meshes.push_back(std::move(m));
    };
    const SpecSink sink{[&](Grid g) { add(to_mesh_data(std::move(g))); },
                        [&](MeshData m, const std::string&) { add(std::move(m)); },
                        [&](Surface surface) {
                            if (surfaces) surfaces->push_back(std::move(surface));
                        }};
    for (const std::string& spec : specs) load_spec(spec, options, sink);
    return meshes;
}

namespace {

/// PLOT3D output: the grid file at `path`; a Q file beside it (".q") when every grid has
/// density, momentum and energy; a function file (".f") for the other scalar fields asked
/// for with WriteOptions::fields. Multi-grid Fortran records, little-endian, float64 (the
/// layout most readers take), or ASCII.
void write_plot3d_grids(std::span<const Grid> grids, const std::string& path, const WriteOptions& options) {
    for (const Grid& g : grids)
        if (g.kind != GridKind::curvilinear)
            throw Error("grid '" + g.name + "' is unstructured; PLOT3D holds curvilinear blocks only", path);
    Plot3dLayout layout;
    layout.ascii = options.encoding == Encoding::ascii;
    layout.endian = Endian::little;
    layout.record_marker_bytes = layout.ascii ? 0 : 4;
    layout.multi_grid = true;
    layout.real_bytes = 8;
    layout.iblank = std::all_of(grids.begin(), grids.end(),
                                [](const Grid& g) { return g.vertex_properties.contains("iblank"); });
    static constexpr std::string_view q_fields[] = {"density", "momentum", "energy"};
    static constexpr std::string_view derived[] = {"velocity", "velocity_magnitude", "pressure", "mach", "iblank"};
    const bool has_q = std::all_of(grids.begin(), grids.end(), [](const Grid& g) {
        return std::all_of(std::begin(q_fields), std::end(q_fields),
                           [&](std::string_view f) { return g.vertex_properties.contains(f); });
    });
    auto asked = [&](std::string_view f) {
        return options.fields.empty() || std::find(options.fields.begin(), options.fields.end(), f) != options.fields.end();
    };
    const bool write_q = has_q && std::all_of(std::begin(q_fields), std::end(q_fields), asked);
    auto in = [](std::string_view f, const auto& list) { return std::find(std::begin(list), std::end(list), f) != std::end(list); };
    // The function file holds what the grid and Q files do not: the fields asked for, or every
    // real field (a vector as its three components) that all grids have. What cannot be
    // written is said, one line.
    std::vector<std::string> function_fields;
    std::vector<std::string> left;
    const auto kind = [](const Grid& g, const std::string& f) {
        return g.vertex_properties.find<double>(f) ? 1 : g.vertex_properties.find<glm::dvec3>(f) ? 3 : 0;
    };
    if (!options.fields.empty()) {
        for (const std::string& f : options.fields) {
            if (write_q && (in(f, q_fields) || in(f, derived))) continue;  // derived: recomputed on reading
            for (const Grid& g : grids)
                if (!kind(g, f) || kind(g, f) != kind(grids[0], f))
                    throw Error("grid '" + g.name + "' has no real vertex field '" + f + "' to write", path);
            function_fields.push_back(f);
        }
    } else {
        for (const auto& [f, array] : grids[0].vertex_properties.all()) {
            if (f == "iblank" && layout.iblank) continue;
            if (write_q && (in(f, q_fields) || in(f, derived))) continue;
            if (std::holds_alternative<std::vector<std::int32_t>>(array)) {
                left.push_back(f + " (integer)");
                continue;
            }
            if (const auto* t = std::get_if<TupleArray>(&array)) {
                left.push_back(f + " (" + std::to_string(t->n_components) + " components)");
                continue;
            }
            const bool everywhere = std::all_of(grids.begin(), grids.end(), [&](const Grid& g) { return kind(g, f) == kind(grids[0], f); });
            if (everywhere) function_fields.push_back(f);
            else left.push_back(f + " (not on every grid)");
        }
        for (const Grid& g : grids) {
            for (const auto& [f, array] : g.vertex_properties.all())
                if (&g != &grids[0] && !grids[0].vertex_properties.contains(f)) left.push_back(f + " (not on every grid)");
            for (const auto& [f, array] : g.cell_properties.all()) left.push_back(f + " (per cell)");
        }
        std::sort(left.begin(), left.end());
        left.erase(std::unique(left.begin(), left.end()), left.end());
    }
    std::string vectors;
    for (const std::string& f : function_fields)
        if (kind(grids[0], f) == 3) vectors += (vectors.empty() ? "" : ", ") + f;
    if (!vectors.empty())
        note(path, "vector fields written as their x, y and z components (NAME_x ...): " + vectors);
    if (!left.empty()) {
        std::string list;
        for (const std::string& f : left) list += (list.empty() ? "" : ", ") + f;
        note(path, "not written (PLOT3D holds real vertex fields of every grid): " + list);
    }
    const std::vector<MeshView> views(grids.begin(), grids.end());
    detail::note_whole_grid_dropped(views, path, "PLOT3D", [&](std::string_view a) {  // the Q file's header
        return write_q && (a == "mach" || a == "alpha" || a == "reynolds" || a == "time");
    });
    const std::filesystem::path base(path);
    const std::string q_path = write_q ? std::filesystem::path(base).replace_extension(".q").string() : "";
    write_plot3d(path, q_path, grids, layout);
    if (!function_fields.empty())
        write_plot3d_function(std::filesystem::path(base).replace_extension(".f").string(), grids, function_fields, layout);
}

/// Surfaces the file has no place for: each named in a note, with `why`, and in the summary.
void note_surfaces_not_written(std::span<const Surface> surfaces, const std::string& path, const std::string& why,
                               WriteSummary& summary) {
    for (const Surface& s : surfaces) {
        note(path, "surface '" + s.name + "' (" + std::to_string(s.positions.size()) + " points, " +
                       std::to_string(s.triangles.size()) + " triangles) is not written: " + why);
        summary.surfaces_not_written.push_back({s.name, s.positions.size(), s.triangles.size()});
    }
}

/// Why a volume format but .vtm leaves a scene's surfaces out.
std::string volume_format_holds_no_surface(FileFormat format) {
    return "a " + std::string(format_name(format)) +
           " file holds volume grids; write it to a surface format (.obj .ply .stl .off) or beside them in a .vtm";
}

}  // namespace

WriteSummary write_meshes(std::span<const MeshView> meshes, const std::string& path, FileFormat format,
                          const WriteOptions& options, std::span<const Surface> surfaces) {
    WriteSummary summary;
    if (format == FileFormat::vtm) {
        write_vtm(meshes, path, options, surfaces);
        return summary;
    }
    if (format == FileFormat::cgns) {  // zones of one base
        note_surfaces_not_written(surfaces, path, volume_format_holds_no_surface(format), summary);
        detail::note_whole_grid_dropped(meshes, path, format_name(format));
        write_cgns(meshes, path, options);
        return summary;
    }
    if (meshes.size() != 1)
        throw Error("the scene has " + std::to_string(meshes.size()) + " grids; a " + std::string(format_name(format)) +
                        " file holds one (write .vtm for several)",
                    path);
    if (format == FileFormat::plot3d || format == FileFormat::surface)
        throw Error("writing " + std::string(format_name(format)) + " files needs the grids' faces (write_scene)", path);
    note_surfaces_not_written(surfaces, path, volume_format_holds_no_surface(format), summary);
    const MeshView& g = meshes[0];
    if (format != FileFormat::vtk_legacy && format != FileFormat::vtu && format != FileFormat::vts)
        detail::note_whole_grid_dropped(meshes, path, format_name(format));
    switch (format) {
        case FileFormat::vtk_legacy: return write_vtk_legacy(g, path, options), summary;
        case FileFormat::vtu: return write_vtu(g, path, options), summary;
        case FileFormat::vts: return write_vts(g, path, options), summary;
        case FileFormat::gmsh: return write_gmsh(g, path, options), summary;
        case FileFormat::tetgen: return write_tetgen(g, path, options), summary;
        case FileFormat::medit: return write_medit(g, path, options), summary;
        case FileFormat::vtm:
        case FileFormat::plot3d:
        case FileFormat::surface:
        case FileFormat::openfoam:
        case FileFormat::cgns:
        case FileFormat::exodus:
        case FileFormat::off: break;
    }
    throw Error("writing " + std::string(format_name(format)) + " files is not supported here", path);
}

namespace {

/// The grids' outer boundary as a surface file, with a note of the coincident points merged.
WriteSummary write_boundary_surface(std::span<const Grid> grids, const std::string& path, const WriteOptions& options) {
    // What a surface file has no place for, in one line: fields, attributes, FieldData arrays.
    std::vector<std::string> fields, whole;
    for (const Grid& g : grids) {
        for (const PropertySet* set : {&g.vertex_properties, &g.cell_properties})
            for (const std::string& n : set->names()) fields.push_back(n);
        for (const auto& [n, v] : g.attributes) whole.push_back(n);
        for (const DatasetArray& a : g.dataset_arrays) whole.push_back(a.name);
    }
    const auto listed = [](std::vector<std::string>& list_of) {
        std::sort(list_of.begin(), list_of.end());
        list_of.erase(std::unique(list_of.begin(), list_of.end()), list_of.end());
        std::string list;
        for (const std::string& n : list_of) list += (list.empty() ? "" : ", ") + n;
        return list;
    };
    const std::string field_list = listed(fields), whole_list = listed(whole);
    if (!field_list.empty() || !whole_list.empty())
        note(path, "not written (a surface file holds points and triangles): " +
                           (field_list.empty() ? "" : "fields " + field_list) +
                           (!field_list.empty() && !whole_list.empty() ? "; " : "") +
                           (whole_list.empty() ? "" : "whole-grid data " + whole_list));
    BoundaryMerge merge;
    const Surface s = boundary_surface(grids, &merge);
    write_surface(path, s.positions, s.triangles, options.encoding != Encoding::ascii);
    const WriteSummary written{s.positions.size(), s.triangles.size(), {}};
    if (!merge.points) return written;
    std::string text = std::to_string(merge.points) + " coincident boundary points merged";
    if (merge.faces) text += "; " + std::to_string(merge.faces) + " faces between them left out (inner walls)";
    if (merge.collapsed) text += "; " + std::to_string(merge.collapsed) + " faces left out as collapsed (under 3 corners)";
    note(path, text);
    return written;
}

/// The scene's surfaces joined into one file (a surface file, or a file of 2D cells only).
WriteSummary write_joined_surfaces(std::span<const Surface> surfaces, const std::string& path, const WriteOptions& options) {
    const bool binary = options.encoding != Encoding::ascii;
    if (surfaces.size() == 1) {
        write_surface(path, surfaces[0].positions, surfaces[0].triangles, binary);
        return {surfaces[0].positions.size(), surfaces[0].triangles.size(), {}};
    }
    Surface joined;
    for (const Surface& s : surfaces) {
        const auto offset = static_cast<Index>(joined.positions.size());
        joined.positions.insert(joined.positions.end(), s.positions.begin(), s.positions.end());
        for (const auto& t : s.triangles) joined.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    }
    write_surface(path, joined.positions, joined.triangles, binary);
    return {joined.positions.size(), joined.triangles.size(), {}};
}

}  // namespace

WriteSummary write_grid(const Grid& grid, const std::string& path, FileFormat format, const WriteOptions& options) {
    if (format == FileFormat::surface) return write_boundary_surface(std::span<const Grid>(&grid, 1), path, options);
    if (format == FileFormat::plot3d) write_plot3d_grids(std::span<const Grid>(&grid, 1), path, options);
    else {
        const MeshView view(grid);
        write_meshes(std::span<const MeshView>(&view, 1), path, format, options);
    }
    return {};
}

WriteSummary write_scene(const Scene& scene, const std::string& path, FileFormat format, const WriteOptions& options) {
    if (format == FileFormat::surface && scene.size() >= 1) {
        WriteSummary summary;
        note_surfaces_not_written(scene.surfaces(), path, "the file holds the grids' boundary", summary);
        WriteSummary boundary = write_boundary_surface(scene.grids(), path, options);
        boundary.surfaces_not_written = std::move(summary.surfaces_not_written);
        return boundary;
    }
    if (format == FileFormat::surface && !scene.surfaces().empty()) return write_joined_surfaces(scene.surfaces(), path, options);
    if (format == FileFormat::plot3d) {
        WriteSummary summary;
        note_surfaces_not_written(scene.surfaces(), path, volume_format_holds_no_surface(format), summary);
        write_plot3d_grids(scene.grids(), path, options);
        return summary;
    }
    const std::vector<MeshView> views(scene.grids().begin(), scene.grids().end());
    return write_meshes(views, path, format, options, scene.surfaces());
}

}  // namespace polyvol
