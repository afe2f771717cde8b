// SPDX-License-Identifier: MIT
// The PLOT3D reader: one detected layout drives one reader for grid, Q and function files.
#include "polyvol/convert/plot3d.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <glm/geometric.hpp>

#include "plot3d_layout.hpp"
#include "polyvol/mesh/memory.hpp"

namespace polyvol {

namespace {

using plot3d::Detection;
using plot3d::Header;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

struct Block {
    std::array<Index, 3> dims{0, 0, 0};
    std::vector<glm::dvec3> positions;
    std::vector<std::int32_t> iblank;
    std::array<double, 4> q_header{};  ///< mach, alpha, reynolds, time
    std::vector<double> density;
    std::vector<glm::dvec3> momentum;
    std::vector<double> energy;
    std::vector<std::pair<std::string, std::vector<double>>> functions;
};

struct OpenFile {
    std::vector<std::uint8_t> bytes;
    Detection detection;
    Plot3dFileReport report;
};

/// The file read whole and its layout chosen; `detection.stream` stands at the first data.
OpenFile open_file(const std::string& path, Plot3dFileKind kind, const Plot3dOptions& options) {
    auto bytes = read_file_bytes(path);
    Detection d = plot3d::detect(bytes, path, kind, options);
    Plot3dFileReport report;
    report.path = path;
    report.kind = kind;
    report.layout = d.layout;
    report.trailing = d.trailing;
    report.note = describe(d.layout, kind);
    if (d.trailing != 0)
        report.note += "; " + std::to_string(d.trailing) + " trailing zero bytes after the data ignored";
    return OpenFile{std::move(bytes), std::move(d), std::move(report)};
}

/// Reads one coordinate array into component `axis` of out, refusing NaN and infinity.
void read_coordinates(plot3d::ValueStream& s, std::size_t block, std::array<Index, 3> dims, int axis,
                      std::vector<double>& scratch, std::vector<glm::dvec3>& out) {
    static const char* names[] = {"x", "y", "z"};
    const std::string what = "block " + std::to_string(block + 1) + " " + names[axis] + " coordinates";
    const std::uint64_t start = s.position();
    s.read_reals(scratch.size(), scratch.data(), what.c_str());
    for (std::size_t p = 0; p < scratch.size(); ++p) {
        if (!std::isfinite(scratch[p])) {
            const std::size_t i = p % dims[0], j = p / dims[0] % dims[1], k = p / dims[0] / dims[1];
            throw s.error_at(start + p * s.real_units(),
                             "block " + std::to_string(block + 1) + " point " + std::to_string(p) +
                                 " (i, j, k = " + std::to_string(i) + ", " + std::to_string(j) + ", " +
                                 std::to_string(k) + "): " + names[axis] + " coordinate is " +
                                 (std::isnan(scratch[p]) ? "NaN" : "infinite"));
        }
        out[p][axis] = scratch[p];
    }
}

std::vector<Block> read_grid_file(OpenFile& f) {
    plot3d::ValueStream& s = f.detection.stream;
    const Header& h = f.detection.header;
    std::vector<Block> blocks(h.blocks.size());
    for (std::size_t b = 0; b < blocks.size(); ++b) {
        const auto& bh = h.blocks[b];
        if (bh.dims[0] < 2 || bh.dims[1] < 2 || bh.dims[2] < 2)
            throw s.error_at(bh.dims_unit,
                             "block " + std::to_string(b + 1) + " is " + plot3d::describe_dims(bh, 3) +
                                 " points: a 3D block needs at least 2 points in each direction");
        Block& out = blocks[b];
        for (int a = 0; a < 3; ++a) out.dims[std::size_t(a)] = static_cast<Index>(bh.dims[std::size_t(a)]);
        std::vector<double> scratch(bh.points);
        out.positions.resize(bh.points);
        for (int axis = 0; axis < 3; ++axis) read_coordinates(s, b, out.dims, axis, scratch, out.positions);
        if (f.detection.layout.iblank) {
            out.iblank.resize(bh.points);
            const std::string what = "block " + std::to_string(b + 1) + " IBLANK";
            s.read_ints(out.iblank.size(), out.iblank.data(), what.c_str());
        }
    }
    return blocks;
}

/// A Q or function file must have the grid file's blocks, in the same order.
void check_blocks(const OpenFile& f, const std::vector<Block>& blocks, const std::string& grid_path) {
    const plot3d::ValueStream& s = f.detection.stream;
    const Header& h = f.detection.header;
    if (h.blocks.size() != blocks.size())
        throw s.error_at(0, "the file has " + std::to_string(h.blocks.size()) + " blocks, the grid file " +
                                grid_path + " has " + std::to_string(blocks.size()));
    for (std::size_t b = 0; b < blocks.size(); ++b) {
        const auto& d = h.blocks[b].dims;
        const auto& g = blocks[b].dims;
        if (std::uint64_t(d[0]) != g[0] || std::uint64_t(d[1]) != g[1] || std::uint64_t(d[2]) != g[2])
            throw s.error_at(h.blocks[b].dims_unit, "block " + std::to_string(b + 1) + " is " +
                                                        std::to_string(d[0]) + " x " + std::to_string(d[1]) +
                                                        " x " + std::to_string(d[2]) +
                                                        " points, but the grid's is " + std::to_string(g[0]) +
                                                        " x " + std::to_string(g[1]) + " x " +
                                                        std::to_string(g[2]) + " (" + grid_path + ")");
    }
}

void read_q_file(OpenFile& f, std::vector<Block>& blocks, const std::string& grid_path) {
    check_blocks(f, blocks, grid_path);
    plot3d::ValueStream& s = f.detection.stream;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
        Block& out = blocks[b];
        const std::size_t n = out.positions.size();
        const std::string block = "block " + std::to_string(b + 1);
        s.read_reals(4, out.q_header.data(), (block + " free-stream conditions").c_str());
        out.density.resize(n);
        out.energy.resize(n);
        out.momentum.resize(n);
        s.read_reals(n, out.density.data(), (block + " density").c_str());
        std::vector<double> scratch(n);
        static const char* axes[] = {" x momentum", " y momentum", " z momentum"};
        for (int a = 0; a < 3; ++a) {
            s.read_reals(n, scratch.data(), (block + axes[a]).c_str());
            for (std::size_t p = 0; p < n; ++p) out.momentum[p][a] = scratch[p];
        }
        s.read_reals(n, out.energy.data(), (block + " stagnation energy").c_str());
    }
}

/// The names file of a function file: its stem with ".nam".
std::string function_names_path(const std::string& function_path) {
    return std::filesystem::path(function_path).replace_extension(".nam").string();
}

/// The names in a function file's names file, one a line (blank lines skipped); none when
/// there is no such file. Throws polyvol::Error on a name repeated.
std::vector<std::string> read_function_names(const std::string& function_path) {
    const std::string path = function_names_path(function_path);
    std::vector<std::string> names;
    std::ifstream in(path);
    if (!in) return names;
    std::string line;
    for (std::size_t n = 1; std::getline(in, line); ++n) {
        const auto a = line.find_first_not_of(" \t\r"), b = line.find_last_not_of(" \t\r");
        if (a == std::string::npos) continue;
        std::string name = line.substr(a, b - a + 1);
        if (std::find(names.begin(), names.end(), name) != names.end())
            throw Error("function name '" + name + "' is given twice", path, Error::Where::line, n);
        names.push_back(std::move(name));
    }
    return names;
}

/// Returns the number of variable names used.
std::size_t read_function_file(OpenFile& f, std::vector<Block>& blocks, const std::string& grid_path,
                               const std::vector<std::string>& names, std::size_t first_name) {
    check_blocks(f, blocks, grid_path);
    plot3d::ValueStream& s = f.detection.stream;
    const Header& h = f.detection.header;
    std::size_t used = 0;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
        const std::size_t nvar = std::size_t(h.blocks[b].nvar);
        if (!names.empty() && first_name + nvar > names.size())
            throw s.error_at(h.blocks[b].dims_unit, "block " + std::to_string(b + 1) + " has " +
                                                        std::to_string(nvar) + " variables, but only " +
                                                        std::to_string(names.size()) +
                                                        " function names are given in all");
        for (std::size_t v = 0; v < nvar; ++v) {
            const std::size_t index = first_name + v;
            std::string name = names.empty() ? std::string("f") : names[index];
            if (names.empty()) name += std::to_string(index);  // not "f" + s: GCC 12 -Wrestrict
            std::vector<double> values(blocks[b].positions.size());
            const std::string what = "block " + std::to_string(b + 1) + " variable '" + name + "'";
            s.read_reals(values.size(), values.data(), what.c_str());
            blocks[b].functions.emplace_back(std::move(name), std::move(values));
        }
        used = std::max(used, nvar);
    }
    return used;
}

