// SPDX-License-Identifier: MIT
#include "polyvol/convert/tetrahedralize.hpp"

#include <algorithm>
#include <span>
#include <type_traits>
#include <variant>

#include <glm/geometric.hpp>

#include "byte_buffer.hpp"

namespace polyvol {

namespace {

// Local corners (VTK hexahedron order) of the 5 tetrahedra, for even and odd parity.
constexpr int split_even[5][4] = {{0, 1, 2, 5}, {0, 2, 3, 7}, {0, 5, 7, 4}, {2, 7, 5, 6}, {0, 2, 7, 5}};
constexpr int split_odd[5][4] = {{1, 2, 3, 6}, {1, 3, 0, 4}, {1, 6, 4, 5}, {3, 4, 6, 7}, {1, 3, 4, 6}};

void append_split(const Index hex[8], bool odd, std::vector<Index>& out) {
    const auto& split = odd ? split_odd : split_even;
    for (const auto& tet : split)
        for (int corner : tet) out.push_back(hex[corner]);
}

}  // namespace

CellArrays block_tetrahedra(std::array<Index, 3> dims) {
    const auto [ni, nj, nk] = dims;
    std::vector<Index> tets;
    if (ni >= 2 && nj >= 2 && nk >= 2) tets.reserve(std::size_t(ni - 1) * (nj - 1) * (nk - 1) * 20);
    for (Index k = 0; k + 1 < nk; ++k)
        for (Index j = 0; j + 1 < nj; ++j)
            for (Index i = 0; i + 1 < ni; ++i) {
                const auto hex = block_hexahedron(dims, i, j, k);
                append_split(hex.data(), (i + j + k) % 2 == 1, tets);
            }
    CellArrays cells;
    cells.type.assign(tets.size() / 4, CellType::tetrahedron);
    cells.vertices = RaggedArray::uniform(4, std::move(tets));
    return cells;
}

Grid split_to_tetrahedra(const Grid& g) {
    if (g.kind != GridKind::curvilinear)
        throw Error("grid '" + g.name + "' is not a curvilinear block; only blocks split 5 per hexahedron");
    const Index ni = g.dims[0], nj = g.dims[1];
    std::vector<Index> tets;
    tets.reserve(std::size_t(g.topology.n_cells()) * 20);
    for (Index c = 0; c < g.topology.n_cells(); ++c) {
        const auto hex = g.topology.cell_vertices(CellHandle(c));
        const Index v0 = hex[0];  // (i, j, k) of the hexahedron is that of its corner 0
        const Index i = v0 % ni, j = (v0 / ni) % nj, k = v0 / (ni * nj);
        append_split(hex.data(), (i + j + k) % 2 == 1, tets);
    }
    CellArrays cells;
    cells.type.assign(tets.size() / 4, CellType::tetrahedron);
    cells.vertices = RaggedArray::uniform(4, std::move(tets));
    Grid out(g.name, g.positions, std::move(cells));
    out.attributes = g.attributes;
    for (const auto& [name, array] : g.vertex_properties.all()) out.vertex_properties.add_array(name, array);
    return out;
}

}  // namespace polyvol

// ---- 6 per hexahedron, and mixed cells by the smallest-vertex rule ----

