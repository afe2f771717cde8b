// SPDX-License-Identifier: MIT
// VTK legacy files: hand-written fixtures in the format's syntax, a hand-built binary file,
// errors with their position, and round trips.
#include <gtest/gtest.h>

#include "polyvol/convert/scene_io.hpp"
#include "polyvol/convert/vtk_legacy.hpp"
#include "polyvol/mesh/cell_volume.hpp"
#include "test_format_util.hpp"

namespace {

using namespace polyvol;
using test::expect_error_at;
using test::write_file;

// One cell of each type, in VTK's own vertex order, with cell and point data and FIELD data.
const char* four_cells = R"(# vtk DataFile Version 3.0
four cells written by hand
ASCII
DATASET UNSTRUCTURED_GRID
FIELD FieldData 1
TIME 1 1 double
2.5
POINTS 23 float
0 0 0  1 0 0  0 1 0  0 0 1
2 0 0  3 0 0  3 1 0  2 1 0  2 0 1  3 0 1  3 1 1  2 1 1
4 0 0  4 1 0  5 0 0  4 0 1  4 1 1  5 0 1
6 0 0  7 0 0  7 1 0  6 1 0  6.5 0.5 1
CELLS 4 27
4 0 1 2 3
8 4 5 6 7 8 9 10 11
6 12 13 14 15 16 17
5 18 19 20 21 22
CELL_TYPES 4
10
12
13
14
CELL_DATA 4
SCALARS material int 1
LOOKUP_TABLE default
3 1 4 1
FIELD more 1
heat%20flux 1 4 double
0.25 -1.5e-3 7 1e300
POINT_DATA 23
SCALARS density double
LOOKUP_TABLE default
0 0.5 1 1.5 2 2.5 3 3.5 4 4.5 5 5.5 6 6.5 7 7.5 8 8.5 9 9.5 10 10.5 11
)";

TEST(VtkLegacy, AsciiEveryCellType) {
    const std::string path = write_file("four_cells.vtk", four_cells);
    const Grid g = read_vtk_legacy(path);
    EXPECT_EQ(g.name, "four_cells");
    ASSERT_EQ(g.n_vertices(), 23u);
    ASSERT_EQ(g.topology.n_cells(), 4u);
    EXPECT_EQ(g.topology.cell_type(CellHandle(0)), CellType::tetrahedron);
    EXPECT_EQ(g.topology.cell_type(CellHandle(1)), CellType::hexahedron);
    EXPECT_EQ(g.topology.cell_type(CellHandle(2)), CellType::wedge);
    EXPECT_EQ(g.topology.cell_type(CellHandle(3)), CellType::pyramid);
    const auto wedge = g.topology.cell_vertices(CellHandle(2));
    EXPECT_EQ(std::vector<Index>(wedge.begin(), wedge.end()), (std::vector<Index>{12, 13, 14, 15, 16, 17}));
    EXPECT_EQ(g.positions[22], glm::dvec3(6.5, 0.5, 1));
    test::expect_positive_volumes(g);
    EXPECT_DOUBLE_EQ(test::cell_volume(g, 0), 1.0 / 6);
    EXPECT_DOUBLE_EQ(test::cell_volume(g, 1), 1.0);
    EXPECT_DOUBLE_EQ(test::cell_volume(g, 2), 0.5);
    EXPECT_DOUBLE_EQ(test::cell_volume(g, 3), 1.0 / 3);
    EXPECT_EQ(g.cell_properties.get<std::int32_t>("material"), (std::vector<std::int32_t>{3, 1, 4, 1}));
    EXPECT_EQ(g.cell_properties.get<double>("heat flux"), (std::vector<double>{0.25, -1.5e-3, 7, 1e300}));
    const auto& density = g.vertex_properties.get<double>("density");
    ASSERT_EQ(density.size(), 23u);
    for (std::size_t i = 0; i < 23; ++i) EXPECT_EQ(density[i], 0.5 * double(i));
    EXPECT_EQ(g.attributes.at("TIME"), 2.5);
}

