// SPDX-License-Identifier: MIT
// Inputs of `polyvol tetrahedralize` other than grids: surfaces through OpenMesh (hand-written
// OFF, OBJ, STL, PLY), a grid's boundary surface, and point sets (CSV, TetGen .node).
#include <gtest/gtest.h>

#include <cstring>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>

#include <glm/geometric.hpp>

#include "error_of.hpp"
#include "polyvol/convert/csv_points.hpp"
#include "polyvol/convert/surface_io.hpp"

using namespace polyvol;

namespace {

class Files : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = std::filesystem::temp_directory_path() /
               ("polyvol-surface-" + std::to_string(::getpid()) + "-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    std::string write(const std::string& name, const std::string& text) {
        const auto p = dir_ / name;
        std::ofstream(p, std::ios::binary) << text;
        return p.string();
    }
    std::string path(const std::string& name) const { return (dir_ / name).string(); }

    std::filesystem::path dir_;
};

/// Volume enclosed by a closed surface, by the divergence theorem: positive when outward.
double enclosed_volume(const Surface& s) {
    double v = 0;
    for (const auto& t : s.triangles)
        v += glm::dot(s.positions[t[0]], glm::cross(s.positions[t[1]], s.positions[t[2]])) / 6.0;
    return v;
}


const char* cube_off =
    "OFF\n"
    "8 6 12\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
    "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 3 7 6 2\n4 0 4 7 3\n4 1 2 6 5\n";

const char* tet_stl =
    "solid tet\n"
    "facet normal 0 0 -1\n outer loop\n  vertex 0 0 0\n  vertex 0 1 0\n  vertex 1 0 0\n endloop\nendfacet\n"
    "facet normal 0 -1 0\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 0 1\n endloop\nendfacet\n"
    "facet normal -1 0 0\n outer loop\n  vertex 0 0 0\n  vertex 0 0 1\n  vertex 0 1 0\n endloop\nendfacet\n"
    "facet normal 1 1 1\n outer loop\n  vertex 1 0 0\n  vertex 0 1 0\n  vertex 0 0 1\n endloop\nendfacet\n"
    "endsolid tet\n";

}  // namespace

// ---- reading ----

TEST_F(Files, OffQuadsBecomeTwoTrianglesEach) {
    const Surface s = read_surface(write("cube.off", cube_off));
    EXPECT_EQ(s.positions.size(), 8u);
    EXPECT_EQ(s.triangles.size(), 12u);
    EXPECT_DOUBLE_EQ(s.area(), 6.0);
    EXPECT_DOUBLE_EQ(enclosed_volume(s), 1.0);
    // Quads are cut along the diagonal through their smallest vertex: 0-2 on the bottom.
    EXPECT_EQ(s.triangles[0], (std::array<Index, 3>{0, 3, 2}));
    EXPECT_EQ(s.triangles[1], (std::array<Index, 3>{0, 2, 1}));
    // The top (4 5 6 7): from 4.
    EXPECT_EQ(s.triangles[2], (std::array<Index, 3>{4, 5, 6}));
}

TEST_F(Files, ObjTrianglesWithTextureAndNormalIndices) {
    const std::string obj =
        "# a tetrahedron\n"
        "v 0 0 0\nv 2 0 0\nv 0 2 0\nv 0 0 2\n"
        "vt 0 0\nvn 0 0 1\n"
        "f 1/1/1 3/1/1 2/1/1\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    const Surface s = read_surface(write("tet.obj", obj));
    EXPECT_EQ(s.positions.size(), 4u);
    EXPECT_EQ(s.triangles.size(), 4u);
    EXPECT_NEAR(enclosed_volume(s), 8.0 / 6.0, 1e-15);
    EXPECT_EQ(s.positions[1], glm::dvec3(2, 0, 0));
}