void add_q_properties(MeshData& g, Block& b, double gamma) {
    g.attributes["mach"] = b.q_header[0];
    g.attributes["alpha"] = b.q_header[1];
    g.attributes["reynolds"] = b.q_header[2];
    g.attributes["time"] = b.q_header[3];
    const std::size_t n = b.density.size();
    std::vector<glm::dvec3> velocity(n);
    std::vector<double> speed(n), pressure(n), mach(n);
    for (std::size_t p = 0; p < n; ++p) {
        const double rho = b.density[p];
        const glm::dvec3 m = b.momentum[p];
        if (rho == 0.0) {
            velocity[p] = glm::dvec3(nan);
            speed[p] = pressure[p] = mach[p] = nan;
            continue;
        }
        velocity[p] = m / rho;
        speed[p] = glm::length(velocity[p]);
        pressure[p] = (gamma - 1.0) * (b.energy[p] - 0.5 * glm::dot(m, m) / rho);
        const double c2 = gamma * pressure[p] / rho;
        mach[p] = c2 > 0.0 && std::isfinite(c2) ? speed[p] / std::sqrt(c2) : nan;
    }
    g.vertex_properties.add("density", std::move(b.density));
    g.vertex_properties.add("momentum", std::move(b.momentum));
    g.vertex_properties.add("energy", std::move(b.energy));
    g.vertex_properties.add("velocity", std::move(velocity));
    g.vertex_properties.add("velocity_magnitude", std::move(speed));
    g.vertex_properties.add("pressure", std::move(pressure));
    g.vertex_properties.add("mach", std::move(mach));
}

}  // namespace