// Version 5.1 (VTK 9's default): OFFSETS and CONNECTIVITY arrays; a quadratic tetrahedron.
TEST(VtkLegacy, Version51OffsetsAndQuadratic) {
    const std::string path = write_file("v51.vtk", R"(# vtk DataFile Version 5.1
vtk output
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 10 double
0 0 0 1 0 0 0 1 0 0 0 1
0.5 0 0 0.5 0.5 0 0 0.5 0 0 0 0.5 0.5 0 0.5 0 0.5 0.5
METADATA
INFORMATION 0

CELLS 2 10
OFFSETS vtktypeint64
0 10
CONNECTIVITY vtktypeint64
0 1 2 3 4 5 6 7 8 9
CELL_TYPES 1
24
)");
    const Grid g = read_vtk_legacy(path);
    ASSERT_EQ(g.topology.n_cells(), 1u);
    EXPECT_EQ(g.topology.cell_type(CellHandle(0)), CellType::tetrahedron);
    const auto v = g.topology.cell_vertices(CellHandle(0));
    EXPECT_EQ(std::vector<Index>(v.begin(), v.end()), (std::vector<Index>{0, 1, 2, 3}));
    EXPECT_EQ(g.n_vertices(), 10u);  // mid-edge nodes stay as (unused) vertices
}

// Version 5.1 with a polyhedron: VTK 9's vtkUnstructuredGridWriter (WriteCellsAndFaces)
// writes a polyhedron's face stream (n_faces, then per face n and its ids) as the cell's
// range of CONNECTIVITY; there are no separate face sections in legacy files. A
// tetrahedron, then a unit cube as one polyhedron with outward faces.
const char* v51_polyhedron = R"(# vtk DataFile Version 5.1
vtk output
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 12 float
0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1
2 0 0 3 0 0 2 1 0 2 0 1
CELLS 3 35
OFFSETS vtktypeint64
0 4 35
CONNECTIVITY vtktypeint64
8 9 10 11
6 4 0 3 2 1 4 4 5 6 7 4 0 1 5 4 4 1 2 6 5 4 2 3 7 6 4 3 0 4 7
CELL_TYPES 2
10
42

POINT_DATA 12
SCALARS p double 1
LOOKUP_TABLE default
0 1 2 3 4 5 6 7 8 9 10 11
)";

void expect_tet_and_cube(const Grid& g) {
    ASSERT_EQ(g.n_vertices(), 12u);
    ASSERT_EQ(g.topology.n_cells(), 2u);
    EXPECT_EQ(g.topology.cell_type(CellHandle(0)), CellType::tetrahedron);
    EXPECT_EQ(g.topology.cell_type(CellHandle(1)), CellType::polyhedron);
    EXPECT_EQ(g.topology.n_faces(), 10u);  // 4 + 6, none shared
    const auto& cells = g.topology.cells();
    EXPECT_EQ(cells.polyhedron_face_count, (std::vector<Index>{6}));
    EXPECT_EQ(cells.polyhedron_faces.values(),
              (std::vector<Index>{0, 3, 2, 1, 4, 5, 6, 7, 0, 1, 5, 4, 1, 2, 6, 5, 2, 3, 7, 6, 3, 0, 4, 7}));
    const auto cube = g.topology.cell_vertices(CellHandle(1));
    std::vector<Index> cv(cube.begin(), cube.end());
    std::sort(cv.begin(), cv.end());
    EXPECT_EQ(cv, (std::vector<Index>{0, 1, 2, 3, 4, 5, 6, 7}));
    EXPECT_NEAR(cell_volume(g, CellHandle(0)), 1.0 / 6, 1e-12);
    EXPECT_NEAR(cell_volume(g, CellHandle(1)), 1.0, 1e-12);
    const CellVolumeCheck check = check_cell_volumes(g);
    EXPECT_EQ(check.positive, 2u);
    const auto& p = g.vertex_properties.get<double>("p");
    ASSERT_EQ(p.size(), 12u);
    for (std::size_t i = 0; i < 12; ++i) EXPECT_EQ(p[i], double(i));
}

