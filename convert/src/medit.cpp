// SPDX-License-Identifier: MIT
#include "polyvol/convert/medit.hpp"
#include "polyvol/convert/notes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>

#include "byte_buffer.hpp"
#include "cell_codes.hpp"
#include "fields.hpp"
#include "text_cursor.hpp"

namespace polyvol {

namespace {

using detail::FileField;
using detail::TextCursor;

// libMeshb keyword codes (libmeshb7.h, enum GmfKwdCod) and, for reading an ASCII file
// past a keyword, the numbers on each of its lines.
struct Keyword {
    const char* name;
    int code;
    int per_line;  ///< numbers per line; -1: handled specially
};
constexpr Keyword keywords[] = {
    {"Dimension", 3, -1},        {"Vertices", 4, -1},          {"Edges", 5, 3},
    {"Triangles", 6, 4},         {"Quadrilaterals", 7, 5},     {"Tetrahedra", 8, -1},
    {"Prisms", 9, -1},           {"Hexahedra", 10, -1},        {"Corners", 13, 1},
    {"Ridges", 14, 1},           {"RequiredVertices", 15, 1},  {"RequiredEdges", 16, 1},
    {"RequiredTriangles", 17, 1}, {"RequiredQuadrilaterals", 18, 1}, {"TangentAtEdgeVertices", 19, 3},
    {"NormalAtVertices", 20, 2}, {"NormalAtTriangleVertices", 21, 3}, {"NormalAtQuadrilateralVertices", 22, 3},
    {"TrianglesP2", 24, 7},      {"EdgesP2", 25, 4},           {"SolAtPyramids", 26, -1},
    {"QuadrilateralsQ2", 27, 10}, {"TetrahedraP2", 30, -1},    {"HexahedraQ2", 33, -1},
    {"Pyramids", 49, -1},        {"End", 54, -1},              {"Tangents", 59, 3},
    {"Normals", 60, 3},          {"TangentAtVertices", 61, 2}, {"SolAtVertices", 62, -1},
    {"SolAtTetrahedra", 66, -1}, {"SolAtPrisms", 67, -1},      {"SolAtHexahedra", 68, -1},
};
constexpr int kw_dimension = 3, kw_vertices = 4, kw_end = 54, kw_sol_vertices = 62;
/// libMeshb's ReferenceStrings (format "iic"): a keyword, an index and a string, which
/// libMeshb's own solution example reads as the name of field `index` (from 1) of keyword
/// SolAt...: how a .solb names its fields. Its string takes FilStrSiz (64) words: 256 bytes,
/// zero-padded.
constexpr int kw_reference_strings = 199;
constexpr std::size_t reference_string_bytes = 256;

const Keyword* keyword_by_name(std::string_view n) {
    for (const Keyword& k : keywords)
        if (detail::iequals(k.name, n)) return &k;
    return nullptr;
}

/// Volume keyword -> cell type and nodes per element (0: not a volume keyword).
struct VolumeKind {
    int code;
    CellType type;
    int nodes;
    int sol_code;  ///< the SolAt keyword for these cells
};
constexpr VolumeKind volume_kinds[] = {
    {8, CellType::tetrahedron, 4, 66}, {9, CellType::wedge, 6, 67},       {10, CellType::hexahedron, 8, 68},
    {49, CellType::pyramid, 5, 26},    {30, CellType::tetrahedron, 10, 0}, {33, CellType::hexahedron, 27, 0},
};
const VolumeKind* volume_kind(int code) {
    for (const VolumeKind& v : volume_kinds)
        if (v.code == code) return &v;
    return nullptr;
}

int sol_type_size(int t) { return t == 1 ? 1 : t == 2 ? 3 : t == 3 ? 6 : t == 4 ? 9 : 0; }
/// The solution type of n components in 3D: scalar, vector, symmetric or full tensor.
int sol_type_of(int n) { return n == 1 ? 1 : n == 3 ? 2 : n == 6 ? 3 : n == 9 ? 4 : 0; }
constexpr int medit_components[] = {1, 3, 6, 9};

/// ASCII or binary numbers behind one interface.
class Source {
public:
    Source(const std::vector<std::uint8_t>& bytes, const std::string& file)
        : tc_(bytes, file, '#'), bc_(bytes, file), file_(file) {
        if (bytes.size() >= 8) {
            std::int32_t one = 0;
            std::memcpy(&one, bytes.data(), 4);
            if (one == 1 || byteswap_value(one) == 1) {
                binary_ = true;
                if (one != 1) bc_.set_endian(native_endian == Endian::little ? Endian::big : Endian::little);
                bc_.read<std::int32_t>();
                version_ = bc_.read<std::int32_t>("a version");
                if (version_ < 1 || version_ > 4) bc_.fail("unknown .meshb version " + std::to_string(version_), 4);
            }
        }
    }
    bool binary() const { return binary_; }
    const std::string& file() const { return file_; }

