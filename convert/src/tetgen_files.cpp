// SPDX-License-Identifier: MIT
#include "polyvol/convert/tetgen_files.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>

#include "byte_buffer.hpp"
#include "fields.hpp"
#include "text_cursor.hpp"

namespace polyvol {

namespace {

using detail::FileField;
using detail::TextCursor;

constexpr std::string_view names_comment = "# polyvol attributes:";

/// Attribute columns grouped into named fields, from the polyvol comment if the file has one.
struct Column {
    std::string name;
    char kind = 'd';  ///< d double, v vector (3 columns), i int32
};

std::vector<Column> attribute_names(const std::vector<std::uint8_t>& bytes, std::size_t n_attr, const char* fallback) {
    const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    std::vector<Column> cols;
    const std::size_t at = text.find(names_comment);
    if (at != std::string_view::npos) {
        std::string_view line = text.substr(at + names_comment.size());
        line = line.substr(0, line.find('\n'));
        std::size_t width = 0;
        std::size_t p = 0;
        while (p < line.size()) {
            while (p < line.size() && (line[p] == ' ' || line[p] == '\t' || line[p] == '\r')) ++p;
            if (p >= line.size()) break;
            std::size_t e = p;
            while (e < line.size() && line[e] != ' ' && line[e] != '\t' && line[e] != '\r') ++e;
            const std::string_view tok = line.substr(p, e - p);
            Column c;
            const std::size_t open = tok.rfind('(');
            if (open != std::string_view::npos && tok.size() == open + 3 && tok.back() == ')') {
                c.name = std::string(tok.substr(0, open));
                c.kind = tok[open + 1];
            } else {
                c.name = std::string(tok);
            }
            for (char& ch : c.name)
                if (ch == '\x1f') ch = ' ';
            width += c.kind == 'v' ? 3 : 1;
            cols.push_back(c);
            p = e;
        }
        if (width == n_attr) return cols;  // otherwise the comment does not describe this file
        cols.clear();
    }
    for (std::size_t k = 0; k < n_attr; ++k) cols.push_back({std::string(fallback) + std::to_string(k), 'd'});
    return cols;
}

/// Rows of attribute values (n x width) into fields, by the columns.
void columns_to_fields(const std::vector<Column>& cols, const std::vector<double>& values, std::size_t n, bool on_cells,
                       std::vector<FileField>& out) {
    const std::size_t width = n == 0 ? 0 : values.size() / n;
    std::size_t col = 0;
    for (const Column& c : cols) {
        FileField f;
        f.name = c.name;
        f.on_cells = on_cells;
        f.n_components = c.kind == 'v' ? 3 : 1;
        f.integer = c.kind == 'i';
        f.values.resize(n * std::size_t(f.n_components));
        for (std::size_t i = 0; i < n; ++i)
            for (int k = 0; k < f.n_components; ++k) f.values[i * std::size_t(f.n_components) + std::size_t(k)] = values[i * width + col + std::size_t(k)];
        col += std::size_t(f.n_components);
        out.push_back(std::move(f));
    }
}

std::string with_extension(const std::string& path, const char* ext) {
    return (std::filesystem::path(path).replace_extension(ext)).string();
}

}  // namespace

Grid read_tetgen(const std::string& path) {
    const std::string node_path = with_extension(path, ".node");
    const std::string ele_path = with_extension(path, ".ele");
    const std::string face_path = with_extension(path, ".face");
    std::vector<FileField> fields;

    // .node: <n> <dim> <attributes> <markers>, then <i> <x> <y> <z> [attributes] [marker]
    const auto node_bytes = read_file_bytes(node_path);
    TextCursor tc(node_bytes, node_path, '#');
    const std::size_t n = tc.number<std::size_t>("a point count");
    if (n > node_bytes.size()) tc.fail_at_token("point count " + std::to_string(n) + " exceeds the file's size");
    if (n >= invalid_index) tc.fail_at_token("too many points");
    const int dim = tc.number<int>("a dimension");
    if (dim != 3) tc.fail_at_token("a .node file for a volume mesh has dimension 3, not " + std::to_string(dim));
    const std::size_t n_attr = tc.number<std::size_t>("an attribute count");
    if (n_attr > 1000) tc.fail_at_token("attribute count " + std::to_string(n_attr));
    const int has_marker = tc.number<int>("a boundary marker flag");
    std::vector<glm::dvec3> positions(n);
    std::vector<double> attr(n * n_attr);
    std::vector<std::int32_t> marker(has_marker ? n : 0);
    long long first = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const long long id = tc.number<long long>("a point number");
        if (i == 0) {
            if (id != 0 && id != 1) tc.fail_at_token("the first point is numbered " + std::to_string(id) + "; 0 or 1 expected");
            first = id;
        } else if (id != first + static_cast<long long>(i)) {
            tc.fail_at_token("point number " + std::to_string(id) + " out of sequence (" + std::to_string(first + static_cast<long long>(i)) + " expected)");
        }
        for (int k = 0; k < 3; ++k) {
            positions[i][k] = tc.number<double>("a coordinate");
            if (!std::isfinite(positions[i][k])) tc.fail_at_token("point " + std::to_string(id) + " has a non-finite coordinate");
        }
        for (std::size_t k = 0; k < n_attr; ++k) attr[i * n_attr + k] = tc.number<double>("an attribute");
        if (has_marker) marker[i] = tc.number<std::int32_t>("a boundary marker");
    }
    if (!tc.at_end()) tc.fail("more than the " + std::to_string(n) + " points announced");
    columns_to_fields(attribute_names(node_bytes, n_attr, "attribute_"), attr, n, false, fields);