TEST(VtkLegacy, Version51PolyhedronAscii) {
    const std::string path = write_file("v51_poly.vtk", v51_polyhedron);
    expect_tet_and_cube(read_vtk_legacy(path));
}

// The same file in BINARY, byte by byte: big-endian int64 offsets and connectivity.
test::Bytes v51_polyhedron_binary(const std::vector<std::int64_t>& conn, std::size_t* conn_at = nullptr) {
    test::Bytes b;
    b.endian = Endian::big;
    b.text("# vtk DataFile Version 5.1\nvtk output\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 12 float\n");
    b.put_all<float>({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1});
    b.put_all<float>({2, 0, 0, 3, 0, 0, 2, 1, 0, 2, 0, 1});
    b.text("\nCELLS 3 " + std::to_string(conn.size()) + "\nOFFSETS vtktypeint64\n");
    b.put_all<std::int64_t>({0, 4, std::int64_t(conn.size())});
    b.text("\nCONNECTIVITY vtktypeint64\n");
    if (conn_at) *conn_at = b.b.size();
    for (std::int64_t v : conn) b.put(v);
    b.text("\nCELL_TYPES 2\n").put_all<std::int32_t>({10, 42});
    b.text("\nPOINT_DATA 12\nSCALARS p double 1\nLOOKUP_TABLE default\n");
    for (int i = 0; i < 12; ++i) b.put(double(i));
    b.text("\n");
    return b;
}

const std::vector<std::int64_t> tet_cube_conn{8, 9, 10, 11, 6, 4, 0, 3, 2, 1, 4, 4, 5, 6, 7, 4, 0, 1,
                                              5, 4, 4, 1, 2, 6, 5, 4, 2, 3, 7, 6, 4, 3, 0, 4, 7};

TEST(VtkLegacy, Version51PolyhedronBinary) {
    const std::string path = write_file("v51_poly_bin.vtk", v51_polyhedron_binary(tet_cube_conn).b);
    expect_tet_and_cube(read_vtk_legacy(path));
}

TEST(VtkLegacy, Version51PolyhedronErrors) {
    const auto ascii = [](const std::string& from, const std::string& to) {
        std::string s = v51_polyhedron;
        const std::size_t at = s.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        s.replace(at, from.size(), to);
        return s;
    };
    {  // the last face claims 5 points where 4 follow: line 13 holds the cube's face stream
        const std::string p = write_file("v51_e1.vtk", ascii("4 3 0 4 7\n", "5 3 0 4 7\n"));
        expect_error_at([&] { read_vtk_legacy(p); }, p, Error::Where::line, 13, "face 5 claims 5 points");
    }
    {  // a face stream shorter than its cell's offsets say
        const std::string p = write_file("v51_e2.vtk", ascii("4 3 0 4 7\n", "3 3 0 4 7\n"));
        expect_error_at([&] { read_vtk_legacy(p); }, p, Error::Where::line, 13, "faces use 30 of its 31 entries");
    }
    {  // 7 faces announced, 6 given
        const std::string p = write_file("v51_e3.vtk", ascii("\n6 4 0 3", "\n7 4 0 3"));
        expect_error_at([&] { read_vtk_legacy(p); }, p, Error::Where::line, 13, "ends before its face 6 of 7");
    }
    {  // more faces announced than 31 entries can hold
        const std::string p = write_file("v51_e3b.vtk", ascii("\n6 4 0 3", "\n8 4 0 3"));
        expect_error_at([&] { read_vtk_legacy(p); }, p, Error::Where::line, 13, "claims 8 faces");
    }
    {  // offsets out of order, on line 10
        const std::string p = write_file("v51_e4.vtk", ascii("0 4 35\n", "0 36 35\n"));
        expect_error_at([&] { read_vtk_legacy(p); }, p, Error::Where::line, 10, "cell offset 1 (36)");
    }
    {  // the last offset short of the connectivity
        std::string s = ascii("CELLS 3 35", "CELLS 3 36");
        s.replace(s.find("4 3 0 4 7\n"), 10, "4 3 0 4 7 0\n");
        const std::string p = write_file("v51_e5.vtk", s);
        expect_error_at([&] { read_vtk_legacy(p); }, p, Error::Where::line, 10, "last cell offset (35)");
    }
    {  // binary: the byte offset of the bad face count (entry 30: the last face's count)
        std::vector<std::int64_t> conn = tet_cube_conn;
        conn[30] = 9;
        std::size_t at = 0;
        const test::Bytes b = v51_polyhedron_binary(conn, &at);
        const std::string p = write_file("v51_e6.vtk", b.b);
        expect_error_at([&] { read_vtk_legacy(p); }, p, Error::Where::byte, at + 30 * 8, "face 5 claims 9 points");
    }
    {  // binary: a point id past the points
        std::vector<std::int64_t> conn = tet_cube_conn;
        conn[33] = 12;
        std::size_t at = 0;
        const std::string p = write_file("v51_e7.vtk", v51_polyhedron_binary(conn, &at).b);
        expect_error_at([&] { read_vtk_legacy(p); }, p, Error::Where::byte, at + 33 * 8, "point 12 of only 12");
    }
}