    /// The next keyword's code (0 for an ASCII word no table has), or kw_end at the end.
    int keyword() {
        if (binary_) {
            if (next_ != 0) bc_.seek(next_);
            if (bc_.remaining() == 0) return kw_end;
            at_ = bc_.offset();
            const int code = bc_.read<std::int32_t>("a keyword");
            next_ = version_ >= 3 ? static_cast<std::size_t>(bc_.read<std::int64_t>("a keyword position"))
                                  : static_cast<std::size_t>(static_cast<std::uint32_t>(bc_.read<std::int32_t>("a keyword position")));
            if (code == kw_end) return kw_end;
            if (next_ != 0 && (next_ <= at_ || next_ > bc_.size())) bc_.fail("keyword " + std::to_string(code) + " points past the file", at_);
            return code;
        }
        if (tc_.at_end()) return kw_end;
        word_ = tc_.token();
        if (detail::iequals(word_, "MeshVersionFormatted")) {
            tc_.number<int>("a version");
            return keyword();
        }
        const Keyword* k = keyword_by_name(word_);
        if (!k) tc_.fail_at_token("unknown Medit keyword '" + std::string(word_.substr(0, 40)) + "'");
        return k->code;
    }
    /// Reads past the current keyword's data (binary: by its position; ASCII: by the table).
    void skip(int code) {
        if (binary_) {
            if (next_ == 0) next_ = bc_.size();
            return;
        }
        const Keyword* k = nullptr;
        for (const Keyword& kw : keywords)
            if (kw.code == code) k = &kw;
        const std::size_t n = count("a line count");
        for (std::size_t i = 0; i < n * std::size_t(k->per_line); ++i) tc_.token("a value");
    }
    std::size_t count(const char* what) {
        const std::int64_t n = binary_ ? (version_ >= 4 ? bc_.read<std::int64_t>(what) : bc_.read<std::int32_t>(what))
                                       : tc_.number<std::int64_t>(what);
        if (n < 0 || std::uint64_t(n) > bc_.size()) fail(std::string(what) + " " + std::to_string(n) + " is impossible");
        return static_cast<std::size_t>(n);
    }
    std::int64_t integer(const char* what) {
        if (!binary_) return tc_.number<std::int64_t>(what);
        return version_ >= 4 ? bc_.read<std::int64_t>(what) : bc_.read<std::int32_t>(what);
    }
    /// Counts and types of solution headers are int32 in every version.
    std::int32_t small_integer(const char* what) {
        return binary_ ? bc_.read<std::int32_t>(what) : tc_.number<std::int32_t>(what);
    }
    double real(const char* what) {
        if (!binary_) return tc_.number<double>(what);
        return version_ == 1 ? double(bc_.read<float>(what)) : bc_.read<double>(what);
    }
    /// A binary ReferenceStrings string: its fixed 256 bytes, up to the first zero.
    std::string fixed_string(const char* what) {
        std::string out(reference_string_bytes, '\0');
        bc_.read_array<char>(reference_string_bytes, out.data(), what);
        out.resize(std::min(out.find('\0'), out.size()));
        return out;
    }
    [[noreturn]] void fail(const std::string& what) {
        if (binary_) bc_.fail(what);
        tc_.fail_at_token(what);
    }
    int version() const { return version_; }

private:
    TextCursor tc_;
    ByteCursor bc_;
    std::string file_;
    bool binary_ = false;
    int version_ = 0;
    std::size_t at_ = 0, next_ = 0;
    std::string_view word_;
};

struct KindRange {
    int code;
    std::size_t begin, end;  ///< the grid cells this keyword's lines became
};

/// SolAt* sections of a solution file into fields.
void read_solutions(const std::string& path, std::size_t n_vertices, std::size_t n_cells,
                    const std::vector<KindRange>& ranges, std::vector<FileField>& out) {
    const auto bytes = read_file_bytes(path);
    Source s(bytes, path);
    // Names from the polyvol comments of an ASCII .sol, in the order the columns come.
    auto comment_names = [&](std::string_view tag) {
        std::vector<std::pair<std::string, char>> names;
        if (s.binary()) return names;
        const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
        const std::size_t at = text.find(tag);
        if (at == std::string_view::npos) return names;
        std::string_view line = text.substr(at + tag.size());
        line = line.substr(0, line.find('\n'));
        std::size_t p = 0;
        while (p < line.size()) {
            while (p < line.size() && (line[p] == ' ' || line[p] == '\r')) ++p;
            std::size_t e = p;
            while (e < line.size() && line[e] != ' ' && line[e] != '\r') ++e;
            if (e > p + 3 && line[e - 3] == '(' && line[e - 1] == ')') {
                std::string n(line.substr(p, e - p - 3));
                std::replace(n.begin(), n.end(), '\x1f', ' ');
                names.emplace_back(n, line[e - 2]);
            }
            p = e;
        }
        return names;
    };
    const auto vertex_names = comment_names("# polyvol fields:");
    const auto cell_names = comment_names("# polyvol cell fields:");
    std::map<std::pair<int, std::size_t>, std::string> reference_names;  // (SolAt keyword, field from 1) -> name
    std::size_t vertex_sols = 0;
    for (int code = s.keyword(); code != kw_end; code = s.keyword()) {
        if (code == kw_dimension) {
            if (s.small_integer("a dimension") != 3) s.fail("a volume solution has dimension 3");
            continue;
        }
        if (code == kw_reference_strings && s.binary()) {
            const std::size_t n = s.count("a string count");
            for (std::size_t i = 0; i < n; ++i) {
                const auto kwd = static_cast<int>(s.integer("a keyword"));
                const auto index = s.integer("an index");
                std::string name = s.fixed_string("a reference string");
                if (index >= 1) reference_names[{kwd, static_cast<std::size_t>(index)}] = std::move(name);
            }
            continue;
        }
        const bool at_vertices = code == kw_sol_vertices;
        const KindRange* range = nullptr;
        for (const KindRange& r : ranges)
            if (volume_kind(r.code) && volume_kind(r.code)->sol_code == code) range = &r;
        if (!at_vertices && !range && code != 66 && code != 67 && code != 68 && code != 26) {
            s.skip(code);
            continue;
        }
        const std::size_t n = s.count("a solution count");
        const std::size_t expect = at_vertices ? n_vertices : range ? range->end - range->begin : 0;
        if (n != expect) s.fail("solution count " + std::to_string(n) + " does not match the " + std::to_string(expect) + (at_vertices ? " vertices" : " cells"));
        const int n_types = s.small_integer("a solution type count");
        if (n_types < 1 || n_types > 64) s.fail("solution type count " + std::to_string(n_types));
        std::vector<int> types(static_cast<std::size_t>(n_types));
        std::size_t width = 0;
        for (int& t : types) {
            t = s.small_integer("a solution type");
            if (!sol_type_size(t)) s.fail("unknown solution type " + std::to_string(t));
            width += std::size_t(sol_type_size(t));
        }
        std::vector<double> v(n * width);
        for (double& x : v) x = s.real("a solution value");
        std::size_t col = 0;
        for (std::size_t j = 0; j < types.size(); ++j) {
            FileField f;
            f.on_cells = !at_vertices;
            f.n_components = sol_type_size(types[j]);
            // Every cell kind's section lists the same fields: the j-th of each is one field.
            const auto& names = at_vertices ? vertex_names : cell_names;
            const std::size_t slot = at_vertices ? vertex_sols++ : j;
            if (const auto it = reference_names.find({code, j + 1}); it != reference_names.end() && !it->second.empty()) {
                f.name = it->second;
            } else if (slot < names.size()) {
                f.name = names[slot].first;
                f.integer = names[slot].second == 'i';
            } else {
                f.name = (at_vertices ? "sol_" : "cell_sol_") + std::to_string(slot);
            }
            const std::size_t nc = std::size_t(f.n_components);
            const std::size_t total = at_vertices ? n_vertices : n_cells;
            f.values.assign(total * nc, std::numeric_limits<double>::quiet_NaN());
            const std::size_t base = at_vertices ? 0 : range->begin;
            for (std::size_t i = 0; i < n; ++i)
                for (std::size_t k = 0; k < nc; ++k) f.values[(base + i) * nc + k] = v[i * width + col + k];
            col += nc;
            auto same = std::find_if(out.begin(), out.end(), [&](const FileField& g) {
                return g.on_cells && f.on_cells && g.name == f.name && g.n_components == f.n_components;
            });
            if (same != out.end()) {
                for (std::size_t i = 0; i < n * nc; ++i) same->values[base * nc + i] = f.values[base * nc + i];
            } else {
                out.push_back(std::move(f));
            }
        }
    }
}

std::string sibling(const std::string& path, const char* ext) {
    return std::filesystem::path(path).replace_extension(ext).string();
}

}  // namespace

MeshData read_medit_data(const std::string& mesh_path, const std::string& sol_path) {
    const auto bytes = read_file_bytes(mesh_path);
    Source s(bytes, mesh_path);
    std::vector<glm::dvec3> positions;
    std::vector<std::int32_t> vertex_ref, cell_ref;
    CellArrays cells;
    std::vector<KindRange> ranges;
    std::size_t quadratic = 0;
    bool have_vertices = false;
    std::vector<std::int64_t> nodes;
    for (int code = s.keyword(); code != kw_end; code = s.keyword()) {
        if (code == kw_dimension) {
            const auto d = s.small_integer("a dimension");
            if (d != 3) s.fail("a volume mesh has dimension 3, not " + std::to_string(d));
        } else if (code == kw_vertices) {
            if (have_vertices) s.fail("a second Vertices section");
            have_vertices = true;
            const std::size_t n = s.count("a vertex count");
            if (n >= invalid_index) s.fail("too many vertices");
            positions.resize(n);
            vertex_ref.resize(n);
            for (std::size_t i = 0; i < n; ++i) {
                for (int k = 0; k < 3; ++k) positions[i][k] = s.real("a coordinate");
                if (!std::isfinite(positions[i].x) || !std::isfinite(positions[i].y) || !std::isfinite(positions[i].z))
                    s.fail("vertex " + std::to_string(i + 1) + " has a non-finite coordinate");
                vertex_ref[i] = static_cast<std::int32_t>(s.integer("a reference"));
            }
        } else if (const VolumeKind* vk = volume_kind(code)) {
            if (!have_vertices) s.fail("elements before Vertices");
            const std::size_t n = s.count("an element count");
            const std::size_t begin = cells.size();
            const int nv = descriptor(vk->type).n_vertices;
            nodes.resize(std::size_t(vk->nodes));
            Index vtk[8], corners[8];
            for (std::size_t e = 0; e < n; ++e) {
                for (auto& x : nodes) x = s.integer("a vertex number");
                for (int k = 0; k < nv; ++k) {
                    if (nodes[k] < 1 || std::uint64_t(nodes[k]) > positions.size())
                        s.fail("element " + std::to_string(e + 1) + " uses vertex " + std::to_string(nodes[k]) + " of only " +
                               std::to_string(positions.size()) + " (numbered from 1)");
                    corners[k] = static_cast<Index>(nodes[k] - 1);
                }
                // Medit's local orders are VTK's (the table is the identity). Confirmed for
                // hexahedra by the published hexahexa_2x2x2.mesh (J. Burkardt after P. Frey's
                // MEDIT report; github.com/sandialabs/sibl geo/data/mesh/), for tetrahedra and
                // prisms by Mmg's face tables MMG5_idir / MMG5_idir_pr (github.com/MmgTools/mmg
                // src/mmg3d/mmg3d.h, outward for MMG5_orvol > 0), for tetrahedra and hexahedra
                // by Gmsh's GModel::readMESH copying them unchanged (Geo/GModelIO_MESH.cpp).
                // Pyramids: assumed, no published source found (tests/test_format_medit.cpp).
                detail::to_vtk_order(detail::vtk_from_medit, vk->type, corners, vtk);
                cells.add(vk->type, std::span<const Index>(vtk, std::size_t(nv)));
                cell_ref.push_back(static_cast<std::int32_t>(s.integer("a reference")));
            }
            if (vk->nodes != nv) quadratic += n;
            ranges.push_back({code, begin, cells.size()});
        } else {
            s.skip(code);
        }
    }
    if (!have_vertices) throw Error("no Vertices in the mesh", mesh_path);
    detail::note_quadratic_cells(mesh_path, quadratic);
    const std::size_t n_vertices = positions.size(), n_cells = cells.size();
    MeshData g = detail::make_mesh_data(detail::file_stem(mesh_path), std::move(positions), std::move(cells));
    detail::add_property_from_file(mesh_path, g.vertex_properties, "medit:ref", std::move(vertex_ref));
    detail::add_property_from_file(mesh_path, g.cell_properties, "medit:ref", std::move(cell_ref));
    std::string sol = sol_path;
    if (sol.empty()) {
        // The solution file of the same kind first (a .mesh beside its .sol, .meshb its .solb).
        const bool b = s.binary();
        for (const char* ext : {b ? ".solb" : ".sol", b ? ".sol" : ".solb"})
            if (std::filesystem::exists(sibling(mesh_path, ext))) {
                sol = sibling(mesh_path, ext);
                break;
            }
    }
    if (!sol.empty()) {
        std::vector<FileField> fields;
        read_solutions(sol, n_vertices, n_cells, ranges, fields);
        detail::attach_fields(g.vertex_properties, g.cell_properties, fields, sol);
    }
    return g;
}

Grid read_medit(const std::string& mesh_path, const std::string& sol_path) {
    return to_grid(read_medit_data(mesh_path, sol_path), mesh_path);
}

// ---- writing

namespace {

class MeditWriter {
public:
    explicit MeditWriter(bool binary) : binary_(binary) {
        if (binary_) b_.value<std::int32_t>(1), b_.value<std::int32_t>(2);  // version 2: int32, float64
        else b_.text("MeshVersionFormatted 2\n\nDimension 3\n");
        if (binary_) {
            begin(kw_dimension);
            b_.value<std::int32_t>(3);
        }
    }
    detail::ByteBuffer& buffer() { return b_; }
    /// Starts a keyword; a binary file's "next keyword" position is patched at the next one.
    void begin(int code, std::string_view name = {}) {
        patch();
        if (binary_) {
            b_.value<std::int32_t>(code);
            pos_ = b_.size();
            b_.value<std::int32_t>(0);
        } else {
            b_.text("\n");
            b_.text(name);
            b_.text("\n");
        }
    }
    void count(std::size_t n) {
        if (binary_) b_.value(static_cast<std::int32_t>(n));
        else b_.number(n), b_.byte('\n');
    }
    void integer(std::int64_t v) {
        if (binary_) b_.value(static_cast<std::int32_t>(v));
        else b_.number(v), b_.byte(' ');
    }
    void real(double v) {
        if (binary_) b_.value(v);
        else b_.number(v), b_.byte(' ');
    }
    void end_line() {
        if (!binary_) b_.bytes().back() = '\n';
    }
    void end() {
        if (binary_) {
            patch();
            b_.value<std::int32_t>(kw_end);
            b_.value<std::int32_t>(0);
        } else {
            b_.text("\nEnd\n");
        }
    }

private:
    void patch() {
        if (!binary_ || pos_ == 0) return;
        const auto at = static_cast<std::int32_t>(b_.size());
        std::memcpy(b_.bytes().data() + pos_, &at, 4);
        pos_ = 0;
    }
    bool binary_;
    detail::ByteBuffer b_;
    std::size_t pos_ = 0;
};

const char* keyword_name(int code) {
    for (const Keyword& k : keywords)
        if (k.code == code) return k.name;
    return "";
}

}  // namespace

void write_medit(const MeshView& g, const std::string& path, const WriteOptions& options) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    const bool binary = ext == ".meshb" || (ext != ".mesh" && options.encoding != Encoding::ascii);
    const CellArrays& cells = g.cells;
    for (CellType t : cells.type)
        if (t == CellType::polyhedron) throw Error("Medit files have no polyhedra; grid '" + g.name + "' has some", path);
    const auto fields = detail::out_fields(g, options.fields, path, medit_components);
    const auto* vref = g.vertex_properties.find<std::int32_t>("medit:ref");
    const auto* cref = g.cell_properties.find<std::int32_t>("medit:ref");