TEST_F(Files, AsciiStlMergesRepeatedCorners) {
    const Surface s = read_surface(write("tet.stl", tet_stl));
    EXPECT_EQ(s.positions.size(), 4u);
    EXPECT_EQ(s.triangles.size(), 4u);
    EXPECT_NEAR(enclosed_volume(s), 1.0 / 6.0, 1e-15);
    EXPECT_NEAR(s.area(), 1.5 + std::sqrt(3.0) / 2.0, 1e-15);
}

TEST_F(Files, AsciiPly) {
    const std::string ply =
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
        "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
        "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
    const Surface s = read_surface(write("tet.ply", ply));
    EXPECT_EQ(s.positions.size(), 4u);
    EXPECT_EQ(s.triangles.size(), 4u);
    EXPECT_NEAR(enclosed_volume(s), 1.0 / 6.0, 1e-7);
}

TEST_F(Files, ReadErrorsNameTheFile) {
    const std::string missing = path("missing.off");
    std::string e = error_of([&] { read_surface(missing); });
    EXPECT_NE(e.find(missing), std::string::npos) << e;
    const std::string bad = write("bad.off", "OFF\n3 1 0\n0 0 0\n1 0\n");
    e = error_of([&] { read_surface(bad); });
    EXPECT_NE(e.find(bad), std::string::npos) << e;
    const std::string txt = write("cube.txt", cube_off);
    e = error_of([&] { read_surface(txt); });
    EXPECT_NE(e.find("not a surface file"), std::string::npos) << e;
}

TEST_F(Files, OffSurfaceOrTetrahedra) {
    EXPECT_TRUE(is_surface_off(write("cube.off", cube_off)));
    EXPECT_FALSE(is_surface_off(write("tets.off", "4 1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0 1 2 3\n")));
    EXPECT_FALSE(is_surface_off(write("toff.off", "TOFF\n4 1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0 1 2 3\n")));
    EXPECT_TRUE(is_surface_off(write("oneline.off", "OFF 4 4 6\n")));
    EXPECT_TRUE(has_surface_extension("a/b/C.STL"));
    EXPECT_FALSE(has_surface_extension("a.vtk"));
}

// ---- writing ----

TEST_F(Files, WriteAndReadBackEveryFormat) {
    const Surface cube = read_surface(write("cube.off", cube_off));
    for (const char* name : {"out.off", "out.obj", "out.ply", "out.stl"})
        for (bool binary : {false, true}) {
            if (binary && std::string(name) != "out.stl" && std::string(name) != "out.ply") continue;
            write_surface(path(name), cube.positions, cube.triangles, binary);
            const Surface back = read_surface(path(name));
            EXPECT_EQ(back.positions.size(), 8u) << name << binary;
            EXPECT_EQ(back.triangles.size(), 12u) << name << binary;
            EXPECT_NEAR(back.area(), 6.0, 1e-12) << name << binary;
            EXPECT_NEAR(enclosed_volume(back), 1.0, 1e-12) << name << binary;
        }
    // OpenMesh reads coordinates as float: what comes back is the float nearest each value.
    std::vector<glm::dvec3> p = {{0.1, 0.2, 0.3}, {1.0 / 3.0, 0, 0}, {0, 1e-17, 0}, {0, 0, 1}};
    std::vector<std::array<Index, 3>> t = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    write_surface(path("exact.off"), p, t);
    const auto back = read_surface(path("exact.off")).positions;
    ASSERT_EQ(back.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i)
        for (int c = 0; c < 3; ++c) EXPECT_EQ(back[i][c], double(float(p[i][c]))) << i << " " << c;
}

TEST_F(Files, WriteErrors) {
    const std::vector<glm::dvec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    const std::vector<std::array<Index, 3>> out_of_range = {{0, 1, 5}};
    EXPECT_NE(error_of([&] { write_surface(path("a.off"), p, out_of_range); }).find("has vertex 5"), std::string::npos);
    EXPECT_THROW(write_surface(path("a.vtk"), p, {}), Error);
    EXPECT_THROW(write_surface(path("no/such/dir/a.off"), p, {}), Error);
    EXPECT_FALSE(std::filesystem::exists(path("a.off")));
}

// ---- boundary surfaces ----