TEST(VtkLegacy, StructuredGridAscii) {
    const std::string path = write_file("block.vtk", R"(# vtk DataFile Version 2.0
a 3 x 2 x 2 block
ASCII
DATASET STRUCTURED_GRID
DIMENSIONS 3 2 2
POINTS 12 double
0 0 0 1 0 0 2 0 0
0 1 0 1 1 0 2 1 0
0 0 1 1 0 1 2 0 1
0 1 1 1 1 1 2 1 1
CELL_DATA 2
SCALARS q float 1
LOOKUP_TABLE default
0.5 -0.5
POINT_DATA 12
VECTORS m double
1 0 0 2 0 0 3 0 0 4 0 0 5 0 0 6 0 0 7 0 0 8 0 0 9 0 0 10 0 0 11 0 0 12 0 -1
)");
    const Grid g = read_vtk_legacy(path);
    EXPECT_EQ(g.kind, GridKind::curvilinear);
    EXPECT_EQ(g.dims, (std::array<Index, 3>{3, 2, 2}));
    EXPECT_EQ(g.topology.n_cells(), 2u);
    test::expect_positive_volumes(g);
    EXPECT_EQ(g.cell_properties.get<double>("q"), (std::vector<double>{0.5, -0.5}));
    EXPECT_EQ(g.vertex_properties.get<glm::dvec3>("m")[11], glm::dvec3(12, 0, -1));
}

// Binary, built byte by byte: big-endian floats and ints after each header line.
TEST(VtkLegacy, BinaryBuiltByHand) {
    test::Bytes b;
    b.endian = Endian::big;
    b.text("# vtk DataFile Version 3.0\nbinary tet\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n");
    b.put_all<float>({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1.5f});
    b.text("\nCELLS 1 5\n").put_all<std::int32_t>({4, 0, 1, 2, 3});
    b.text("\nCELL_TYPES 1\n").put<std::int32_t>(10);
    b.text("\nPOINT_DATA 4\nSCALARS s double 1\nLOOKUP_TABLE default\n").put_all<double>({0.1, 0.2, 0.3, 10.0});
    // 0x0a in the data right after the header's newline must not be taken for whitespace.
    b.text("\nVECTORS v float\n").put_all<float>({1, 2, 3, 4, 5, 6, 7, 8, 9, 1e-3f, 0.0f, 0.0f});
    b.text("\nCELL_DATA 1\nSCALARS tag short\nLOOKUP_TABLE default\n").put<std::int16_t>(0x0a0a);
    b.text("\n");
    const std::string path = write_file("bin.vtk", b.b);
    const Grid g = read_vtk_legacy(path);
    ASSERT_EQ(g.topology.n_cells(), 1u);
    EXPECT_EQ(g.positions[3], glm::dvec3(0, 0, 1.5));
    EXPECT_EQ(g.vertex_properties.get<double>("s"), (std::vector<double>{0.1, 0.2, 0.3, 10.0}));
    EXPECT_EQ(g.vertex_properties.get<glm::dvec3>("v")[3], glm::dvec3(double(1e-3f), 0, 0));
    EXPECT_EQ(g.cell_properties.get<std::int32_t>("tag")[0], 0x0a0a);
    test::expect_positive_volumes(g);
}