    MeditWriter w(binary);
    w.begin(kw_vertices, "Vertices");
    w.count(g.positions.size());
    for (std::size_t i = 0; i < g.positions.size(); ++i) {
        for (int k = 0; k < 3; ++k) w.real(g.positions[i][k]);
        w.integer(vref ? (*vref)[i] : 0);
        w.end_line();
    }
    // Types in the order they first appear; each type's cells in grid order.
    std::vector<CellType> order;
    for (CellType t : cells.type)
        if (std::find(order.begin(), order.end(), t) == order.end()) order.push_back(t);
    std::vector<std::vector<Index>> by_type(order.size());
    for (std::size_t c = 0; c < cells.size(); ++c)
        by_type[std::size_t(std::find(order.begin(), order.end(), cells.type[c]) - order.begin())].push_back(static_cast<Index>(c));
    auto code_of = [](CellType t) {
        for (const VolumeKind& v : volume_kinds)
            if (v.type == t && v.nodes == descriptor(t).n_vertices) return v;
        return volume_kinds[0];
    };
    for (std::size_t k = 0; k < order.size(); ++k) {
        const VolumeKind vk = code_of(order[k]);
        w.begin(vk.code, keyword_name(vk.code));
        w.count(by_type[k].size());
        for (Index c : by_type[k]) {
            Index out[8];
            detail::from_vtk_order(detail::vtk_from_medit, order[k], cells.vertices[c].data(), out);
            for (int v = 0; v < vk.nodes; ++v) w.integer(std::int64_t(out[v]) + 1);
            w.integer(cref ? (*cref)[c] : 0);
            w.end_line();
        }
    }
    w.end();