TEST(BoundarySurface, BlockOfEightUnitCellsIsOutward) {
    std::vector<glm::dvec3> p;
    for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 3; ++i) p.push_back({double(i), double(j), double(k)});
    const Grid block = make_curvilinear_grid("block", {3, 3, 3}, std::move(p));
    const Surface s = boundary_surface(block);
    EXPECT_EQ(s.triangles.size(), 48u);
    EXPECT_EQ(s.positions.size(), 26u);  // every vertex but the centre
    EXPECT_DOUBLE_EQ(s.area(), 24.0);
    EXPECT_DOUBLE_EQ(enclosed_volume(s), 8.0);  // outward
    for (const auto& t : s.triangles) {  // each triangle's normal points away from the centre
        const glm::dvec3 n = glm::cross(s.positions[t[1]] - s.positions[t[0]], s.positions[t[2]] - s.positions[t[0]]);
        EXPECT_GT(glm::dot(n, s.positions[t[0]] + s.positions[t[1]] + s.positions[t[2]] - 3.0 * glm::dvec3(1.0)), 0.0);
    }
}

TEST(BoundarySurface, TetrahedronAndMixedCells) {
    CellArrays cells;
    cells.add(CellType::tetrahedron, {0, 1, 2, 3});
    const Grid tet("tet", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, std::move(cells));
    const Surface s = boundary_surface(tet);
    EXPECT_EQ(s.triangles.size(), 4u);
    EXPECT_NEAR(enclosed_volume(s), 1.0 / 6.0, 1e-16);
}

/// A unit hexahedron at x = x0, with its own eight points.
Grid unit_hex(const std::string& name, double x0) {
    CellArrays cells;
    cells.add(CellType::hexahedron, {0, 1, 2, 3, 4, 5, 6, 7});
    return Grid(name,
                {{x0, 0, 0}, {x0 + 1, 0, 0}, {x0 + 1, 1, 0}, {x0, 1, 0}, {x0, 0, 1}, {x0 + 1, 0, 1}, {x0 + 1, 1, 1}, {x0, 1, 1}},
                std::move(cells));
}

TEST(BoundarySurface, BlocksWithRepeatedInterfacePointsMergeIntoOneClosedSurface) {
    const std::vector<Grid> blocks{unit_hex("left", 0), unit_hex("right", 1)};
    BoundaryMerge merge;
    const Surface s = boundary_surface(blocks, &merge);
    EXPECT_EQ(merge.points, 4u);  // the interface's four points, once in each block
    EXPECT_EQ(merge.faces, 2u);   // the interface quad from each side
    EXPECT_EQ(merge.collapsed, 0u);
    EXPECT_EQ(s.positions.size(), 12u);
    EXPECT_EQ(s.triangles.size(), 20u);
    EXPECT_DOUBLE_EQ(s.area(), 10.0);
    EXPECT_DOUBLE_EQ(enclosed_volume(s), 2.0);
    // Closed and manifold: every edge in exactly two triangles, once each way.
    std::map<std::pair<Index, Index>, int> edges;
    for (const auto& t : s.triangles)
        for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
    for (const auto& [e, n] : edges) {
        EXPECT_EQ(n, 1);
        EXPECT_EQ(edges.count({e.second, e.first}), 1u);
    }
    // One grid alone is unchanged by merging: nothing coincides.
    BoundaryMerge none;
    EXPECT_EQ(boundary_surface(std::span<const Grid>(&blocks[0], 1), &none).triangles.size(), 12u);
    EXPECT_EQ(none.points, 0u);
}

