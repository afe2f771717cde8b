// SPDX-License-Identifier: MIT
#include "polyvol/convert/tetrahedralize.hpp"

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
    auto at = [&](Index i, Index j, Index k) { return i + ni * (j + nj * k); };
    for (Index k = 0; k + 1 < nk; ++k)
        for (Index j = 0; j + 1 < nj; ++j)
            for (Index i = 0; i + 1 < ni; ++i) {
                const Index hex[8] = {at(i, j, k),         at(i + 1, j, k),     at(i + 1, j + 1, k),
                                      at(i, j + 1, k),     at(i, j, k + 1),     at(i + 1, j, k + 1),
                                      at(i + 1, j + 1, k + 1), at(i, j + 1, k + 1)};
                append_split(hex, (i + j + k) % 2 == 1, tets);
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
    for (const auto& [name, array] : g.vertex_properties.all())
        std::visit([&, &n = name](const auto& v) { out.vertex_properties.add(n, v); }, array);
    return out;
}

}  // namespace polyvol