// A binary cell list of one cell type, every count 4: read in one pass, its counts left out.
// Anything else in it (an id out of range, negative, another type) is still reported at its
// own byte.
TEST(VtkLegacy, BinaryOneCellTypeAndItsErrors) {
    const auto file = [](std::int32_t id, std::int32_t type, std::size_t& id_at, std::size_t& type_at) {
        test::Bytes b;
        b.endian = Endian::big;
        b.text("# vtk DataFile Version 3.0\ntwo tets\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 5 double\n");
        b.put_all<double>({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1});
        b.text("\nCELLS 2 10\n").put_all<std::int32_t>({4, 0, 1, 2, 3, 4, 1, 2});
        id_at = b.b.size();
        b.put<std::int32_t>(id).put<std::int32_t>(4);
        b.text("\nCELL_TYPES 2\n").put<std::int32_t>(10);
        type_at = b.b.size();
        b.put<std::int32_t>(type).text("\n");
        return b.b;
    };
    std::size_t id_at = 0, type_at = 0;
    const Grid g = read_vtk_legacy(write_file("two_tets.vtk", file(3, 10, id_at, type_at)));
    ASSERT_EQ(g.topology.n_cells(), 2u);
    EXPECT_TRUE(g.topology.cells().vertices.is_uniform());
    EXPECT_EQ(g.topology.cells().vertices.values(), (std::vector<Index>{0, 1, 2, 3, 1, 2, 3, 4}));
    EXPECT_EQ(g.topology.cell_type(CellHandle(1)), CellType::tetrahedron);
    const std::string p1 = write_file("two_tets_e1.vtk", file(7, 10, id_at, type_at));
    expect_error_at([&] { read_vtk_legacy(p1); }, p1, Error::Where::byte, id_at, "cell 1 uses point 7 of only 5");
    const std::string p2 = write_file("two_tets_e2.vtk", file(-1, 10, id_at, type_at));
    expect_error_at([&] { read_vtk_legacy(p2); }, p2, Error::Where::byte, id_at, "cell 1 uses point -1 of only 5");
    const std::string p3 = write_file("two_tets_e3.vtk", file(3, 11, id_at, type_at));  // a voxel
    expect_error_at([&] { read_vtk_legacy(p3); }, p3, Error::Where::byte, type_at, "cell 1 has VTK cell type 11");
}

TEST(VtkLegacy, BinaryCellsOfNoPointsNameTheFirst) {
    // Every cell lists 0 points: one length throughout, but no cell; the error names cell 0
    // at its type, which wants 4.
    test::Bytes b;
    b.endian = Endian::big;
    b.text("# vtk DataFile Version 3.0\nzero\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n");
    b.put_all<float>({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1});
    b.text("\nCELLS 2 2\n");
    b.put_all<std::int32_t>({0, 0});
    b.text("\nCELL_TYPES 2\n");
    const std::size_t type_at = b.b.size();
    b.put_all<std::int32_t>({10, 10}).text("\n");
    const std::string p = write_file("zero_points.vtk", b.b);
    expect_error_at([&] { read_vtk_legacy(p); }, p, Error::Where::byte, type_at, "cell 0 of VTK type 10 has 0 points, not 4");
}