    // .ele: <n> <nodes per tetrahedron> <attributes>, then <i> <nodes...> [attributes].
    // The first four nodes are the corners in VTK's order, (1-0)x(2-0).(3-0) > 0: TetGen's
    // own output says so; convert/tetgen_helper copies tetgenio::tetrahedronlist unchanged
    // and tests/test_tetgen.cpp asserts every tetrahedron TetGen makes has positive volume.
    if (!std::filesystem::exists(ele_path)) throw Error("no " + ele_path + " beside the .node file: no tetrahedra", node_path);
    const auto ele_bytes = read_file_bytes(ele_path);
    TextCursor te(ele_bytes, ele_path, '#');
    const std::size_t ne = te.number<std::size_t>("a tetrahedron count");
    if (ne > ele_bytes.size()) te.fail_at_token("tetrahedron count " + std::to_string(ne) + " exceeds the file's size");
    const int per = te.number<int>("nodes per tetrahedron");
    if (per != 4 && per != 10) te.fail_at_token("a tetrahedron has 4 or 10 nodes, not " + std::to_string(per));
    const std::size_t e_attr = te.number<std::size_t>("an attribute count");
    if (e_attr > 1000) te.fail_at_token("attribute count " + std::to_string(e_attr));
    std::vector<Index> tets(ne * 4);
    std::vector<double> eattr(ne * e_attr);
    for (std::size_t e = 0; e < ne; ++e) {
        te.number<long long>("a tetrahedron number");
        for (int k = 0; k < per; ++k) {
            const long long v = te.number<long long>("a node number") - first;
            if (v < 0 || static_cast<unsigned long long>(v) >= n)
                te.fail_at_token("tetrahedron " + std::to_string(e + std::size_t(first)) + " uses node " +
                                 std::to_string(v + first) + " of " + std::to_string(n) + " numbered from " + std::to_string(first));
            if (k < 4) tets[e * 4 + std::size_t(k)] = static_cast<Index>(v);
        }
        for (std::size_t k = 0; k < e_attr; ++k) eattr[e * e_attr + k] = te.number<double>("an attribute");
    }
    if (!te.at_end()) te.fail("more than the " + std::to_string(ne) + " tetrahedra announced");
    if (per == 10) detail::note_quadratic_cells(ele_path, ne);
    columns_to_fields(attribute_names(ele_bytes, e_attr, "region_"), eattr, ne, true, fields);

    CellArrays cells;
    cells.type.assign(ne, CellType::tetrahedron);
    cells.vertices = RaggedArray::uniform(4, std::move(tets));
    Grid g = detail::make_grid_from_file(ele_path, detail::file_stem(node_path), std::move(positions), std::move(cells));
    detail::attach_fields(g, fields, node_path);
    if (has_marker) detail::add_property_from_file(node_path, g.vertex_properties, "tetgen:marker", std::move(marker));

