// SPDX-License-Identifier: MIT
#include "polyvol/convert/off.hpp"
#include "polyvol/convert/notes.hpp"

#include <cmath>
#include <cstdio>

#include <glm/geometric.hpp>

#include "byte_buffer.hpp"
#include "fields.hpp"
#include "text_cursor.hpp"

namespace polyvol {

MeshData read_off_tetrahedra_data(const std::string& path) {
    const auto bytes = read_file_bytes(path);
    detail::TextCursor tc(bytes, path, '#');
    if (detail::iequals(tc.peek(), "OFF") || detail::iequals(tc.peek(), "TOFF")) tc.token();
    const std::size_t nv = tc.number<std::size_t>("a vertex count");
    const std::size_t nt = tc.number<std::size_t>("a tetrahedron count");
    if (nv > bytes.size() || nt > bytes.size()) tc.fail_at_token("counts exceed the file's size");
    if (nv >= invalid_index) tc.fail_at_token("too many vertices");
    tc.rest_of_line();  // some files carry a third count (faces); it is not used
    // The first vertex line says how many values each vertex carries.
    std::size_t per = 3;
    {
        detail::TextCursor probe = tc;
        probe.peek();
        const std::string_view line = probe.rest_of_line();
        std::size_t n = 0;
        for (std::size_t i = 0; i < line.size();) {
            while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
            if (i >= line.size() || line[i] == '#') break;
            ++n;
            while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
        }
        if (nv > 0 && n < 3) tc.fail("a vertex line needs x y z");
        per = nv > 0 ? n : 3;
    }
    std::vector<glm::dvec3> positions(nv);
    const std::size_t ns = per - 3;
    std::vector<double> scalars(nv * ns);
    for (std::size_t i = 0; i < nv; ++i) {
        for (int k = 0; k < 3; ++k) {
            positions[i][k] = tc.number<double>("a coordinate");
            if (!std::isfinite(positions[i][k])) tc.fail_at_token("vertex " + std::to_string(i) + " has a non-finite coordinate");
        }
        for (std::size_t k = 0; k < ns; ++k) scalars[i * ns + k] = tc.number<double>("a vertex value");
    }
    std::vector<Index> tets(nt * 4);
    std::size_t flipped = 0;
    for (std::size_t t = 0; t < nt; ++t) {
        Index v[4];
        tc.more_on_line();
        long long first = tc.number<long long>("a vertex index");
        if (first == 4 && tc.more_on_line()) {
            // "4 a b c d": the count prefix of OFF polygons; a plain line has only 4 numbers.
            detail::TextCursor probe = tc;
            std::string_view rest = probe.rest_of_line();
            std::size_t n = 0;
            for (std::size_t i = 0; i < rest.size();) {
                while (i < rest.size() && (rest[i] == ' ' || rest[i] == '\t' || rest[i] == '\r')) ++i;
                if (i >= rest.size()) break;
                ++n;
                while (i < rest.size() && rest[i] != ' ' && rest[i] != '\t' && rest[i] != '\r') ++i;
            }
            if (n == 4) first = tc.number<long long>("a vertex index");
        }
        for (int k = 0; k < 4; ++k) {
            const long long x = k == 0 ? first : tc.number<long long>("a vertex index");
            if (x < 0 || static_cast<unsigned long long>(x) >= nv)
                tc.fail_at_token("tetrahedron " + std::to_string(t) + " uses vertex " + std::to_string(x) + " of only " + std::to_string(nv));
            v[k] = static_cast<Index>(x);
        }
        const glm::dvec3 a = positions[v[0]];
        if (glm::dot(glm::cross(positions[v[1]] - a, positions[v[2]] - a), positions[v[3]] - a) < 0) {
            std::swap(v[1], v[2]);
            ++flipped;
        }
        for (int k = 0; k < 4; ++k) tets[t * 4 + std::size_t(k)] = v[k];
    }
    if (!tc.at_end()) tc.fail("more than the " + std::to_string(nt) + " tetrahedra announced");
    if (flipped) note(path, std::to_string(flipped) + " tetrahedra of negative volume turned over");
    CellArrays cells;
    cells.type.assign(nt, CellType::tetrahedron);
    cells.vertices = RaggedArray::uniform(4, std::move(tets));
    MeshData g = detail::make_mesh_data(detail::file_stem(path), std::move(positions), std::move(cells));
    std::vector<detail::FileField> fields;
    for (std::size_t k = 0; k < ns; ++k) {
        detail::FileField f;
        // (append rather than "s" + to_string: GCC 12 warns falsely, -Wrestrict, on the latter)
        f.name = ns == 1 ? std::string("scalar") : std::string("s").append(std::to_string(k));
        f.values.resize(nv);
        for (std::size_t i = 0; i < nv; ++i) f.values[i] = scalars[i * ns + k];
        fields.push_back(std::move(f));
    }
    detail::attach_fields(g.vertex_properties, g.cell_properties, fields, path);
    return g;
}

Grid read_off_tetrahedra(const std::string& path) { return to_grid(read_off_tetrahedra_data(path), path); }

}  // namespace polyvol