TEST(VtkLegacy, Errors) {
    const std::string head = "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n"
                             "0 0 0 1 0 0 0 1 0 0 0 1\n";
    {  // line 10: a quad of three points (cells below volume are set aside, but checked)
        const std::string p = write_file("e1.vtk", head + "CELLS 1 4\n3 0 1 2\nCELL_TYPES 1\n9\n");
        expect_error_at([&] { read_vtk_legacy(p); }, p, Error::Where::line, 10, "cell 0 of VTK type 9 has 3 points, not 4");
    }
    {  // line 9: point 4 of only 4
        const std::string p = write_file("e2.vtk", head + "CELLS 1 5\n4 0 1 2\n4\nCELL_TYPES 1\n10\n");
        expect_error_at([&] { read_vtk_legacy(p); }, p, Error::Where::line, 9, "point 4 of only 4");
    }
    {  // NaN coordinate on line 6
        std::string h = head;
        h.replace(h.find("0 0 1\n"), 6, "0 nan 1\n");
        const std::string p = write_file("e3.vtk", h + "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n");
        expect_error_at([&] { read_vtk_legacy(p); }, p, Error::Where::line, 6, "non-finite");
    }
    {  // wrong count
        const std::string p = write_file("e4.vtk", head + "CELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\nPOINT_DATA 5\n");
        expect_error_at([&] { read_vtk_legacy(p); }, p, Error::Where::line, 11, "does not match");
    }
    {  // truncated ASCII
        const std::string p = write_file("e5.vtk", head + "CELLS 1 5\n4 0 1 2");
        expect_error_at([&] { read_vtk_legacy(p); }, p, Error::Where::line, 8, "file ends early");
    }
    {  // truncated binary: byte offset where the points start
        test::Bytes b;
        b.endian = Endian::big;
        b.text("# vtk DataFile Version 3.0\nt\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n");
        const std::size_t at = b.b.size();
        b.put_all<float>({0, 0, 0, 1, 0});
        const std::string p = write_file("e6.vtk", b.b);
        expect_error_at([&] { read_vtk_legacy(p); }, p, Error::Where::byte, at, "file ends early");
    }
    {
        const std::string p = write_file("e7.vtk", "not vtk\n");
        expect_error_at([&] { read_vtk_legacy(p); }, p, Error::Where::line, 1, "not a VTK legacy file");
    }
}

// A POLYDATA file is an opaque surface: a quad (split from its smallest vertex) and a
// triangle strip (every other triangle turned), all facing +z; vertices and lines skipped.
const char* polydata = R"(# vtk DataFile Version 3.0
a quad and a strip
ASCII
DATASET POLYDATA
POINTS 6 float
0 0 0  1 0 0  1 1 0  0 1 0  2 0 0  2 1 0
VERTICES 1 2
1 0
LINES 1 3
2 0 4
POLYGONS 1 5
4 3 0 1 2
TRIANGLE_STRIPS 1 5
4 1 4 2 5
CELL_DATA 4
SCALARS c float 1
LOOKUP_TABLE default
1 2 3 4
)";