    // .face: <n> <markers>, then <i> <a> <b> <c> [marker]: markers onto the grid's faces.
    if (std::filesystem::exists(face_path)) {
        const auto face_bytes = read_file_bytes(face_path);
        TextCursor tf(face_bytes, face_path, '#');
        const std::size_t nf = tf.number<std::size_t>("a face count");
        if (nf > face_bytes.size()) tf.fail_at_token("face count exceeds the file's size");
        const int face_marker = tf.number<int>("a boundary marker flag");
        std::vector<std::pair<std::array<Index, 3>, Index>> keys;
        const Topology& t = g.topology;
        for (Index f = 0; f < t.n_faces(); ++f) {
            const auto fv = t.face_vertices(FaceHandle(f));
            if (fv.size() != 3) continue;
            std::array<Index, 3> k{fv[0], fv[1], fv[2]};
            std::sort(k.begin(), k.end());
            keys.push_back({k, f});
        }
        std::sort(keys.begin(), keys.end());
        std::vector<std::int32_t> markers(t.n_faces(), 0);
        for (std::size_t i = 0; i < nf; ++i) {
            tf.number<long long>("a face number");
            std::array<Index, 3> k{};
            for (auto& v : k) {
                const long long x = tf.number<long long>("a node number") - first;
                if (x < 0 || static_cast<unsigned long long>(x) >= n) tf.fail_at_token("face uses node " + std::to_string(x + first) + " out of range");
                v = static_cast<Index>(x);
            }
            const std::int32_t m = face_marker ? tf.number<std::int32_t>("a boundary marker") : 1;
            std::sort(k.begin(), k.end());
            const auto it = std::lower_bound(keys.begin(), keys.end(), std::pair{k, Index(0)});
            if (it == keys.end() || it->first != k) tf.fail_at_token("face " + std::to_string(i + std::size_t(first)) + " is no face of the tetrahedra");
            markers[it->second] = m;
        }
        detail::add_property_from_file(face_path, g.face_properties, "tetgen:boundary_marker", std::move(markers));
    }
    return g;
}

void write_tetgen(const MeshView& g, const std::string& path, const WriteOptions& options) {
    const std::string node_path = with_extension(path, ".node");
    const std::string ele_path = with_extension(path, ".ele");
    for (CellType t : g.cells.type)
        if (t != CellType::tetrahedron) throw Error("TetGen files hold tetrahedra only; grid '" + g.name + "' has other cells", path);
    constexpr int scalars_and_vectors[] = {1, 3};  // the columns' (d), (i) and (v)
    const auto fields = detail::out_fields(g, options.fields, path, scalars_and_vectors);
    auto comment = [&](bool on_cells, std::size_t& width) {
        std::string c(names_comment);
        width = 0;
        for (const auto& f : fields) {
            if (f.on_cells != on_cells || f.name == "tetgen:marker") continue;
            std::string name = f.name;
            std::replace(name.begin(), name.end(), ' ', '\x1f');
            c += " " + name + (f.vectors ? "(v)" : f.integers ? "(i)" : "(d)");
            width += std::size_t(f.n_components);
        }
        return c + "\n";
    };
    auto write_attrs = [&](detail::ByteBuffer& b, bool on_cells, std::size_t i) {
        for (const auto& f : fields) {
            if (f.on_cells != on_cells || f.name == "tetgen:marker") continue;
            for (int k = 0; k < f.n_components; ++k) b.byte(' '), b.number(f.component(i, k));
        }
    };
    const auto* marker = g.vertex_properties.find<std::int32_t>("tetgen:marker");
    const bool write_marker = marker && detail::field_selected(options.fields, "tetgen:marker");
    std::size_t width = 0;
    detail::ByteBuffer nb;
    nb.text(comment(false, width));
    nb.text(std::to_string(g.positions.size()) + " 3 " + std::to_string(width) + (write_marker ? " 1\n" : " 0\n"));
    for (std::size_t i = 0; i < g.positions.size(); ++i) {
        nb.number(i + 1);
        for (int k = 0; k < 3; ++k) nb.byte(' '), nb.number(g.positions[i][k]);
        write_attrs(nb, false, i);
        if (write_marker) nb.byte(' '), nb.number((*marker)[i]);
        nb.byte('\n');
    }
    detail::ByteBuffer eb;
    eb.text(comment(true, width));
    const CellArrays& cells = g.cells;
    eb.text(std::to_string(cells.size()) + " 4 " + std::to_string(width) + "\n");
    for (std::size_t c = 0; c < cells.size(); ++c) {
        eb.number(c + 1);
        for (Index v : cells.vertices[c]) eb.byte(' '), eb.number(v + 1);
        write_attrs(eb, true, c);
        eb.byte('\n');
    }
    nb.write_to(node_path);
    eb.write_to(ele_path);
}

}  // namespace polyvol