TEST(BoundarySurface, CollapsedEdgeLosesItsFlatFaces) {
    // A hexahedron whose top edge 6-7 collapsed onto 5-4 (a wedge written as a hexahedron,
    // as grids with a singular line are): the face 4-5-6-7 has no area left.
    CellArrays cells;
    cells.add(CellType::hexahedron, {0, 1, 2, 3, 4, 5, 6, 7});
    const Grid g("wedge-as-hex", {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 1}, {0, 0, 1}},
                 std::move(cells));
    BoundaryMerge merge;
    const Surface s = boundary_surface(std::span<const Grid>(&g, 1), &merge);
    EXPECT_EQ(merge.points, 2u);
    EXPECT_EQ(merge.collapsed, 1u);  // the top quad; the side quads 1-2-6-5 and 0-4-7-3 became triangles
    EXPECT_EQ(s.positions.size(), 6u);
    EXPECT_EQ(s.triangles.size(), 8u);
    EXPECT_DOUBLE_EQ(enclosed_volume(s), 0.5);
}

TEST_F(Files, NonManifoldSurfaceIsReadAndCounted) {
    // Three triangles on the edge 0-1, and a face with a repeated corner.
    const std::string off = write("fan.off", "OFF\n5 4 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n"
                                             "3 0 1 2\n3 1 0 3\n3 0 1 4\n3 2 2 4\n");
    ::testing::internal::CaptureStderr();
    const Surface s = read_surface(off);
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_EQ(s.triangles.size(), 3u);
    EXPECT_EQ(s.positions.size(), 8u);  // the third face with its own copies of its three corners
    EXPECT_EQ(s.read_counts, (ReadCounts{{"complex_edges", 1}, {"complex_vertices", 0}, {"faces_dropped", 1},
                                          {"faces_kept_apart", 1}}));
    EXPECT_EQ(err, "polyvol: " + off +
                       ": not a manifold surface: 1 face at a complex edge kept apart, with copies of their corners; 1 face "
                       "with a repeated or invalid corner dropped\n");
}

// ---- point sets ----

TEST_F(Files, CsvPointsWithValues) {
    const std::string csv =
        "X, y ,Z,density,t\r\n"
        "0,0,0,1.5,-2\r\n"
        "\n"
        "# a comment\n"
        "1, 2.5 ,3e2,+4,nan\n"
        "-1,-2,-3,0.1,inf\n";
    const PointSet s = read_csv_points(write("p.csv", csv));
    ASSERT_EQ(s.positions.size(), 3u);
    EXPECT_EQ(s.names, (std::vector<std::string>{"density", "t"}));
    EXPECT_EQ(s.positions[1], glm::dvec3(1, 2.5, 300));
    EXPECT_EQ(s.values[0], (std::vector<double>{1.5, 4, 0.1}));
    EXPECT_TRUE(std::isnan(s.values[1][1]));
    EXPECT_TRUE(std::isinf(s.values[1][2]));
    const auto views = s.scalars();
    EXPECT_EQ(views[1].name, "t");
    EXPECT_EQ(views[0].values.size(), 3u);
}

TEST_F(Files, CsvErrorsHaveLineNumbers) {
    std::string e = error_of([&] { read_csv_points(write("a.csv", "x,y,z,v\n0,0,0,1\n0,0,0\n")); });
    EXPECT_NE(e.find(": line 3: expected 4 fields, found 3"), std::string::npos) << e;
    e = error_of([&] { read_csv_points(write("b.csv", "x,y,z\n\n1,2,abc\n")); });
    EXPECT_NE(e.find(": line 3: field 3 is not a number: 'abc'"), std::string::npos) << e;
    e = error_of([&] { read_csv_points(write("c.csv", "a,b,c\n")); });
    EXPECT_NE(e.find(": line 1: the header must start with x,y,z"), std::string::npos) << e;
    e = error_of([&] { read_csv_points(write("d.csv", "x,y,z,v,v\n")); });
    EXPECT_NE(e.find("appears twice"), std::string::npos) << e;
    e = error_of([&] { read_csv_points(write("e.csv", "")); });
    EXPECT_NE(e.find("no header"), std::string::npos) << e;
}

