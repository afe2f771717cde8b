// SPDX-License-Identifier: MIT
#include "polyvol/convert/exodus.hpp"
#include "polyvol/convert/notes.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <cstring>
#include <limits>

#include <exodusII.h>

#include "polyvol/mesh/memory.hpp"

#include "byte_buffer.hpp"
#include "cell_codes.hpp"
#include "fields.hpp"
#include "shared_library.hpp"

namespace polyvol {

namespace {

/// libexoIIv2c's entry points that the reader calls, bound when the first Exodus file is read
/// (shared_library.hpp says why).
struct ExodusApi {
    decltype(&::ex_opts) opts;
    decltype(&::ex_open_int) open_int;
    decltype(&::ex_close) close;
    decltype(&::ex_get_init) get_init;
    decltype(&::ex_get_coord) get_coord;
    decltype(&::ex_get_ids) get_ids;
    decltype(&::ex_inquire_int) inquire_int;
    decltype(&::ex_get_all_times) get_all_times;
    decltype(&::ex_get_variable_param) get_variable_param;
    decltype(&::ex_get_variable_names) get_variable_names;
    decltype(&::ex_get_truth_table) get_truth_table;
    decltype(&::ex_get_block) get_block;
    decltype(&::ex_get_conn) get_conn;
    decltype(&::ex_get_var) get_var;
    std::string error;  // why the library cannot be used; empty when it can
};

const ExodusApi& exodus_api(const std::string& path) {
    static const ExodusApi api = [] {
        detail::SharedLibrary lib(POLYVOL_EXODUS_SONAME, "libexodusii5");
        ExodusApi a;
        lib.bind(a.opts, "ex_opts");
        lib.bind(a.open_int, "ex_open_int");
        lib.bind(a.close, "ex_close");
        lib.bind(a.get_init, "ex_get_init");
        lib.bind(a.get_coord, "ex_get_coord");
        lib.bind(a.get_ids, "ex_get_ids");
        lib.bind(a.inquire_int, "ex_inquire_int");
        lib.bind(a.get_all_times, "ex_get_all_times");
        lib.bind(a.get_variable_param, "ex_get_variable_param");
        lib.bind(a.get_variable_names, "ex_get_variable_names");
        lib.bind(a.get_truth_table, "ex_get_truth_table");
        lib.bind(a.get_block, "ex_get_block");
        lib.bind(a.get_conn, "ex_get_conn");
        lib.bind(a.get_var, "ex_get_var");
        a.error = lib.error();
        if (a.error.empty()) a.opts(0);  // no messages of its own, and never exit(): errors come back as codes
        return a;
    }();
    if (!api.error.empty()) throw Error("reading Exodus II " + api.error, path);
    return api;
}

class ExodusFile {
public:
    explicit ExodusFile(const std::string& path) : ex(exodus_api(path)), file_(path) {
        int comp_ws = 8, io_ws = 0;
        float version = 0;
        id_ = ex.open_int(path.c_str(), EX_READ, &comp_ws, &io_ws, &version, EX_API_VERS_NODOT);
        if (id_ < 0) throw Error("cannot open as Exodus II (netCDF error " + std::to_string(id_) + ")", path);
    }
    ~ExodusFile() {
        if (id_ >= 0) ex.close(id_);
    }
    ExodusFile(const ExodusFile&) = delete;
    ExodusFile& operator=(const ExodusFile&) = delete;
    int id() const { return id_; }
    void check(int ier, const std::string& where) const {
        if (ier < 0) throw Error(where + ": cannot be read (Exodus error " + std::to_string(ier) + ")", file_);
    }
    [[noreturn]] void fail(const std::string& where, const std::string& what) const { throw Error(where + ": " + what, file_); }