Plot3dFileReport detect_plot3d_layout(const std::string& path, Plot3dFileKind kind,
                                      const Plot3dOptions& options) {
    return open_file(path, kind, options).report;
}

namespace {

/// What reading the blocks of `h` will hold, before reading them: positions, IBLANK, the Q
/// file's 11 stored and derived values a point, the hexahedra's 8 indices a point and, for
/// a Grid, the topology's ~6 faces a point.
std::uint64_t estimate_bytes(const Header& h, bool with_q, bool with_faces) {
    const std::uint64_t per_point = sizeof(glm::dvec3) + sizeof(std::int32_t) + (with_q ? 11 * sizeof(double) : 0) +
                                    8 * sizeof(Index) + (with_faces ? 6 * 8 * sizeof(Index) : 0);
    std::uint64_t points = 0;
    for (const auto& b : h.blocks) points = saturating_add(points, b.points);
    return saturating_mul(points, per_point);
}

}  // namespace

namespace {

/// The blocks as cells and fields, and the files' reports.
std::vector<MeshData> read_blocks(const std::string& grid_path, const std::string& q_path,
                                  std::span<const std::string> function_paths, const Plot3dOptions& options,
                                  bool with_faces, std::vector<Plot3dFileReport>& reports) {
    std::vector<MeshData> meshes;
    std::vector<Block> blocks;
    const bool has_q = !q_path.empty();
    {
        OpenFile f = open_file(grid_path, Plot3dFileKind::grid, options);
        check_memory(estimate_bytes(f.detection.header, has_q, with_faces),
                     "the grid's " + plot3d::describe_blocks(f.detection.header, 3) + " points" +
                         (has_q ? " with their Q fields" : "") + (with_faces ? " and faces" : ""),
                     grid_path);
        blocks = read_grid_file(f);
        reports.push_back(std::move(f.report));
    }
    if (has_q) {
        OpenFile f = open_file(q_path, Plot3dFileKind::q, options);
        read_q_file(f, blocks, grid_path);
        reports.push_back(std::move(f.report));
    }
    std::size_t names_used = 0;
    for (const std::string& path : function_paths) {
        OpenFile f = open_file(path, Plot3dFileKind::function, options);
        // Without names given, a names file beside the function file (same stem, ".nam",
        // one name a line, as polyvol writes it) names its variables.
        const std::vector<std::string> sidecar =
            options.function_names.empty() ? read_function_names(path) : std::vector<std::string>{};
        if (!sidecar.empty()) {
            for (const auto& b : f.detection.header.blocks)
                if (std::size_t(b.nvar) != sidecar.size())
                    throw Error(std::to_string(sidecar.size()) + " names for the " + std::to_string(b.nvar) +
                                    " variables a block of " + path + " has",
                                function_names_path(path));
            (void)read_function_file(f, blocks, grid_path, sidecar, 0);
        } else {
            names_used += read_function_file(f, blocks, grid_path, options.function_names, names_used);
        }
        reports.push_back(std::move(f.report));
    }
    if (!function_paths.empty() && !options.function_names.empty() &&
        names_used != options.function_names.size())
        throw Error(std::to_string(options.function_names.size()) + " function names are given for " +
                        std::to_string(names_used) + " function file variables",
                    function_paths.empty() ? grid_path : function_paths.back());

    const std::string stem = std::filesystem::path(grid_path).stem().string();
    for (std::size_t b = 0; b < blocks.size(); ++b) {
        Block& block = blocks[b];
        std::string name = blocks.size() == 1 ? stem : stem + "/" + std::to_string(b + 1);
        MeshData m = make_curvilinear_mesh(std::move(name), block.dims, std::move(block.positions),
                                           std::move(block.iblank));
        if (has_q) add_q_properties(m, block, options.gamma);
        for (auto& [fname, values] : block.functions) m.vertex_properties.add(fname, std::move(values));
        meshes.push_back(std::move(m));
    }
    return meshes;
}

}  // namespace

