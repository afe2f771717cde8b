// SPDX-License-Identifier: MIT
// `polyvol convert` reads meshes as cells without faces (load_meshes); everything else
// reads Grids (load_scene). Both must hold the same mesh: positions, cells, fields and
// attributes equal exactly, for every reader that has a faceless path (curvilinear blocks
// from PLOT3D, VTK legacy STRUCTURED_GRID and .vts, with and without IBLANK; Medit; OFF).
// The Grid readers are now the faceless ones plus to_grid, so that comparison alone would
// pass on a shared mistake: each case also checks the cells against what the file says,
// built here by hand (a block's hexahedra in i-fastest order, less those with a blanked
// corner; a fixture's cells in VTK order).
#include <gtest/gtest.h>

#include "polyvol/convert/scene_io.hpp"
#include "polyvol/mesh/cell_volume.hpp"
#include "test_format_util.hpp"

namespace {

using namespace polyvol;

void expect_same(const MeshData& a, const MeshData& b) {
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.dims, b.dims);
    EXPECT_EQ(a.positions, b.positions);
    EXPECT_EQ(a.cells.type, b.cells.type);
    EXPECT_EQ(a.cells.vertices.values(), b.cells.vertices.values());
    EXPECT_EQ(a.cells.vertices.size(), b.cells.vertices.size());
    EXPECT_EQ(a.vertex_properties.n_entities(), b.vertex_properties.n_entities());
    EXPECT_EQ(a.cell_properties.n_entities(), b.cell_properties.n_entities());
    EXPECT_EQ(a.vertex_properties.all(), b.vertex_properties.all());
    EXPECT_EQ(a.cell_properties.all(), b.cell_properties.all());
    EXPECT_EQ(a.attributes, b.attributes);
}

/// Reads `spec` both ways and compares; returns the faceless meshes.
std::vector<MeshData> both_ways(const std::string& spec, const LoadOptions& options = {}) {
    const std::vector<std::string> specs = {spec};
    std::vector<MeshData> meshes = load_meshes(specs, options);
    Scene scene = load_scene(specs, options);
    EXPECT_EQ(meshes.size(), scene.grids().size()) << spec;
    for (std::size_t i = 0; i < meshes.size() && i < scene.grids().size(); ++i)
        expect_same(meshes[i], to_mesh_data(std::move(scene.grids()[i])));
    return meshes;
}

/// A block's hexahedra in VTK order, i fastest, less those with a corner blanked: written
/// out here, not taken from curvilinear_cells.
std::vector<Index> block_cells(std::array<Index, 3> dims, const std::vector<std::int32_t>& iblank = {}) {
    const auto [ni, nj, nk] = dims;
    std::vector<Index> out;
    auto at = [&](Index i, Index j, Index k) { return i + ni * (j + nj * k); };
    for (Index k = 0; k + 1 < nk; ++k)
        for (Index j = 0; j + 1 < nj; ++j)
            for (Index i = 0; i + 1 < ni; ++i) {
                const std::array<Index, 8> c = {at(i, j, k),         at(i + 1, j, k),     at(i + 1, j + 1, k),
                                                at(i, j + 1, k),     at(i, j, k + 1),     at(i + 1, j, k + 1),
                                                at(i + 1, j + 1, k + 1), at(i, j + 1, k + 1)};
                bool blanked = false;
                for (Index v : c) blanked = blanked || (!iblank.empty() && iblank[v] == 0);
                if (!blanked) out.insert(out.end(), c.begin(), c.end());
            }
    return out;
}

const std::string data = POLYVOL_DATA_DIR;

