// SPDX-License-Identifier: MIT
// Files from the wild: the boundary triangles, quads, edges and points that Gmsh and meshio
// write beside the volume cells (.vtk, .vtu, .msh 4.1 and 2.2), and linear cells that list
// their quadratic points. Fixtures in tests/data are hand-written in each format's syntax
// (and read by VTK 9 alike: 13, 12, 3 cells).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "polyvol/convert/notes.hpp"
#include "polyvol/convert/scene_io.hpp"
#include "test_format_util.hpp"

namespace {

using namespace polyvol;

std::string fixture(const std::string& name) { return std::string(POLYVOL_TEST_DATA_DIR) + "/" + name; }

std::string text_of(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// load_scene of one file, with what it said on stderr.
Scene load_noting(const std::string& path, std::string& err) {
    const std::vector<std::string> specs{path};
    ::testing::internal::CaptureStderr();
    try {
        Scene s = load_scene(specs);
        err = ::testing::internal::GetCapturedStderr();
        return s;
    } catch (...) {
        err = ::testing::internal::GetCapturedStderr();
        throw;
    }
}

/// The triangles of a surface as sorted position triples, to compare across numberings.
std::vector<std::array<std::array<double, 3>, 3>> geometric(const Surface& s) {
    std::vector<std::array<std::array<double, 3>, 3>> out;
    for (const auto& t : s.triangles) {
        std::array<std::array<double, 3>, 3> tri;
        for (int k = 0; k < 3; ++k) tri[k] = {s.positions[t[k]].x, s.positions[t[k]].y, s.positions[t[k]].z};
        // Rotate so the smallest corner leads: orientation kept, numbering forgotten.
        std::rotate(tri.begin(), std::min_element(tri.begin(), tri.end()), tri.end());
        out.push_back(tri);
    }
    std::sort(out.begin(), out.end());
    return out;
}

using Tri = std::array<std::array<double, 3>, 3>;
/// The six outward boundary triangles of the two tetrahedra of the tets_boundary fixtures.
std::vector<Tri> tets_boundary() {
    const std::array<double, 3> p[5] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
    const int t[6][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {2, 3, 4}, {1, 4, 3}, {1, 2, 4}};
    std::vector<Tri> out;
    for (const auto& f : t) {
        Tri tri{p[f[0]], p[f[1]], p[f[2]]};
        std::rotate(tri.begin(), std::min_element(tri.begin(), tri.end()), tri.end());
        out.push_back(tri);
    }
    std::sort(out.begin(), out.end());
    return out;
}

void expect_two_tets(const Grid& g) {
    ASSERT_EQ(g.topology.n_cells(), 2u);
    EXPECT_EQ(g.topology.cell_type(CellHandle(0)), CellType::tetrahedron);
    EXPECT_EQ(g.topology.cell_type(CellHandle(1)), CellType::tetrahedron);
    EXPECT_DOUBLE_EQ(test::cell_volume(g, 0), 1.0 / 6.0);
    EXPECT_DOUBLE_EQ(test::cell_volume(g, 1), 2.0 / 6.0);
}

// ---- lower-dimensional cells beside the volume

TEST(SetAside, LegacyVtkKeepsTrianglesAsSurfaceDropsLinesAndPoints) {
    const std::string path = fixture("tets_boundary.vtk");
    std::string err;
    const Scene scene = load_noting(path, err);
    ASSERT_EQ(scene.size(), 1u);
    const Grid& g = scene.grids()[0];
    expect_two_tets(g);
    EXPECT_EQ(g.n_vertices(), 5u);
    // The volume cells' values, the set-aside cells' gone: cells 2 and 12 of the file.
    EXPECT_EQ(g.cell_properties.get<std::int32_t>("gmsh:physical"), (std::vector<std::int32_t>{10, 11}));
    EXPECT_EQ(g.cell_properties.get<double>("quality"), (std::vector<double>{0.5, 0.25}));
    EXPECT_EQ(g.vertex_properties.get<double>("temperature"), (std::vector<double>{0, 1, 2, 3, 6}));
    EXPECT_EQ(g.read_counts, (ReadCounts{{"lines_dropped", 3}, {"points_dropped", 2}, {"surface_cells", 6},
                                          {"surface_triangles", 6}}));
    ASSERT_EQ(scene.surfaces().size(), 1u);
    const Surface& s = scene.surfaces()[0];
    EXPECT_EQ(s.name, "tets_boundary");
    EXPECT_EQ(s.positions.size(), 5u);
    EXPECT_EQ(geometric(s), tets_boundary());
    EXPECT_EQ(err, "polyvol: " + path +
                       ": 6 triangles kept as a surface, 3 lines and 2 points dropped; their cell field values are not "
                       "kept\n");
}

TEST(SetAside, NotesGoToTheInstalledHandlerThenBackToStderr) {
    // A front end that reports notes in its --json installs a handler: the note reaches it,
    // file and text apart, and not stderr; once the handler is gone, stderr again.
    const std::string path = fixture("tets_boundary.vtk");
    const std::string text = "6 triangles kept as a surface, 3 lines and 2 points dropped; their cell field values are not kept";
    std::vector<Note> kept;
    std::string err;
    {
        const ScopedNoteHandler handler([&kept](const Note& n) { kept.push_back(n); });
        load_noting(path, err);
    }
    EXPECT_EQ(err, "");
    ASSERT_EQ(kept.size(), 1u);
    EXPECT_EQ(kept[0].file, path);
    EXPECT_EQ(kept[0].text, text);
    load_noting(path, err);
    EXPECT_EQ(err, "polyvol: " + path + ": " + text + "\n");
    EXPECT_EQ(kept.size(), 1u);
}

TEST(SetAside, VtuPiecesWithPolygonAndPolyVertex) {
    const std::string path = fixture("tets_boundary.vtu");
    std::string err;
    const Scene scene = load_noting(path, err);
    ASSERT_EQ(scene.size(), 1u);
    const Grid& g = scene.grids()[0];
    expect_two_tets(g);
    EXPECT_EQ(g.n_vertices(), 10u);  // each piece repeats the five points
    EXPECT_EQ(g.cell_properties.get<double>("quality"), (std::vector<double>{0.5, 0.25}));
    EXPECT_EQ(g.read_counts, (ReadCounts{{"lines_dropped", 3}, {"points_dropped", 1}, {"surface_cells", 6},
                                          {"surface_triangles", 6}}));
    ASSERT_EQ(scene.surfaces().size(), 1u);
    EXPECT_EQ(scene.surfaces()[0].positions.size(), 8u);  // the points the 2D cells use, piece by piece
    EXPECT_EQ(geometric(scene.surfaces()[0]), tets_boundary());
    EXPECT_EQ(err, "polyvol: " + path +
                       ": 6 triangles kept as a surface, 3 lines and 1 point dropped; their cell field values are not "
                       "kept\n");
}

TEST(SetAside, Gmsh41PointsLinesTrianglesBesideTetrahedra) {
    const std::string path = fixture("tets_boundary41.msh");
    std::string err;
    const Scene scene = load_noting(path, err);
    ASSERT_EQ(scene.size(), 1u);
    const Grid& g = scene.grids()[0];
    expect_two_tets(g);
    EXPECT_EQ(g.cell_properties.get<std::int32_t>("gmsh:geometrical"), (std::vector<std::int32_t>{1, 1}));
    EXPECT_EQ(g.read_counts, (ReadCounts{{"lines_dropped", 3}, {"points_dropped", 2}, {"surface_cells", 6},
                                          {"surface_triangles", 6}}));
    ASSERT_EQ(scene.surfaces().size(), 1u);
    EXPECT_EQ(geometric(scene.surfaces()[0]), tets_boundary());
    EXPECT_EQ(err, "polyvol: " + path + ": 6 triangles kept as a surface, 3 lines and 2 points dropped\n");
}

TEST(SetAside, Gmsh22ElementDataOfVolumeCellsKept) {
    const std::string path = fixture("tets_boundary22.msh");
    std::string err;
    const Scene scene = load_noting(path, err);
    ASSERT_EQ(scene.size(), 1u);
    const Grid& g = scene.grids()[0];
    expect_two_tets(g);
    EXPECT_EQ(g.cell_properties.get<std::int32_t>("gmsh:physical"), (std::vector<std::int32_t>{7, 7}));
    EXPECT_EQ(g.cell_properties.get<double>("pressure"), (std::vector<double>{1.5, 2.5}));
    EXPECT_EQ(g.read_counts, (ReadCounts{{"lines_dropped", 3}, {"points_dropped", 2}, {"surface_cells", 6},
                                          {"surface_triangles", 6}}));
    ASSERT_EQ(scene.surfaces().size(), 1u);
    EXPECT_EQ(geometric(scene.surfaces()[0]), tets_boundary());
    // Element 9 (a triangle) has a pressure value in $ElementData: not kept, and said.
    EXPECT_EQ(err, "polyvol: " + path +
                       ": 6 triangles kept as a surface, 3 lines and 2 points dropped; their cell field values are not "
                       "kept\n");
}

TEST(SetAside, FileOfTwoDimensionalCellsOnlyIsASurface) {
    // The six boundary triangles of the fixture and one edge, no volume cell.
    const std::string path = test::write_file("only_triangles.vtk", R"(# vtk DataFile Version 4.2
boundary only
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 5 float
0 0 0
1 0 0
0 1 0
0 0 1
1 1 1
CELLS 7 27
3 0 2 1
3 0 1 3
3 0 3 2
3 2 3 4
3 1 4 3
3 1 2 4
2 0 4
CELL_TYPES 7
5 5 5 5 5 5 3
)");
    std::string err;
    const Scene scene = load_noting(path, err);
    EXPECT_EQ(scene.size(), 0u);
    ASSERT_EQ(scene.surfaces().size(), 1u);
    const Surface& s = scene.surfaces()[0];
    EXPECT_EQ(geometric(s), tets_boundary());
    EXPECT_EQ(s.read_counts, (ReadCounts{{"lines_dropped", 1}, {"surface_cells", 6}, {"surface_triangles", 6}}));
    EXPECT_EQ(err, "polyvol: " + path + ": 6 triangles kept as a surface, 1 line dropped\n");
}

TEST(SetAside, LoadMeshesCountsWhatItSetAside) {
    const std::vector<std::string> specs{fixture("tets_boundary41.msh")};
    ::testing::internal::CaptureStderr();
    const std::vector<MeshData> meshes = load_meshes(specs);
    ::testing::internal::GetCapturedStderr();
    ASSERT_EQ(meshes.size(), 1u);
    EXPECT_EQ(meshes[0].cells.size(), 2u);
    EXPECT_TRUE(meshes[0].set_aside.empty());  // taken by load_meshes
    EXPECT_EQ(meshes[0].read_counts.at("surface_triangles"), 6u);
    EXPECT_EQ(meshes[0].read_counts.at("lines_dropped"), 3u);
}

// ---- bad cells below volume still fail, naming the file and the line

TEST(SetAside, UnknownOrMiscountedCellNamesTheLine) {
    std::string text = text_of(fixture("tets_boundary.vtk"));
    // Line 29 is cell 3's type (a line of two points).
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    ASSERT_EQ(lines[28], "3");
    auto with_type = [&](const std::string& type, const std::string& name) {
        std::string out;
        for (std::size_t i = 0; i < lines.size(); ++i) out += (i == 28 ? type : lines[i]) + "\n";
        return test::write_file(name, out);
    };
    const std::string voxel = with_type("11", "voxel.vtk");
    test::expect_error_at([&] { load_scene(std::vector<std::string>{voxel}); }, voxel, Error::Where::line, 29,
                          "VTK cell type 11, which is no cell polyvol reads");
    const std::string short_triangle = with_type("5", "short_triangle.vtk");
    test::expect_error_at([&] { load_scene(std::vector<std::string>{short_triangle}); }, short_triangle,
                          Error::Where::line, 29, "cell 3 of VTK type 5 has 2 points, not 3");
}

TEST(SetAside, GmshSurfaceElementWithUnknownNodeNamesTheLine) {
    std::string text = text_of(fixture("tets_boundary22.msh"));
    const std::string from = "9 2 2 0 1 3 4 5\n", to = "9 2 2 0 1 3 4 55\n";
    ASSERT_NE(text.find(from), std::string::npos);
    text.replace(text.find(from), from.size(), to);
    const std::string path = test::write_file("unknown_node.msh", text);
    test::expect_error_at([&] { load_scene(std::vector<std::string>{path}); }, path, Error::Where::line, 22,
                          "element 9 uses node 55, which no $Nodes entry has");
}

TEST(SetAside, Gmsh41BinaryBlocksOfPointsLinesAndTriangles) {
    // The tets_boundary41.msh mesh in binary blocks (built byte by byte): points, lines,
    // triangles, tetrahedra; `tri_node` is the triangle block's last node.
    const auto file = [](std::uint64_t tri_node, std::size_t& node_at) {
        test::Bytes b;
        b.text("$MeshFormat\n4.1 1 8\n").put<std::int32_t>(1).text("\n$EndMeshFormat\n$Nodes\n");
        b.put_all<std::uint64_t>({1, 5, 1, 5}).put_all<std::int32_t>({3, 1, 0}).put<std::uint64_t>(5);
        b.put_all<std::uint64_t>({1, 2, 3, 4, 5});
        b.put_all<double>({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1});
        b.text("\n$EndNodes\n$Elements\n").put_all<std::uint64_t>({4, 13, 1, 13});
        b.put_all<std::int32_t>({0, 1, 15}).put<std::uint64_t>(2).put_all<std::uint64_t>({1, 1, 2, 5});
        b.put_all<std::int32_t>({1, 1, 1}).put<std::uint64_t>(3).put_all<std::uint64_t>({3, 1, 2, 4, 2, 3, 5, 1, 4});
        b.put_all<std::int32_t>({2, 1, 2}).put<std::uint64_t>(6);
        b.put_all<std::uint64_t>({6, 1, 3, 2, 7, 1, 2, 4, 8, 1, 4, 3, 9, 3, 4, 5, 10, 2, 5, 4, 11, 2, 3});
        node_at = b.b.size();
        b.put<std::uint64_t>(tri_node);
        b.put_all<std::int32_t>({3, 1, 4}).put<std::uint64_t>(2).put_all<std::uint64_t>({12, 1, 2, 3, 4, 13, 2, 3, 4, 5});
        b.text("\n$EndElements\n");
        return b.b;
    };
    std::size_t at = 0;
    const std::string path = test::write_file("b41_boundary.msh", file(5, at));
    std::string err;
    const Scene scene = load_noting(path, err);
    ASSERT_EQ(scene.size(), 1u);
    expect_two_tets(scene.grids()[0]);
    EXPECT_EQ(scene.grids()[0].read_counts, (ReadCounts{{"lines_dropped", 3}, {"points_dropped", 2},
                                                         {"surface_cells", 6}, {"surface_triangles", 6}}));
    ASSERT_EQ(scene.surfaces().size(), 1u);
    EXPECT_EQ(geometric(scene.surfaces()[0]), tets_boundary());
    EXPECT_EQ(err, "polyvol: " + path + ": 6 triangles kept as a surface, 3 lines and 2 points dropped\n");
    const std::string bad = test::write_file("b41_boundary_bad.msh", file(9, at));
    test::expect_error_at([&] { load_scene(std::vector<std::string>{bad}); }, bad, Error::Where::byte, at,
                          "element 11 uses node 9, which no $Nodes entry has");
}

// ---- linear cells that list their quadratic points

void expect_hex20_wedge15(const std::string& path) {
    std::string err;
    const Scene scene = load_noting(path, err);
    ASSERT_EQ(scene.size(), 1u);
    const Grid& g = scene.grids()[0];
    ASSERT_EQ(g.topology.n_cells(), 2u);
    EXPECT_EQ(g.topology.cell_type(CellHandle(0)), CellType::hexahedron);
    EXPECT_EQ(g.topology.cell_type(CellHandle(1)), CellType::wedge);
    EXPECT_DOUBLE_EQ(test::cell_volume(g, 0), 1.0);
    EXPECT_DOUBLE_EQ(test::cell_volume(g, 1), 0.5);
    const auto hex = g.topology.cell_vertices(CellHandle(0));
    EXPECT_EQ(std::vector<Index>(hex.begin(), hex.end()), (std::vector<Index>{0, 1, 2, 3, 4, 5, 6, 7}));
    const auto wedge = g.topology.cell_vertices(CellHandle(1));
    EXPECT_EQ(std::vector<Index>(wedge.begin(), wedge.end()), (std::vector<Index>{20, 21, 22, 23, 24, 25}));
    EXPECT_EQ(g.n_vertices(), 35u);  // the mid-edge points stay, used by no cell
    EXPECT_EQ(g.cell_properties.get<std::int32_t>("block"), (std::vector<std::int32_t>{7, 8}));
    EXPECT_EQ(g.read_counts, (ReadCounts{{"cells_read_by_corners", 2}, {"surface_cells", 1}, {"surface_triangles", 2}}));
    ASSERT_EQ(scene.surfaces().size(), 1u);
    EXPECT_EQ(scene.surfaces()[0].triangles.size(), 2u);
    EXPECT_DOUBLE_EQ(scene.surfaces()[0].area(), 1.0);
    EXPECT_EQ(err, "polyvol: " + path +
                       ": 1 hexahedron lists 20 points: read by its 8 corners; 1 wedge lists 15 points: read by its 6 "
                       "corners (the other points stay, used by no cell)\n"
                       "polyvol: " + path +
                       ": 2 triangles (of 1 surface cell) kept as a surface; their cell field values are not kept\n");
}

TEST(SetAside, LinearCellsListingQuadraticPointsVtk) { expect_hex20_wedge15(fixture("hex20_wedge15.vtk")); }
TEST(SetAside, LinearCellsListingQuadraticPointsVtu) { expect_hex20_wedge15(fixture("hex20_wedge15.vtu")); }

TEST(SetAside, LinearCellWithOtherExtraPointsIsStillAnError) {
    // A tetrahedron listing 5 points is no higher-order variant: refused as before.
    const std::string path = test::write_file("tet5.vtk", R"(# vtk DataFile Version 4.2
t
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 5 float
0 0 0 1 0 0 0 1 0 0 0 1 1 1 1
CELLS 1 6
5 0 1 2 3 4
CELL_TYPES 1
10
)");
    test::expect_error_at([&] { load_scene(std::vector<std::string>{path}); }, path, Error::Where::line, 10,
                          "cell 0 of VTK type 10 has 5 points, not 4");
}

}  // namespace