    const ExodusApi& ex;

private:
    std::string file_;
    int id_ = -1;
};

/// A block's element type: a volume cell (corners first), or a lower-dimensional element.
struct BlockType {
    bool volume = false, lower = false;
    detail::FileCellType cell{};
};
BlockType block_type(std::string name, int nodes) {
    std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::toupper(c); });
    BlockType b;
    auto family = [&](CellType t, std::initializer_list<int> allowed) {
        if (std::find(allowed.begin(), allowed.end(), nodes) == allowed.end()) return;
        b.volume = true;
        b.cell = {t, nodes, nodes != descriptor(t).n_vertices};
    };
    if (name.rfind("TET", 0) == 0) family(CellType::tetrahedron, {4, 8, 10, 14, 15});
    else if (name.rfind("HEX", 0) == 0) family(CellType::hexahedron, {8, 9, 20, 27});
    else if (name.rfind("WEDGE", 0) == 0) family(CellType::wedge, {6, 15, 16, 18});
    else if (name.rfind("PYRA", 0) == 0) family(CellType::pyramid, {5, 13, 14, 18, 19});
    else {
        static constexpr std::string_view lower[] = {"TRI", "QUAD", "SHELL", "BAR", "BEAM", "TRUSS", "SPHERE", "CIRCLE",
                                                     "EDGE", "POINT", "NSIDED"};
        for (std::string_view l : lower) b.lower = b.lower || name.rfind(l, 0) == 0;
    }
    return b;
}

/// netCDF reads a classic file's missing tail as zeros, without an error: a cut file would
/// read. So the header's own layout (variable offsets, record count; netCDF's classic format
/// specification) gives the size the file must have, checked before the library reads it.
void check_classic_netcdf_size(const std::string& path) {
    const MappedFile map(path);
    if (map.size() < 4 || std::memcmp(map.data(), "CDF", 3) != 0) return;  // netCDF-4 (HDF5) checks itself
    ByteCursor c(std::span<const std::uint8_t>(map.data(), map.size()), path, Endian::big);
    c.skip(3);
    const int version = c.read<std::uint8_t>("version");
    const bool wide = version == 5;  // CDF-5: 64-bit counts
    auto count = [&](const char* what) -> std::uint64_t { return wide ? c.read<std::uint64_t>(what) : c.read<std::uint32_t>(what); };
    const std::uint64_t numrecs = count("record count");
    if (!wide && numrecs == 0xffffffffu) return;  // streaming: no count to check
    auto skip_name = [&] { c.skip((count("name length") + 3) / 4 * 4); };
    auto type_size = [&](std::uint32_t t) -> std::uint64_t {
        switch (t) {
            case 1: case 2: case 7: return 1;   // byte, char, ubyte
            case 3: case 8: return 2;           // short, ushort
            case 4: case 5: case 9: return 4;   // int, float, uint
            case 6: case 10: case 11: return 8; // double, int64, uint64
            default: c.fail("netCDF header: unknown type " + std::to_string(t));
        }
    };
    auto skip_attributes = [&] {
        c.read<std::uint32_t>("attribute tag");
        const std::uint64_t n = count("attribute count");
        for (std::uint64_t a = 0; a < n; ++a) {
            skip_name();
            const std::uint64_t size = type_size(c.read<std::uint32_t>("attribute type"));
            c.skip((count("attribute length") * size + 3) / 4 * 4);
        }
    };
    c.read<std::uint32_t>("dimension tag");
    const std::uint64_t n_dims = count("dimension count");
    std::vector<std::uint64_t> dims(n_dims);
    for (auto& d : dims) skip_name(), d = count("dimension length");
    skip_attributes();
    c.read<std::uint32_t>("variable tag");
    const std::uint64_t n_vars = count("variable count");
    struct Var { bool record; std::uint64_t bytes, vsize, begin; };
    std::vector<Var> vars;
    std::uint64_t recsize = 0;
    for (std::uint64_t v = 0; v < n_vars; ++v) {
        skip_name();
        const std::uint64_t rank = count("variable rank");
        Var var{false, 1, 0, 0};
        for (std::uint64_t k = 0; k < rank; ++k) {
            const std::uint64_t id = count("dimension id");
            if (id >= n_dims) c.fail("netCDF header: dimension id " + std::to_string(id) + " out of range");
            if (dims[id] == 0 && k == 0) var.record = true;
            else var.bytes *= dims[id];
        }
        skip_attributes();
        var.bytes *= type_size(c.read<std::uint32_t>("variable type"));
        var.vsize = count("variable size");
        var.begin = version == 1 ? c.read<std::uint32_t>("variable offset") : c.read<std::uint64_t>("variable offset");
        if (var.record) recsize += var.vsize;
        vars.push_back(var);
    }
    std::uint64_t end = c.offset();
    std::size_t n_record_vars = 0;
    for (const Var& v : vars) n_record_vars += v.record;
    if (n_record_vars == 1) recsize = 0;  // one record variable: records are not padded
    for (const Var& v : vars) {
        if (v.record && numrecs == 0) continue;
        const std::uint64_t rec = n_record_vars == 1 ? v.bytes : recsize;
        end = std::max(end, v.begin + (v.record ? (numrecs - 1) * rec : 0) + v.bytes);
    }
    if (end > map.size())
        c.fail("file ends early: its netCDF header places data up to byte " + std::to_string(end) + ", the file has " +
                   std::to_string(map.size()),
               map.size());
}