TEST(MeshDataPaths, CurvilinearBlocksAsCellsMatchTheirGrids) {
    // The blunt fin with its Q file: 40 x 32 x 32 points, 39 * 31 * 31 hexahedra, the Q
    // fields and the header's attributes.
    const auto fin = both_ways(data + "/bluntfinxyz.bin+" + data + "/bluntfinq.bin");
    ASSERT_EQ(fin.size(), 1u);
    EXPECT_EQ(fin[0].kind, GridKind::curvilinear);
    EXPECT_EQ(fin[0].cells.size(), 39u * 31u * 31u);
    EXPECT_EQ(fin[0].dims, (std::array<Index, 3>{40, 32, 32}));
    EXPECT_EQ(fin[0].cells.vertices.values(), block_cells({40, 32, 32}));
    EXPECT_TRUE(fin[0].vertex_properties.contains("density"));
    EXPECT_TRUE(fin[0].attributes.contains("mach"));
    // Two overlapping blocks in one multi-grid file.
    EXPECT_EQ(both_ways(data + "/multi-bin.xyz+" + data + "/multi-bin.q").size(), 2u);

    // The same block through VTK legacy STRUCTURED_GRID and .vts, with an IBLANK that
    // blanks one point (so the 8 hexahedra around it go).
    Scene scene = load_scene(std::vector<std::string>{data + "/bluntfinxyz.bin+" + data + "/bluntfinq.bin"});
    Grid& g = scene.grids()[0];
    std::vector<std::int32_t> iblank(g.n_vertices(), 1);
    iblank[1 + 40 * (1 + 32 * 1)] = 0;
    g.vertex_properties.add("iblank", iblank);
    for (const char* ext : {".vtk", ".vts"}) {
        const std::string path = test::temp_path(std::string("mesh_data_block") + ext);
        WriteOptions w;
        w.fields = {"density", "iblank"};
        write_scene(scene, path, *format_from_extension(path), w);
        const auto m = both_ways(path);
        ASSERT_EQ(m.size(), 1u) << ext;
        EXPECT_EQ(m[0].cells.size(), 39u * 31u * 31u - 8u) << ext;
        EXPECT_EQ(m[0].cells.vertices.values(), block_cells({40, 32, 32}, iblank)) << ext;
        EXPECT_EQ(m[0].positions, g.positions) << ext;
        EXPECT_EQ(m[0].vertex_properties.get<double>("density"), g.vertex_properties.get<double>("density")) << ext;
        EXPECT_EQ(m[0].vertex_properties.get<std::int32_t>("iblank"), iblank) << ext;
    }
}

TEST(MeshDataPaths, MeditAndOffAsCellsMatchTheirGrids) {
    const std::string mesh = test::write_file("mesh_data.mesh", R"(MeshVersionFormatted 2
Dimension
3
Vertices
6
0 0 0 1  1 0 0 1  1 1 0 2  0 1 0 2  0.5 0.5 1 3  0.5 0.5 -1 3
Tetrahedra
1
1 3 2 6 7
Pyramids
1
1 2 3 4 5 8
End
)");
    const auto m = both_ways(mesh);
    ASSERT_EQ(m.size(), 1u);
    EXPECT_EQ(m[0].cells.size(), 2u);
    // Medit's 1-based vertices, 0-based, in VTK order (Medit's own for these two types).
    EXPECT_EQ(m[0].cells.type, (std::vector<CellType>{CellType::tetrahedron, CellType::pyramid}));
    EXPECT_EQ(m[0].cells.vertices.values(), (std::vector<Index>{0, 2, 1, 5, 0, 1, 2, 3, 4}));
    EXPECT_EQ(m[0].positions[4], glm::dvec3(0.5, 0.5, 1));
    EXPECT_EQ(m[0].cell_properties.get<std::int32_t>("medit:ref"), (std::vector<std::int32_t>{7, 8}));
    EXPECT_EQ(m[0].vertex_properties.get<std::int32_t>("medit:ref"), (std::vector<std::int32_t>{1, 1, 2, 2, 3, 3}));

    // The "OFF" header and leading "4" variant, two values a vertex, one tetrahedron listed
    // inverted (turned over by the reader on both paths).
    const std::string off = test::write_file("mesh_data.off", R"(OFF
5 2
0 0 0 0.25 1
1 0 0 0.5 2
0 1 0 0.75 3
0 0 1 1 4
1 1 1 -2 5
4 0 1 2 3
4 1 3 2 4
)");
    const auto o = both_ways(off);
    ASSERT_EQ(o.size(), 1u);
    // The second tetrahedron (1 3 2 4) is turned over: vertices 1 and 2 of it swapped.
    EXPECT_EQ(o[0].cells.vertices.values(), (std::vector<Index>{0, 1, 2, 3, 1, 2, 3, 4}));
    EXPECT_EQ(o[0].vertex_properties.get<double>("s0"), (std::vector<double>{0.25, 0.5, 0.75, 1, -2}));
    EXPECT_EQ(o[0].vertex_properties.get<double>("s1"), (std::vector<double>{1, 2, 3, 4, 5}));
    EXPECT_EQ(check_cell_volumes(o[0].positions, o[0].cells).positive, 2u);
}

}  // namespace