    // The solution file: vertex fields in SolAtVertices, cell fields per cell kind.
    std::vector<const detail::OutField*> vf, cf;
    for (const auto& f : fields) {
        if (f.name == "medit:ref") continue;
        (f.on_cells ? cf : vf).push_back(&f);
    }
    const std::string sol_path = sibling(path, binary ? ".solb" : ".sol");
    std::optional<MeditWriter> s;
    if (!vf.empty() || !cf.empty()) {
        s.emplace(binary);
        if (!binary) {
            std::string names = "# polyvol fields:";
            for (const auto* f : vf) {
                std::string n = f->name;
                std::replace(n.begin(), n.end(), ' ', '\x1f');
                names += " " + n + (f->vectors ? "(v)" : f->integers || f->integer_tuples ? "(i)" : "(d)");
            }
            std::string cell_names = "# polyvol cell fields:";
            for (const auto* f : cf) {
                std::string n = f->name;
                std::replace(n.begin(), n.end(), ' ', '\x1f');
                cell_names += " " + n + (f->vectors ? "(v)" : f->integers || f->integer_tuples ? "(i)" : "(d)");
            }
            s->buffer().text(names + "\n" + cell_names + "\n");
        } else {
            // The names, as ReferenceStrings lines (SolAt keyword, field from 1, name).
            std::vector<std::pair<int, const std::vector<const detail::OutField*>*>> sections;
            if (!vf.empty()) sections.emplace_back(kw_sol_vertices, &vf);
            if (!cf.empty())
                for (CellType t : order) sections.emplace_back(code_of(t).sol_code, &cf);
            std::size_t lines = 0;
            std::string long_names;
            for (const auto& [code, fs] : sections) lines += fs->size();
            s->begin(kw_reference_strings);
            s->count(lines);
            for (const auto& [code, fs] : sections)
                for (std::size_t j = 0; j < fs->size(); ++j) {
                    s->integer(code);
                    s->integer(static_cast<std::int64_t>(j + 1));
                    std::string name = (*fs)[j]->name;
                    if (name.size() >= reference_string_bytes) {
                        if (long_names.find(name) == std::string::npos) long_names += (long_names.empty() ? "" : ", ") + name;
                        name.resize(reference_string_bytes - 1);
                    }
                    name.resize(reference_string_bytes, '\0');
                    s->buffer().raw(name.data(), name.size());
                }
            if (!long_names.empty())
                note(sol_path, "field names cut to " + std::to_string(reference_string_bytes - 1) +
                                   " bytes (a .solb name's room): " + long_names);
            // Medit solutions are reals, and a .solb has no comment to carry the type that
            // the text .sol keeps (its "(i)" marks): the labels come back as reals.
            std::string integers;
            for (const auto* fs : {&vf, &cf})
                for (const auto* f : *fs)
                    if (f->integers || f->integer_tuples) integers += (integers.empty() ? "" : ", ") + f->name;
            if (!integers.empty())
                note(sol_path, "integer arrays written as reals (a .solb solution holds reals; the text .sol keeps the "
                               "type): " + integers);
        }
        auto section = [&](int code, const std::vector<const detail::OutField*>& fs, const std::vector<Index>* ids, std::size_t n) {
            s->begin(code, keyword_name(code));
            s->count(n);
            if (binary) s->buffer().value(static_cast<std::int32_t>(fs.size()));
            else s->buffer().number(fs.size()), s->buffer().byte(' ');
            for (const auto* f : fs) {
                if (binary) s->buffer().value<std::int32_t>(sol_type_of(f->n_components));
                else s->buffer().number(sol_type_of(f->n_components)), s->buffer().byte(' ');
            }
            s->end_line();
            for (std::size_t i = 0; i < n; ++i) {
                const std::size_t e = ids ? (*ids)[i] : i;
                for (const auto* f : fs)
                    for (int k = 0; k < f->n_components; ++k) s->real(f->component(e, k));
                s->end_line();
            }
        };
        if (!vf.empty()) section(kw_sol_vertices, vf, nullptr, g.positions.size());
        if (!cf.empty())
            for (std::size_t k = 0; k < order.size(); ++k) section(code_of(order[k]).sol_code, cf, &by_type[k], by_type[k].size());
        s->end();
    }
    w.buffer().write_to(path);
    if (s) s->buffer().write_to(sol_path);
}

}  // namespace polyvol