std::string shortest(double v) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, r.ptr);
}

/// The 1-based step `time` names, 0 when the file has none.
int pick_step(const ExodusFile& f, const std::string& time, const std::string& path, double* step_time) {
    const int n = static_cast<int>(f.ex.inquire_int(f.id(), EX_INQ_TIME));
    if (n < 0) f.check(n, "time steps");
    std::vector<double> times(static_cast<std::size_t>(n));
    if (n > 0) f.check(f.ex.get_all_times(f.id(), times.data()), "time values");
    if (time.empty() || time == "latest") {
        if (n > 0) *step_time = times.back();
        return n;
    }
    double want = 0;
    const auto r = std::from_chars(time.data(), time.data() + time.size(), want);
    if (r.ec != std::errc() || r.ptr != time.data() + time.size())
        throw Error("--time " + time + ": 'latest' or a time value expected");
    for (int s = 0; s < n; ++s)
        if (std::abs(times[s] - want) <= 1e-6 * std::max(1.0, std::abs(want))) {
            *step_time = times[s];
            return s + 1;
        }
    std::string list;
    for (double t : times) list += (list.empty() ? "" : ", ") + shortest(t);
    throw Error("--time " + time + ": no time step has that time; the file has " +
                    (n ? std::to_string(n) + " steps at " + list : std::string("no time steps")),
                path);
}

std::vector<std::string> variable_names(const ExodusFile& f, ex_entity_type type, int n, const char* what) {
    std::vector<std::array<char, 257>> buf(static_cast<std::size_t>(n));
    std::vector<char*> ptrs;
    for (auto& b : buf) {
        b.fill('\0');
        ptrs.push_back(b.data());
    }
    if (n > 0) f.check(f.ex.get_variable_names(f.id(), type, n, ptrs.data()), what);
    std::vector<std::string> names;
    for (auto& b : buf) names.emplace_back(b.data());
    return names;
}

}  // namespace