TEST(VtkLegacy, PolydataIsASurface) {
    const std::string p = write_file("quad_strip.vtk", polydata);
    EXPECT_TRUE(is_vtk_polydata(p));
    const Surface s = read_vtk_polydata(p);
    EXPECT_EQ(s.name, "quad_strip");
    ASSERT_EQ(s.positions.size(), 6u);
    using T = std::array<Index, 3>;
    EXPECT_EQ(s.triangles, (std::vector<T>{{0, 1, 2}, {0, 2, 3}, {1, 4, 2}, {2, 4, 5}}));
    for (const T& t : s.triangles) {  // counter-clockwise seen from +z
        const glm::dvec3 a = s.positions[t[0]], b = s.positions[t[1]], c = s.positions[t[2]];
        EXPECT_GT((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x), 0.0);
    }
    EXPECT_DOUBLE_EQ(s.area(), 2.0);

    const std::string spec[1] = {p};  // in a scene: a surface, no grid
    const Scene scene = load_scene(spec);
    EXPECT_EQ(scene.size(), 0u);
    ASSERT_EQ(scene.surfaces().size(), 1u);
    EXPECT_EQ(scene.surfaces()[0].triangles.size(), 4u);

    const std::string vol = write_file("not_poly.vtk", std::string(four_cells));
    EXPECT_FALSE(is_vtk_polydata(vol));
    expect_error_at([&] { read_vtk_legacy(p); }, p, Error::Where::line, 4, "POLYDATA file is a surface");
    std::string bad = polydata;
    bad.replace(bad.find("4 3 0 1 2"), 9, "4 3 0 1 6");
    const std::string pb = write_file("poly_bad.vtk", bad);
    expect_error_at([&] { read_vtk_polydata(pb); }, pb, Error::Where::line, 12, "point 6 of only 6");
}

TEST(VtkLegacy, RoundTripAsciiAndBinaryExact) {
    const Grid g = test::every_cell_type_grid();
    for (Encoding e : {Encoding::ascii, Encoding::binary}) {
        const std::string path = test::temp_path(e == Encoding::ascii ? "rt_ascii.vtk" : "rt_binary.vtk");
        WriteOptions o;
        o.encoding = e;
        write_vtk_legacy(g, path, o);
        const Grid back = read_vtk_legacy(path);
        test::expect_same_grid(g, back);
        test::expect_positive_volumes(back);
    }
}

TEST(VtkLegacy, RoundTripCurvilinearAndPolyhedron) {
    std::vector<glm::dvec3> p;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 2; ++i) p.push_back({i * 0.5, j * 0.25, k * 2.0});
    Grid block = make_curvilinear_grid("block", {2, 3, 2}, p);
    block.cell_properties.add<double>("c", {1.5, 2.5});
    const std::string path = test::temp_path("block_rt.vtk");
    write_vtk_legacy(block, path);
    const Grid back = read_vtk_legacy(path);
    EXPECT_EQ(back.kind, GridKind::curvilinear);
    EXPECT_EQ(back.dims, block.dims);
    test::expect_same_grid(block, back);

    // A cube as a polyhedron (faces outward).
    CellArrays cells;
    cells.add_polyhedron({{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}});
    const std::vector<glm::dvec3> cube{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    const Grid poly("poly", cube, cells);
    const std::string pp = test::temp_path("poly_rt.vtk");
    write_vtk_legacy(poly, pp);
    const Grid pb = read_vtk_legacy(pp);
    ASSERT_EQ(pb.topology.n_cells(), 1u);
    EXPECT_EQ(pb.topology.cell_type(CellHandle(0)), CellType::polyhedron);
    EXPECT_EQ(pb.topology.n_faces(), 6u);
    EXPECT_EQ(pb.topology.cells().polyhedron_faces.values(), poly.topology.cells().polyhedron_faces.values());
}

TEST(VtkLegacy, FieldSelection) {
    const Grid g = test::every_cell_type_grid();
    WriteOptions o;
    o.fields = {"pressure"};
    const std::string path = test::temp_path("select.vtk");
    write_vtk_legacy(g, path, o);
    const Grid back = read_vtk_legacy(path);
    EXPECT_EQ(back.cell_properties.names(), std::vector<std::string>{"pressure"});
    EXPECT_TRUE(back.vertex_properties.names().empty());
    o.fields = {"nope"};
    EXPECT_THROW(write_vtk_legacy(g, test::temp_path("select2.vtk"), o), Error);
    EXPECT_FALSE(std::filesystem::exists(test::temp_path("select2.vtk")));
}

}  // namespace