namespace polyvol {

namespace {

using Vec = glm::dvec3;

// Reference corners of each cell type in VTK order, positive volume: the orientation of a
// tetrahedron cut from a cell is decided here, combinatorially, never from the (possibly
// flat) geometry of the data.
constexpr double hex_ref[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                  {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
constexpr double wedge_ref[6][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, -1}, {1, 0, -1}, {0, 1, -1}};
constexpr double pyramid_ref[5][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 1}};

// Kuhn's 6 tetrahedra around the diagonal 0-6, one per axis order, oriented positive.
constexpr int kuhn[6][4] = {{0, 1, 2, 6}, {0, 5, 1, 6}, {0, 2, 3, 6}, {0, 3, 7, 6}, {0, 4, 5, 6}, {0, 7, 4, 6}};

// Hexahedron corner <-> (x, y, z) bits x + 2y + 4z of the reference corner.
constexpr int hex_bits[8] = {0, 1, 3, 2, 4, 5, 7, 6};
constexpr int hex_corner_of_bits[8] = {0, 1, 3, 2, 4, 5, 7, 6};

double ref_volume(const double (*ref)[3], const int t[4]) {
    const Vec a(ref[t[0]][0], ref[t[0]][1], ref[t[0]][2]), b(ref[t[1]][0], ref[t[1]][1], ref[t[1]][2]),
        c(ref[t[2]][0], ref[t[2]][1], ref[t[2]][2]), d(ref[t[3]][0], ref[t[3]][1], ref[t[3]][2]);
    return glm::dot(glm::cross(b - a, c - a), d - a);
}

/// Emits the tetrahedron of local corners t of a cell, turned positive on the reference cell.
void emit(const double (*ref)[3], std::span<const Index> cell, int t0, int t1, int t2, int t3,
          std::vector<Index>& out) {
    int t[4] = {t0, t1, t2, t3};
    if (ref_volume(ref, t) < 0.0) std::swap(t[1], t[2]);
    for (int c : t) out.push_back(cell[std::size_t(c)]);
}

/// A prism of local corners p (triangles p0 p1 p2 and p3 p4 p5, edges p_i - p_{i+3}) of a cell,
/// split into 3 by the smallest-vertex rule.
void split_prism(const double (*ref)[3], std::span<const Index> cell, const int p[6], std::vector<Index>& out) {
    int s = 0;
    for (int i = 1; i < 6; ++i)
        if (cell[std::size_t(p[i])] < cell[std::size_t(p[s])]) s = i;
    // Turn the prism (swap its triangles, rotate them) so the smallest vertex is q0.
    const int top = s >= 3 ? 3 : 0, rot = s % 3;
    int q[6];
    for (int i = 0; i < 3; ++i) {
        q[i] = p[top + (i + rot) % 3];
        q[3 + i] = p[(3 - top) + (i + rot) % 3];
    }
    // q0 is the smallest vertex of both quads through it, so their diagonals meet there; the
    // third quad (q1 q2 q5 q4) decides how the pyramid left under q0 is cut.
    const Index a = cell[std::size_t(q[1])], b = cell[std::size_t(q[2])], c = cell[std::size_t(q[5])],
                d = cell[std::size_t(q[4])];
    const Index m = std::min({a, b, c, d});
    emit(ref, cell, q[0], q[3], q[4], q[5], out);
    if (m == a || m == c) {  // diagonal q1-q5
        emit(ref, cell, q[0], q[1], q[2], q[5], out);
        emit(ref, cell, q[0], q[1], q[5], q[4], out);
    } else {  // diagonal q2-q4
        emit(ref, cell, q[0], q[1], q[2], q[4], out);
        emit(ref, cell, q[0], q[2], q[5], q[4], out);
    }
}

void split_hexahedron(std::span<const Index> hex, std::vector<Index>& out) {
    int m = 0;
    for (int i = 1; i < 8; ++i)
        if (hex[std::size_t(i)] < hex[std::size_t(m)]) m = i;
    // The frame that mirrors corner m to corner 0: frame corner k is local corner r[k].
    int r[8];
    for (int k = 0; k < 8; ++k) r[k] = hex_corner_of_bits[hex_bits[k] ^ hex_bits[m]];
    auto g = [&](int k) { return hex[std::size_t(r[k])]; };
    // Does the face (of the three away from frame corner 0) have its diagonal through 6?
    auto through6 = [&](int a, int b, int c, int d, int partner) {  // face a b c d holds 6 and partner
        const Index low = std::min({g(a), g(b), g(c), g(d)});
        return low == g(6) || low == g(partner);
    };
    const bool x1 = through6(1, 2, 6, 5, 1), y1 = through6(3, 2, 6, 7, 3), z1 = through6(4, 5, 6, 7, 4);
    if (!x1 && !y1 && !z1) {  // 4 corner tetrahedra and a central one
        for (const auto& t : split_even) emit(hex_ref, hex, r[t[0]], r[t[1]], r[t[2]], r[t[3]], out);
        return;
    }
    // Two opposite faces have parallel diagonals: cut along their plane into two prisms.
    int a[6], b[6];
    auto set = [](int* p, std::initializer_list<int> v) { std::copy(v.begin(), v.end(), p); };
    if (x1) set(a, {0, 3, 7, 1, 2, 6}), set(b, {0, 4, 7, 1, 5, 6});
    else if (y1) set(a, {0, 1, 5, 3, 2, 6}), set(b, {0, 4, 5, 3, 7, 6});
    else set(a, {0, 1, 2, 4, 5, 6}), set(b, {0, 3, 2, 4, 7, 6});
    for (int i = 0; i < 6; ++i) a[i] = r[a[i]], b[i] = r[b[i]];
    split_prism(hex_ref, hex, a, out);
    split_prism(hex_ref, hex, b, out);
}

void split_pyramid(std::span<const Index> pyr, std::vector<Index>& out) {
    const Index m = std::min({pyr[0], pyr[1], pyr[2], pyr[3]});
    if (m == pyr[0] || m == pyr[2]) {
        emit(pyramid_ref, pyr, 0, 1, 2, 4, out);
        emit(pyramid_ref, pyr, 0, 2, 3, 4, out);
    } else {
        emit(pyramid_ref, pyr, 1, 2, 3, 4, out);
        emit(pyramid_ref, pyr, 1, 3, 0, 4, out);
    }
}

CellArrays tetra_cells(std::vector<Index> tets) {
    CellArrays cells;
    cells.type.assign(tets.size() / 4, CellType::tetrahedron);
    cells.vertices = RaggedArray::uniform(4, std::move(tets));
    return cells;
}

/// The grid over `cells`, with g's vertex fields and attributes, cell fields by parent.
Grid tetrahedral_grid(const Grid& g, CellArrays cells, const std::vector<Index>& parent) {
    Grid out(g.name, g.positions, std::move(cells));
    out.attributes = g.attributes;
    for (const auto& [name, array] : g.vertex_properties.all()) out.vertex_properties.add_array(name, array);
    for (const auto& [name, array] : g.cell_properties.all())
        std::visit(
            [&, &n = name]<class A>(const A& v) {
                if constexpr (std::is_same_v<A, TupleArray>) {
                    const std::size_t nc = std::size_t(v.n_components);
                    TupleArray per_tet{v.n_components, std::vector<double>(parent.size() * nc), v.integer};
                    for (std::size_t t = 0; t < parent.size(); ++t)
                        std::copy_n(v.values.begin() + std::ptrdiff_t(parent[t] * nc), nc, per_tet.values.begin() + std::ptrdiff_t(t * nc));
                    out.cell_properties.add_tuples(n, std::move(per_tet));
                } else {
                    A per_tet(parent.size());
                    for (std::size_t t = 0; t < parent.size(); ++t) per_tet[t] = v[parent[t]];
                    out.cell_properties.add(n, std::move(per_tet));
                }
            },
            array);
    return out;
}

}  // namespace

CellArrays block_tetrahedra_kuhn(std::array<Index, 3> dims) {
    const auto [ni, nj, nk] = dims;
    std::vector<Index> tets;
    if (ni >= 2 && nj >= 2 && nk >= 2) tets.reserve(std::size_t(ni - 1) * (nj - 1) * (nk - 1) * 24);
    for (Index k = 0; k + 1 < nk; ++k)
        for (Index j = 0; j + 1 < nj; ++j)
            for (Index i = 0; i + 1 < ni; ++i) {
                const auto hex = block_hexahedron(dims, i, j, k);
                for (const auto& t : kuhn)
                    for (int c : t) tets.push_back(hex[c]);
            }
    return tetra_cells(std::move(tets));
}

CellArrays tetrahedra_by_smallest_vertex(const CellArrays& cells, std::vector<Index>* parent, Index first_centre) {
    std::vector<Index> tets;
    tets.reserve(cells.vertices.values().size() * 3);
    if (parent) parent->clear();
    std::size_t poly = 0, poly_row = 0;
    for (std::size_t c = 0; c < cells.size(); ++c) {
        const auto v = cells.vertices[c];
        const std::size_t before = tets.size();
        switch (cells.type[c]) {
            case CellType::tetrahedron: tets.insert(tets.end(), v.begin(), v.end()); break;
            case CellType::hexahedron: split_hexahedron(v, tets); break;
            case CellType::wedge: {
                constexpr int p[6] = {0, 1, 2, 3, 4, 5};
                split_prism(wedge_ref, v, p, tets);
                break;
            }
            case CellType::pyramid: split_pyramid(v, tets); break;
            case CellType::polyhedron: {
                if (first_centre == invalid_index)
                    throw Error("cell " + std::to_string(c) +
                                " is a polyhedron; only tetrahedra, hexahedra, wedges and pyramids split into "
                                "tetrahedra without a vertex inside it");
                const Index centre = first_centre + static_cast<Index>(poly);
                const Index nf = cells.polyhedron_face_count[poly++];
                for (Index f = 0; f < nf; ++f)
                    detail::triangulate_from_smallest(cells.polyhedron_faces[poly_row++], [&](Index a, Index b, Index d) {
                        tets.insert(tets.end(), {a, d, b, centre});  // (a, b, d) faces out: VTK order
                    });
                break;
            }
        }
        if (parent) parent->insert(parent->end(), (tets.size() - before) / 4, static_cast<Index>(c));
    }
    return tetra_cells(std::move(tets));
}

Grid split_to_tetrahedra(const Grid& g, HexSplit split) {
    std::vector<Index> parent;
    if (split == HexSplit::five) {
        if (g.kind != GridKind::curvilinear)
            throw Error("grid '" + g.name +
                        "' is not a curvilinear block: the 5-per-hexahedron parity split needs (i, j, k); "
                        "use the 6 split (smallest-vertex rule)");
        Grid out = split_to_tetrahedra(g);
        if (!g.cell_properties.all().empty()) {
            for (Index c = 0; c < g.topology.n_cells(); ++c) parent.insert(parent.end(), 5, c);
            return tetrahedral_grid(g, out.topology.cells(), parent);
        }
        return out;
    }
    if (g.kind == GridKind::curvilinear) {
        std::vector<Index> tets;
        tets.reserve(std::size_t(g.topology.n_cells()) * 24);
        parent.reserve(std::size_t(g.topology.n_cells()) * 6);
        for (Index c = 0; c < g.topology.n_cells(); ++c) {
            const auto hex = g.topology.cell_vertices(CellHandle(c));  // corner 0 is (i, j, k)
            for (const auto& t : kuhn)
                for (int corner : t) tets.push_back(hex[std::size_t(corner)]);
            parent.insert(parent.end(), 6, c);
        }
        return tetrahedral_grid(g, tetra_cells(std::move(tets)), parent);
    }
    const CellArrays& in = g.topology.cells();
    if (in.polyhedron_face_count.empty())
        return tetrahedral_grid(g, tetrahedra_by_smallest_vertex(in, &parent), parent);
    // A vertex inside each polyhedron, its fields the mean of the polyhedron's vertices'.
    Grid with_centres;
    with_centres.name = g.name;
    with_centres.positions = g.positions;
    std::vector<std::span<const Index>> polys;
    for (std::size_t c = 0; c < in.size(); ++c)
        if (in.type[c] == CellType::polyhedron) polys.push_back(in.vertices[c]);
    for (const auto& pv : polys) {
        glm::dvec3 sum(0.0);
        for (Index v : pv) sum += g.positions[v];
        with_centres.positions.push_back(sum / double(pv.size()));
    }
    with_centres.vertex_properties.set_n_entities(with_centres.positions.size());
    for (const auto& [name, array] : g.vertex_properties.all())
        std::visit(
            [&, &n = name]<class A>(const A& v) {
                if constexpr (std::is_same_v<A, TupleArray>) {
                    // Each centre gets the mean of its polyhedron's tuples (an integer array
                    // its first vertex's, as for int32 labels).
                    TupleArray out = v;
                    const std::size_t nc = std::size_t(v.n_components);
                    for (const auto& pv : polys)
                        for (std::size_t k = 0; k < nc; ++k) {
                            double sum = 0.0;
                            for (Index i : pv) sum += v.values[i * nc + k];
                            out.values.push_back(v.integer ? v.values[pv[0] * nc + k] : sum / double(pv.size()));
                        }
                    with_centres.vertex_properties.add_tuples(n, std::move(out));
                    return;
                } else {
                using T = typename A::value_type;
                std::vector<T> out(v.begin(), v.end());
                for (const auto& pv : polys) {
                    if constexpr (std::is_same_v<T, std::int32_t>) out.push_back(v[pv[0]]);
                    else {
                        T sum{};
                        for (Index k : pv) sum += v[k];
                        out.push_back(sum / double(pv.size()));
                    }
                }
                with_centres.vertex_properties.add(n, std::move(out));
                }
            },
            array);
    with_centres.attributes = g.attributes;
    with_centres.cell_properties = g.cell_properties;
    CellArrays cells = tetrahedra_by_smallest_vertex(in, &parent, static_cast<Index>(g.positions.size()));
    return tetrahedral_grid(with_centres, std::move(cells), parent);
}

CheckedSplit split_to_tetrahedra_checked(const Grid& g, std::optional<HexSplit> split) {
    CheckedSplit out;
    out.split = split.value_or(g.kind == GridKind::curvilinear ? HexSplit::five : HexSplit::six);
    out.grid = split_to_tetrahedra(g, out.split);
    out.volumes = check_cell_volumes(out.grid);
    if (split || g.kind != GridKind::curvilinear || out.volumes.inverted == 0) return out;
    Grid six = split_to_tetrahedra(g, HexSplit::six);
    const CellVolumeCheck v = check_cell_volumes(six);
    out.other = out.volumes;
    if (v.inverted < out.volumes.inverted || (v.inverted == out.volumes.inverted && v.flat < out.volumes.flat)) {
        out.grid = std::move(six);
        out.split = HexSplit::six;
        out.volumes = v;
    } else {
        out.other = v;
    }
    return out;
}

}  // namespace polyvol