TEST_F(Files, NodePoints) {
    const std::string node =
        "# polyvol attributes: rho(d) u(v)\n"
        "3 3 4 1\n"
        "1 0 0 0  1 2 3 4  7\n"
        "2 1 0 0  5 6 7 8  0\n"
        "3 0 1 0  9 10 11 12  0  # last\n";
    const PointSet s = read_node_points(write("p.node", node));
    ASSERT_EQ(s.positions.size(), 3u);
    EXPECT_EQ(s.names, (std::vector<std::string>{"rho", "u_x", "u_y", "u_z"}));
    EXPECT_EQ(s.values[3], (std::vector<double>{4, 8, 12}));
    EXPECT_EQ(s.positions[2], glm::dvec3(0, 1, 0));
    const std::string plain = write("q.node", "2 3 1 0\n0 0 0 0 5\n1 1 1 1 6\n");
    EXPECT_EQ(read_node_points(plain).names, (std::vector<std::string>{"attribute_0"}));
    std::string e = error_of([&] { read_node_points(write("r.node", "3 3 0 0\n1 0 0 0\n2 1 0\n")); });
    EXPECT_NE(e.find(": line 3:"), std::string::npos) << e;
    e = error_of([&] { read_node_points(write("s.node", "3 3 0 0\n1 0 0 0\n")); });
    EXPECT_NE(e.find("after 1 of 3 points"), std::string::npos) << e;
}