Plot3dData read_plot3d_data(const std::string& grid_path, const std::string& q_path,
                            std::span<const std::string> function_paths, const Plot3dOptions& options) {
    Plot3dData data;
    for (MeshData& m : read_blocks(grid_path, q_path, function_paths, options, true, data.files))
        data.grids.push_back(to_grid(std::move(m), grid_path));
    return data;
}

std::vector<MeshData> read_plot3d_meshes(const std::string& grid_path, const std::string& q_path,
                                         std::span<const std::string> function_paths, const Plot3dOptions& options) {
    std::vector<Plot3dFileReport> reports;
    return read_blocks(grid_path, q_path, function_paths, options, false, reports);
}

std::vector<Grid> read_plot3d(const std::string& grid_path, const std::string& q_path,
                              std::span<const std::string> function_paths, const Plot3dOptions& options) {
    return std::move(read_plot3d_data(grid_path, q_path, function_paths, options).grids);
}

std::optional<double> plot3d_free_stream(const Grid& grid, std::string_view field, double gamma) {
    const auto mach = grid.attributes.find("mach");
    if (mach == grid.attributes.end() || !std::isfinite(mach->second)) return std::nullopt;
    const double m = mach->second;
    if (field == "density") return 1.0;
    if (field == "pressure") return 1.0 / gamma;
    if (field == "velocity_magnitude" || field == "momentum" || field == "mach") return m;
    if (field == "energy") return 1.0 / (gamma * (gamma - 1.0)) + 0.5 * m * m;
    return std::nullopt;
}

}  // namespace polyvol