std::vector<MeshData> read_exodus_meshes(const std::string& path, const std::string& time) {
    if (!std::filesystem::is_regular_file(path)) throw Error("cannot open: no such file", path);
    check_classic_netcdf_size(path);
    ExodusFile f(path);
    char title[MAX_LINE_LENGTH + 1] = {};
    int n_dim = 0, n_nodes = 0, n_elem = 0, n_blocks = 0, n_node_sets = 0, n_side_sets = 0;
    f.check(f.ex.get_init(f.id(), title, &n_dim, &n_nodes, &n_elem, &n_blocks, &n_node_sets, &n_side_sets), "the header");
    if (n_dim != 3) f.fail("the header", std::to_string(n_dim) + "-D coordinates; polyvol reads 3-D volumes");
    if (n_nodes < 0 || n_elem < 0 || n_blocks < 0) f.fail("the header", "negative counts");
    // The counts against the memory limit before anything is allocated: a netCDF-4 file of a
    // few kilobytes can declare a billion nodes (HDF5 leaves unwritten chunks out), and would
    // read as that many zeros. Per node its coordinates twice (as read, then as positions);
    // per element at least its block number and a cell.
    check_memory(saturating_add(saturating_mul(std::uint64_t(n_nodes), 48), saturating_mul(std::uint64_t(n_elem), 16)),
                 "the header: " + std::to_string(n_nodes) + " nodes and " + std::to_string(n_elem) + " elements", path);

    std::vector<double> x(static_cast<std::size_t>(n_nodes)), y(x.size()), z(x.size());
    f.check(f.ex.get_coord(f.id(), x.data(), y.data(), z.data()), "coordinates");
    std::vector<glm::dvec3> positions(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) positions[i] = {x[i], y[i], z[i]};

    std::vector<int> ids(static_cast<std::size_t>(n_blocks));
    if (n_blocks) f.check(f.ex.get_ids(f.id(), EX_ELEM_BLOCK, ids.data()), "element block ids");

    double step_time = 0;
    const int step = pick_step(f, time, path, &step_time);
    int n_elem_vars = 0, n_nod_vars = 0;
    f.check(f.ex.get_variable_param(f.id(), EX_ELEM_BLOCK, &n_elem_vars), "element variables");
    f.check(f.ex.get_variable_param(f.id(), EX_NODAL, &n_nod_vars), "nodal variables");
    const std::vector<std::string> elem_names = variable_names(f, EX_ELEM_BLOCK, n_elem_vars, "element variable names");
    const std::vector<std::string> nod_names = variable_names(f, EX_NODAL, n_nod_vars, "nodal variable names");
    std::vector<int> truth(static_cast<std::size_t>(n_blocks) * n_elem_vars, 1);
    if (n_blocks && n_elem_vars) f.check(f.ex.get_truth_table(f.id(), EX_ELEM_BLOCK, n_blocks, n_elem_vars, truth.data()), "element variable truth table");

    CellArrays cells;
    std::vector<std::int32_t> block_of_cell;
    std::vector<std::vector<double>> elem_values(static_cast<std::size_t>(n_elem_vars));
    std::size_t skipped = 0, quadratic = 0;
    std::vector<int> conn;
    std::vector<double> vals;
    std::vector<Index> values;
    for (int b = 0; b < n_blocks; ++b) {
        const std::string bw = "element block " + std::to_string(ids[b]);
        char type_name[MAX_STR_LENGTH + 1] = {};
        int n_in_block = 0, n_per = 0, n_edges = 0, n_faces = 0, n_attr = 0;
        f.check(f.ex.get_block(f.id(), EX_ELEM_BLOCK, ids[b], type_name, &n_in_block, &n_per, &n_edges, &n_faces, &n_attr), bw);
        if (n_in_block < 0 || n_per < 0) f.fail(bw, "negative counts");
        const BlockType bt = block_type(type_name, n_per);
        if (bt.lower) {
            skipped += static_cast<std::size_t>(n_in_block);
            continue;
        }
        if (!bt.volume)
            f.fail(bw, std::string("element type '") + type_name + "' with " + std::to_string(n_per) +
                           " nodes is not read by polyvol");
        const std::size_t n = static_cast<std::size_t>(n_in_block);
        // Its connectivity as read and as corners, its block numbers, its variables twice.
        check_memory(saturating_mul(n, saturating_add(saturating_mul(std::uint64_t(n_per) + 9, 4),
                                                      saturating_mul(std::uint64_t(n_elem_vars), 16))),
                     bw + ": " + std::to_string(n) + " elements of " + std::to_string(n_per) + " nodes", path);
        conn.resize(n * static_cast<std::size_t>(n_per));
        if (n) f.check(f.ex.get_conn(f.id(), EX_ELEM_BLOCK, ids[b], conn.data(), nullptr, nullptr), bw + " connectivity");
        const int nc = descriptor(bt.cell.type).n_vertices;
        values.resize(n * static_cast<std::size_t>(nc));
        std::array<Index, 8> file_corners{};
        for (std::size_t e = 0; e < n; ++e) {
            const int* p = conn.data() + e * static_cast<std::size_t>(n_per);
            for (int k = 0; k < nc; ++k) {
                if (p[k] < 1 || p[k] > n_nodes)
                    f.fail(bw, "element " + std::to_string(e + 1) + ": node " + std::to_string(p[k]) + " is out of range 1.." +
                                   std::to_string(n_nodes));
                file_corners[k] = static_cast<Index>(p[k] - 1);
            }
            detail::to_vtk_order(detail::vtk_from_exodus, bt.cell.type, file_corners.data(), values.data() + e * nc);
        }
        if (bt.cell.quadratic) quadratic += n;
        cells.type.insert(cells.type.end(), n, bt.cell.type);
        cells.vertices.append_rows(static_cast<std::size_t>(nc), values);
        block_of_cell.insert(block_of_cell.end(), n, ids[b]);
        for (int v = 0; v < n_elem_vars; ++v) {
            auto& out = elem_values[v];
            if (step == 0 || !truth[static_cast<std::size_t>(b) * n_elem_vars + v] || n == 0) {
                out.insert(out.end(), n, std::numeric_limits<double>::quiet_NaN());
                continue;
            }
            vals.resize(n);
            f.check(f.ex.get_var(f.id(), step, EX_ELEM_BLOCK, v + 1, ids[b], static_cast<std::int64_t>(n), vals.data()),
                    bw + " variable '" + elem_names[v] + "'");
            out.insert(out.end(), vals.begin(), vals.end());
        }
    }
    if (cells.size() == 0) throw Error("no volume elements (tetrahedra, hexahedra, wedges, pyramids) to read", path);

    MeshData m = detail::make_mesh_data(detail::file_stem(path), std::move(positions), std::move(cells));
    std::vector<detail::FileField> fields;
    if (step > 0) {
        for (int v = 0; v < n_nod_vars; ++v) {
            detail::FileField ff;
            ff.name = nod_names[v];
            check_memory(saturating_mul(std::uint64_t(n_nodes), 8), "nodal variable '" + ff.name + "'", path);
            ff.values.resize(static_cast<std::size_t>(n_nodes));
            f.check(f.ex.get_var(f.id(), step, EX_NODAL, v + 1, 1, n_nodes, ff.values.data()), "nodal variable '" + ff.name + "'");
            fields.push_back(std::move(ff));
        }
        for (int v = 0; v < n_elem_vars; ++v) {
            detail::FileField ff;
            ff.name = elem_names[v];
            ff.on_cells = true;
            ff.values = std::move(elem_values[v]);
            fields.push_back(std::move(ff));
        }
        m.attributes["time"] = step_time;
    } else if (n_nod_vars + n_elem_vars > 0) {
        note(path, std::to_string(n_nod_vars + n_elem_vars) + " variables but no time step; none read");
    }
    detail::attach_fields(m.vertex_properties, m.cell_properties, fields, path);
    detail::add_property_from_file(path, m.cell_properties, "exodus:block", std::move(block_of_cell));
    if (skipped) {
        m.attributes["exodus:skipped_elements"] = static_cast<double>(skipped);
        note(path, std::to_string(skipped) + " 2D and 1D elements (faces, shells, bars) skipped");
    }
    detail::note_quadratic_cells(path, quadratic);
    std::vector<MeshData> out;
    out.push_back(std::move(m));
    return out;
}

}  // namespace polyvol