TEST(GridPoints, RepeatedPointsMergeToTheFirst) {
    PointSet s;
    s.positions = {{0, 0, 0}, {1, 0, 0}, {0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 0}};
    s.names = {"v"};
    s.values = {{10, 11, 12, 13, 14, 15}};
    EXPECT_EQ(merge_repeated_points(s), 3u);
    EXPECT_EQ(s.positions, (std::vector<glm::dvec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
    EXPECT_EQ(s.values[0], (std::vector<double>{10, 11, 13}));
    EXPECT_EQ(merge_repeated_points(s), 0u);
}

TEST(GridPoints, DoubleAndVectorFields) {
    CellArrays cells;
    cells.add(CellType::tetrahedron, {0, 1, 2, 3});
    Grid g("tet", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, std::move(cells));
    g.vertex_properties.add("p", std::vector<double>{1, 2, 3, 4});
    g.vertex_properties.add("v", std::vector<glm::dvec3>{{1, 2, 3}, {4, 5, 6}, {7, 8, 9}, {0, 0, 0}});
    g.vertex_properties.add("id", std::vector<std::int32_t>{1, 2, 3, 4});
    const PointSet s = grid_points(g);
    EXPECT_EQ(s.names, (std::vector<std::string>{"p", "v_x", "v_y", "v_z"}));
    EXPECT_EQ(s.values[2], (std::vector<double>{2, 5, 8, 0}));
    EXPECT_EQ(s.positions.size(), 4u);
}

// ---- cut files: errors at their line or byte (issue 19) ----

TEST_F(Files, BigEndianPlyReadsAndACutOneNamesTheFace) {
    // A tetrahedron in binary_big_endian PLY, face lists with a uchar count (the count's
    // bytes are read most significant first): the whole file reads; cut inside its last face's count, the
    // error names that face and the byte it starts at.
    const std::string header = "ply\nformat binary_big_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                               "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
    std::string body;
    const auto put = [&body](auto v) {
        unsigned char b[sizeof v];
        std::memcpy(b, &v, sizeof v);
        for (std::size_t i = sizeof v; i-- > 0;) body.push_back(static_cast<char>(b[i]));  // big-endian on this machine
    };
    for (const float p : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f}) put(p);
    for (const auto& t : {std::array<int, 3>{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}}) {
        put(std::uint8_t{3});
        for (int v : t) put(std::int32_t{v});
    }
    const Surface s = read_surface(write("be.ply", header + body));
    EXPECT_EQ(s.positions.size(), 4u);
    EXPECT_EQ(s.triangles.size(), 4u);
    EXPECT_EQ(s.positions[3], glm::dvec3(0, 0, 1));
    const std::string cut = write("be_cut.ply", header + body.substr(0, body.size() - 12));  // face 3's count, no index
    try {
        read_surface(cut);
        FAIL() << "a cut file read";
    } catch (const Error& e) {
        EXPECT_EQ(e.where(), Error::Where::byte);
        EXPECT_EQ(e.position(), header.size() + 48u + 3u * 13u) << e.what();
        EXPECT_NE(e.message().find("file ends inside face 3 of 4"), std::string::npos) << e.what();
    }
}

TEST_F(Files, CutSurfaceFilesAreErrorsWhereTheyEnd) {
    const Surface cube = read_surface(write("cube.off", cube_off));
    const auto cut = [&](const std::string& name, bool binary, std::size_t drop) {
        write_surface(path(name), cube.positions, cube.triangles, binary);
        std::ifstream in(path(name), std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        bytes.resize(bytes.size() - drop);
        return std::pair{write("cut_" + name, bytes), bytes};
    };
    const auto error = [](const std::string& file) -> Error {
        try {
            read_surface(file);
        } catch (const Error& e) {
            return e;
        }
        return Error("(no error)");
    };
    // Binary STL: 84 header bytes and 50 a triangle; 10 bytes short is triangle 11 of 12 cut.
    {
        const auto [file, bytes] = cut("b.stl", true, 10);
        const Error e = error(file);
        EXPECT_EQ(e.file(), file);
        EXPECT_EQ(e.where(), Error::Where::byte);
        EXPECT_EQ(e.position(), 84u + 50u * 11u);
        EXPECT_NE(e.message().find("file ends inside triangle 11 of the 12 its header counts"), std::string::npos) << e.what();
    }
    // ASCII STL cut inside a facet: the line of the last thing read, which facet it is.
    {
        write_surface(path("a.stl"), cube.positions, cube.triangles, false);
        std::ifstream in(path("a.stl"), std::ios::binary);
        std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        std::size_t at = 0;
        for (int k = 0; k < 4; ++k) at = text.find("endloop", at + 1);  // the 4th facet's (facet 3)
        text.resize(at);
        const std::string file = write("cut_a.stl", text);
        const Error e = error(file);
        EXPECT_EQ(e.where(), Error::Where::line);
        const auto last = text.find_last_not_of(" \t\r\n");  // the last vertex line of facet 3
        const auto line = 1 + static_cast<std::uint64_t>(std::count(text.begin(), text.begin() + std::ptrdiff_t(last), '\n'));
        EXPECT_EQ(e.position(), line) << e.what();
        EXPECT_NE(e.message().find("file ends inside facet 3, before its 'endloop'"), std::string::npos) << e.what();
        // Without its 'endsolid' only: every facet read, then the end is missing.
        const std::string whole = [&] {
            std::ifstream f(path("a.stl"), std::ios::binary);
            return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
        }();
        const Error e2 = error(write("noend.stl", whole.substr(0, whole.find("endsolid"))));
        EXPECT_NE(e2.message().find("file ends after 12 facets, before 'endsolid'"), std::string::npos) << e2.what();
    }
    // PLY: binary cut at its last face (4 bytes short: the face's list is cut), ASCII
    // without its last line.
    {
        const auto [file, bytes] = cut("b.ply", true, 4);
        const Error e = error(file);
        EXPECT_EQ(e.where(), Error::Where::byte);
        EXPECT_NE(e.message().find("file ends inside face 11 of 12"), std::string::npos) << e.what();
        // The face starts where the file's last 1 + 3 * 4 bytes (uchar count, int ids) did.
        EXPECT_EQ(e.position(), bytes.size() + 4 - 13) << e.what();
    }
    {
        write_surface(path("a.ply"), cube.positions, cube.triangles, false);
        std::ifstream in(path("a.ply"), std::ios::binary);
        std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        while (!text.empty() && text.back() == '\n') text.pop_back();
        text.resize(text.rfind('\n') + 1);  // the last face's line gone
        const Error e = error(write("cut_a.ply", text));
        EXPECT_EQ(e.where(), Error::Where::line);
        EXPECT_EQ(e.position(), static_cast<std::uint64_t>(std::count(text.begin(), text.end(), '\n'))) << e.what();
        EXPECT_NE(e.message().find("file ends inside face 11 of 12"), std::string::npos) << e.what();
    }
}

