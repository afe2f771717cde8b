// SPDX-License-Identifier: MIT
// Files: load options from keyword arguments, polyvol.convert and polyvol.tetrahedralize.
#include <filesystem>

#include "bindings.hpp"
#include "polyvol/convert/surface_io.hpp"
#include "polyvol/convert/tetgen.hpp"
#include "polyvol/convert/tetrahedralize.hpp"

namespace polyvol::python {

namespace {

std::optional<bool> opt_bool(py::handle h) { return h.is_none() ? std::nullopt : std::optional<bool>(h.cast<bool>()); }

std::vector<std::string> specs_of(py::handle h) {
    std::vector<std::string> out;
    if (py::isinstance<py::str>(h) || py::hasattr(h, "__fspath__")) return {str_of(h)};
    for (auto x : h) out.push_back(str_of(x));
    return out;
}

std::string lower_extension(const std::string& path) {
    std::string e = std::filesystem::path(path).extension().string();
    for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
    return e;
}

}  // namespace

LoadOptions load_options_from(const py::dict& kwargs, const std::vector<std::string>& also_allowed) {
    LoadOptions o;
    for (auto [k, v] : kwargs) {
        const std::string key = k.cast<std::string>();
        if (key == "format") {
            if (v.is_none()) continue;
            o.format = format_from_name(v.cast<std::string>());
            if (!o.format) throw Error("format: unknown format '" + v.cast<std::string>() + "'");
        } else if (key == "endian") {
            if (v.is_none()) continue;
            const std::string e = v.cast<std::string>();
            if (e != "little" && e != "big") throw Error("endian: 'little' or 'big', not '" + e + "'");
            o.plot3d.endian = e == "big" ? Endian::big : Endian::little;
        } else if (key == "records") {
            o.plot3d.fortran_records = opt_bool(v);
        } else if (key == "multi_grid") {
            o.plot3d.multi_grid = opt_bool(v);
        } else if (key == "iblank") {
            o.plot3d.iblank = opt_bool(v);
        } else if (key == "ascii") {
            o.plot3d.ascii = opt_bool(v);
        } else if (key == "real_bytes") {
            if (v.is_none()) continue;
            const int b = v.cast<int>();
            if (b != 4 && b != 8) throw Error("real_bytes: 4 or 8, not " + std::to_string(b));
            o.plot3d.real_bytes = b;
        } else if (key == "gamma") {
            o.plot3d.gamma = v.cast<double>();
            if (!(o.plot3d.gamma > 1.0 && o.plot3d.gamma <= 10.0)) throw Error("gamma: must be in (1, 10]");
        } else if (key == "function_names") {
            o.plot3d.function_names = v.cast<std::vector<std::string>>();
        } else if (std::find(also_allowed.begin(), also_allowed.end(), key) == also_allowed.end()) {
            throw Error("unknown option '" + key +
                        "' (format, endian, records, multi_grid, iblank, ascii, real_bytes, gamma, function_names)");
        }
    }
    return o;
}

namespace {

py::object convert(py::handle inputs, py::handle output, py::kwargs kwargs) {
    const std::vector<std::string> specs = specs_of(inputs);
    const std::string out = str_of(output);
    const std::vector<std::string> write_keys{"output_format", "fields", "encoding", "compression_level",
                                              "gmsh_version", "vtk_header", "vtk_inline"};
    py::dict kw(kwargs);
    const LoadOptions load = load_options_from(kw, write_keys);
    std::optional<FileFormat> format = format_from_extension(out);
    WriteOptions w;
    if (kw.contains("output_format")) {
        format = format_from_name(kw["output_format"].cast<std::string>());
        if (!format) throw Error("output_format: unknown format '" + kw["output_format"].cast<std::string>() + "'");
    }
    if (!format) throw Error("cannot tell the output format from the extension; give output_format", out);
    if (kw.contains("fields")) w.fields = kw["fields"].cast<std::vector<std::string>>();
    if (kw.contains("encoding")) {
        const std::string e = kw["encoding"].cast<std::string>();
        if (e != "ascii" && e != "binary" && e != "compressed") throw Error("encoding: ascii, binary or compressed, not '" + e + "'");
        w.encoding = e == "ascii" ? Encoding::ascii : e == "compressed" ? Encoding::compressed : Encoding::binary;
    }
    if (kw.contains("compression_level")) {
        w.compression_level = kw["compression_level"].cast<int>();
        if (w.compression_level < 0 || w.compression_level > 12) throw Error("compression_level: 0 to 12");
    }
    if (kw.contains("gmsh_version")) w.gmsh_version = kw["gmsh_version"].cast<int>();
    if (kw.contains("vtk_header")) w.vtk_header_bytes = kw["vtk_header"].cast<int>();
    if (kw.contains("vtk_inline")) w.vtk_appended = !kw["vtk_inline"].cast<bool>();
    if (w.gmsh_version != 41 && w.gmsh_version != 22) throw Error("gmsh_version: 41 or 22");
    if (w.vtk_header_bytes != 4 && w.vtk_header_bytes != 8) throw Error("vtk_header: 4 or 8");

    nlohmann::json grids = nlohmann::json::array();
    {
        py::gil_scoped_release nogil;
        auto describe = [&grids](const MeshView& g) {
            grids.push_back({{"name", g.name}, {"vertices", g.positions.size()}, {"cells", g.n_cells()}});
        };
        if (*format == FileFormat::plot3d || *format == FileFormat::surface) {
            const Scene scene = pipeline::load({specs, load, false});
            write_scene(scene, out, *format, w);
            for (const Grid& g : scene.grids()) describe(MeshView(g));
        } else {
            const std::vector<MeshData> meshes = load_meshes(specs, load);
            const std::vector<MeshView> views(meshes.begin(), meshes.end());
            write_meshes(views, out, *format, w);
            for (const MeshView& g : views) describe(g);
        }
    }
    return to_python({{"inputs", specs}, {"output", out}, {"format", std::string(format_name(*format))}, {"grids", grids}});
}

std::shared_ptr<PyScene> tetrahedralize(py::handle source, py::handle output, py::handle split, py::handle quality,
                                        double min_dihedral, double max_volume, double time_limit) {
    std::string split_s = split.is_none() ? "" : py::str(split).cast<std::string>();
    if (!split_s.empty() && split_s != "5" && split_s != "6") throw Error("split: 5 or 6");
    Scene in;
    std::string input;
    if (py::isinstance<PyScene>(source)) {
        in = *source.cast<std::shared_ptr<PyScene>>()->scene;  // copied: the source stays as it is
    } else if (py::isinstance<PyGrid>(source)) {
        in.add(source.cast<const PyGrid&>().grid());
    } else {
        input = str_of(source);
    }
    TetgenOptions tetgen;
    tetgen.max_radius_edge = quality.is_none() ? 1.5 : quality.cast<double>();
    tetgen.min_dihedral_degrees = min_dihedral;
    tetgen.max_volume = max_volume;
    tetgen.time_limit_seconds = time_limit;
    const std::string out = output.is_none() ? "" : str_of(output);
    Scene result;
    {
        py::gil_scoped_release nogil;
        const std::string e = lower_extension(input);
        const bool surface = !input.empty() && (e == ".obj" || e == ".ply" || e == ".stl" || (e == ".off" && is_surface_off(input)));
        if (surface) {
            if (!split_s.empty()) throw Error("split: is for grids; the input is a surface", input);
            const Surface s = read_surface(input);
            try {
                result.add(tetrahedralize_surface(s, tetgen, std::filesystem::path(input).stem().string()));
            } catch (const Error& err) {
                throw Error(err.message(), input);
            }
        } else {
            if (!quality.is_none() || max_volume > 0 || min_dihedral > 0)
                throw Error("quality, min_dihedral and max_volume are TetGen options, for surfaces; a grid is split without TetGen");
            if (!input.empty()) in = load_scene(std::vector<std::string>{input});
            for (const Grid& g : in.grids()) {
                HexSplit hs = HexSplit::six;
                if (split_s == "5" || (split_s.empty() && g.kind == GridKind::curvilinear)) hs = HexSplit::five;
                result.add(split_to_tetrahedra(g, hs));
            }
        }
        if (!out.empty()) {
            const auto f = format_from_extension(out);
            if (!f || *f == FileFormat::plot3d || *f == FileFormat::off)
                throw Error("tetrahedralize writes tetrahedra (.vtu, .vtk, .msh, .node, .mesh, .vtm)", out);
            write_scene(result, out, *f);
        }
    }
    return std::make_shared<PyScene>(std::move(result));
}

}  // namespace

void bind_files(py::module_& m) {
    m.def("convert", &convert, py::arg("inputs"), py::arg("output"), R"doc(
convert(inputs, output, **options) -> dict: read specs (one or a list), write them in the format
output's extension (or output_format) names, as `polyvol convert` does. Options: load's (format,
endian, ...), and fields (names kept), encoding ('ascii', 'binary', 'compressed'),
compression_level (0-12), gmsh_version (41, 22), vtk_header (4, 8), vtk_inline.)doc");
    m.def("tetrahedralize", &tetrahedralize, py::arg("source"), py::arg("output") = py::none(), py::kw_only(),
          py::arg("split") = py::none(), py::arg("quality") = py::none(), py::arg("min_dihedral") = 0.0,
          py::arg("max_volume") = 0.0, py::arg("time_limit") = 0.0, R"doc(
tetrahedralize(source, output=None, *, split=None, quality=None, ...) -> Scene of tetrahedral grids.

source: a spec, a Scene or a Grid (split into tetrahedra without TetGen: blocks 5 a hexahedron by
default, split=6 for Kuhn's 6; unstructured grids by the smallest-vertex rule), or a closed surface
file (.obj .ply .stl .off) meshed by TetGen (quality: radius-edge bound, default 1.5; min_dihedral,
max_volume, time_limit seconds). output: also write the result there.)doc");
}

}  // namespace polyvol::python
