// SPDX-License-Identifier: MIT
// Gmsh MSH 2.2 and 4.1: hand-written ASCII files in Gmsh's own numbering (its prism differs
// from VTK's wedge), binary files built byte by byte, errors with positions, round trips.
#include <gtest/gtest.h>

#include <cmath>

#include "polyvol/convert/gmsh.hpp"
#include "test_format_util.hpp"

namespace {

using namespace polyvol;
using test::Bytes;
using test::expect_error_at;
using test::write_file;

// Node numbers start at 10 and leave gaps; element 1 is a triangle (skipped), 7 a point.
const char* msh22 = R"($MeshFormat
2.2 0 8
$EndMeshFormat
$PhysicalNames
1
3 5 "fluid"
$EndPhysicalNames
$Nodes
23
10 0 0 0
11 1 0 0
12 0 1 0
13 0 0 1
20 2 0 0
21 3 0 0
22 3 1 0
23 2 1 0
24 2 0 1
25 3 0 1
26 3 1 1
27 2 1 1
30 4 0 0
31 5 0 0
32 4 1 0
33 4 0 1
34 5 0 1
35 4 1 1
40 6 0 0
41 7 0 0
42 7 1 0
43 6 1 0
44 6.5 0.5 1
$EndNodes
$Elements
6
1 2 2 99 3 10 11 12
2 4 2 5 1 10 11 12 13
3 5 2 5 2 20 21 22 23 24 25 26 27
4 6 2 6 3 30 31 32 33 34 35
5 7 3 6 4 0 40 41 42 43 44
7 15 2 0 1 10
$EndElements
$NodeData
1
"temperature"
1
0.0
3
0
1
3
10 1.5
13 -2.5
44 100
$EndNodeData
$ElementData
1
"pressure"
1
0.5
3
0
1
4
2 0.25
3 0.5
4 0.75
5 1.25
$EndElementData
)";

TEST(Gmsh, Ascii22EveryCellTypeAndTags) {
    const std::string path = write_file("every.msh", msh22);
    const Grid g = read_gmsh(path);
    ASSERT_EQ(g.n_vertices(), 23u);
    ASSERT_EQ(g.topology.n_cells(), 4u);
    const CellType expect[] = {CellType::tetrahedron, CellType::hexahedron, CellType::wedge, CellType::pyramid};
    for (Index c = 0; c < 4; ++c) EXPECT_EQ(g.topology.cell_type(CellHandle(c)), expect[c]);
    // The prism's nodes 30..35 (indices 12..17) come out in VTK wedge order.
    const auto w = g.topology.cell_vertices(CellHandle(2));
    EXPECT_EQ(std::vector<Index>(w.begin(), w.end()), (std::vector<Index>{12, 14, 13, 15, 17, 16}));
    test::expect_positive_volumes(g);
    EXPECT_DOUBLE_EQ(test::cell_volume(g, 2), 0.5);
    EXPECT_DOUBLE_EQ(test::cell_volume(g, 3), 1.0 / 3);
    EXPECT_EQ(g.cell_properties.get<std::int32_t>("gmsh:physical"), (std::vector<std::int32_t>{5, 5, 6, 6}));
    EXPECT_EQ(g.cell_properties.get<std::int32_t>("gmsh:geometrical"), (std::vector<std::int32_t>{1, 2, 3, 4}));
    const auto& t = g.vertex_properties.get<double>("temperature");
    EXPECT_EQ(t[0], 1.5);
    EXPECT_EQ(t[3], -2.5);
    EXPECT_EQ(t[22], 100.0);
    EXPECT_TRUE(std::isnan(t[1]));  // not in the view
    EXPECT_EQ(g.cell_properties.get<double>("pressure"), (std::vector<double>{0.25, 0.5, 0.75, 1.25}));
}

// MSH 4.1: physical groups live on the entities.
const char* msh41 = R"($MeshFormat
4.1 0 8
$EndMeshFormat
$Entities
0 0 1 2
1 0 0 0 1 1 0 0 0
7 0 0 0 1 1 1 1 42 1 1
8 0 0 0 2 2 2 0 0
$EndEntities
$Nodes
2 6 1 6
3 7 0 4
1
2
3
4
0 0 0
1 0 0
0 1 0
0 0 1
3 8 0 2
5
6
1 1 1
0.5 0.5 -1
$EndNodes
$Elements
3 4 1 4
2 1 2 1
1 1 2 3
3 7 4 2
2 1 2 3 4
3 2 3 4 5
3 8 4 1
4 1 3 2 6
$EndElements
$NodeData
1
"velocity"
1
0
3
0
3
2
1 1 2 3
6 -1 -2 -3
$EndNodeData
)";

TEST(Gmsh, Ascii41EntitiesAndVectorView) {
    const std::string path = write_file("v41.msh", msh41);
    const Grid g = read_gmsh(path);
    ASSERT_EQ(g.n_vertices(), 6u);
    ASSERT_EQ(g.topology.n_cells(), 3u);
    EXPECT_EQ(g.cell_properties.get<std::int32_t>("gmsh:geometrical"), (std::vector<std::int32_t>{7, 7, 8}));
    EXPECT_EQ(g.cell_properties.get<std::int32_t>("gmsh:physical"), (std::vector<std::int32_t>{42, 42, 0}));
    const auto c1 = g.topology.cell_vertices(CellHandle(1));
    EXPECT_EQ(std::vector<Index>(c1.begin(), c1.end()), (std::vector<Index>{1, 2, 3, 4}));
    test::expect_positive_volumes(g);
    EXPECT_EQ(g.vertex_properties.get<glm::dvec3>("velocity")[5], glm::dvec3(-1, -2, -3));
}

// MSH 2.2 binary, little-endian, built by hand: two element blocks (a tetrahedron block
// and a prism block), as Gmsh writes them.
std::vector<std::uint8_t> binary22() {
    Bytes b;
    b.text("$MeshFormat\n2.2 1 8\n").put<std::int32_t>(1).text("\n$EndMeshFormat\n$Nodes\n7\n");
    const double xyz[7][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {0, 0, -1}};
    for (int i = 0; i < 7; ++i) b.put<std::int32_t>(i + 1).put(xyz[i][0]).put(xyz[i][1]).put(xyz[i][2]);
    b.text("\n$EndNodes\n$Elements\n2\n");
    b.put_all<std::int32_t>({6, 1, 2}).put_all<std::int32_t>({1, 3, 9, 1, 2, 3, 4, 5, 6});  // prism
    b.put_all<std::int32_t>({4, 1, 2}).put_all<std::int32_t>({2, 3, 10, 1, 3, 2, 7});       // tet below
    b.text("\n$EndElements\n$ElementData\n1\n\"e\"\n1\n0\n3\n0\n1\n2\n");
    b.put<std::int32_t>(2).put(-0.5).put<std::int32_t>(1).put(0.125);
    b.text("\n$EndElementData\n");
    return b.b;
}

TEST(Gmsh, Binary22BuiltByHand) {
    const std::string path = write_file("b22.msh", binary22());
    const Grid g = read_gmsh(path);
    ASSERT_EQ(g.topology.n_cells(), 2u);
    EXPECT_EQ(g.topology.cell_type(CellHandle(0)), CellType::wedge);
    EXPECT_EQ(g.cell_properties.get<std::int32_t>("gmsh:geometrical"), (std::vector<std::int32_t>{9, 10}));
    EXPECT_EQ(g.cell_properties.get<double>("e"), (std::vector<double>{0.125, -0.5}));
    test::expect_positive_volumes(g);
}

// MSH 4.1 binary: size_t counts and tags, int dimensions and types.
TEST(Gmsh, Binary41BuiltByHand) {
    Bytes b;
    b.text("$MeshFormat\n4.1 1 8\n").put<std::int32_t>(1).text("\n$EndMeshFormat\n$Entities\n");
    b.put_all<std::uint64_t>({0, 0, 0, 1}).put<std::int32_t>(3).put_all<double>({0, 0, 0, 1, 1, 1});
    b.put<std::uint64_t>(1).put<std::int32_t>(11).put<std::uint64_t>(0).text("\n$EndEntities\n$Nodes\n");
    b.put_all<std::uint64_t>({1, 5, 1, 5}).put_all<std::int32_t>({3, 3, 0}).put<std::uint64_t>(5);
    b.put_all<std::uint64_t>({1, 2, 3, 4, 5});
    b.put_all<double>({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 1});
    b.text("\n$EndNodes\n$Elements\n").put_all<std::uint64_t>({1, 1, 1, 1});
    b.put_all<std::int32_t>({3, 3, 7}).put<std::uint64_t>(1).put_all<std::uint64_t>({1, 1, 2, 3, 4, 5});
    b.text("\n$EndElements\n");
    const Grid g = read_gmsh(write_file("b41.msh", b.b));
    ASSERT_EQ(g.topology.n_cells(), 1u);
    EXPECT_EQ(g.topology.cell_type(CellHandle(0)), CellType::pyramid);
    EXPECT_EQ(g.cell_properties.get<std::int32_t>("gmsh:physical"), (std::vector<std::int32_t>{11}));
    EXPECT_DOUBLE_EQ(test::cell_volume(g, 0), 1.0 / 3);
}

// Elements of a 4.1 binary block go in chunks at once; a node no $Nodes entry has is still
// named at its own byte.
TEST(Gmsh, Binary41BlockOfTets) {
    const auto file = [](std::uint64_t node, std::size_t& node_at) {
        Bytes b;
        b.text("$MeshFormat\n4.1 1 8\n").put<std::int32_t>(1).text("\n$EndMeshFormat\n$Nodes\n");
        b.put_all<std::uint64_t>({1, 5, 1, 5}).put_all<std::int32_t>({3, 1, 0}).put<std::uint64_t>(5);
        b.put_all<std::uint64_t>({1, 2, 3, 4, 5});
        b.put_all<double>({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1});
        b.text("\n$EndNodes\n$Elements\n").put_all<std::uint64_t>({1, 2, 1, 2});
        b.put_all<std::int32_t>({3, 1, 4}).put<std::uint64_t>(2).put_all<std::uint64_t>({1, 1, 2, 3, 4, 2, 2, 3, 4});
        node_at = b.b.size();
        b.put<std::uint64_t>(node).text("\n$EndElements\n");
        return b.b;
    };
    std::size_t at = 0;
    const Grid g = read_gmsh(write_file("b41_tets.msh", file(5, at)));
    ASSERT_EQ(g.topology.n_cells(), 2u);
    EXPECT_EQ(g.topology.cells().vertices.values(), (std::vector<Index>{0, 1, 2, 3, 1, 2, 3, 4}));
    EXPECT_EQ(g.cell_properties.get<std::int32_t>("gmsh:geometrical"), (std::vector<std::int32_t>{1, 1}));
    const std::string p = write_file("b41_tets_bad.msh", file(9, at));
    expect_error_at([&] { read_gmsh(p); }, p, Error::Where::byte, at, "element 2 uses node 9");
}

TEST(Gmsh, Errors) {
    const std::string head = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n";
    {
        const std::string p = write_file("g1.msh", head + "$Elements\n1\n1 99 0 1 2 3 4\n$EndElements\n");
        expect_error_at([&] { read_gmsh(p); }, p, Error::Where::line, 13, "unknown Gmsh element type 99");
    }
    {
        const std::string p = write_file("g2.msh", head + "$Elements\n1\n1 4 0 1 2 3\n5\n$EndElements\n");
        expect_error_at([&] { read_gmsh(p); }, p, Error::Where::line, 14, "uses node 5");
    }
    {
        std::string h = head;
        h.replace(h.find("4 0 0 1"), 7, "4 0 0 inf");
        const std::string p = write_file("g3.msh", h + "$Elements\n1\n1 4 0 1 2 3 4\n$EndElements\n");
        expect_error_at([&] { read_gmsh(p); }, p, Error::Where::line, 9, "non-finite");
    }
    {  // truncated inside the prism block: its start is the byte offset named
        auto bytes = binary22();
        const std::string text(bytes.begin(), bytes.end());
        const std::size_t block = text.find("$Elements\n2\n") + 12;
        bytes.resize(block + 12 + 20);
        const std::string p = write_file("g4.msh", bytes);
        expect_error_at([&] { read_gmsh(p); }, p, Error::Where::byte, block + 12, "file ends early");
    }
    {
        const std::string p = write_file("g5.msh", "$MeshFormat\n3.0 0 8\n$EndMeshFormat\n");
        expect_error_at([&] { read_gmsh(p); }, p, Error::Where::line, 2, "unknown MSH version");
    }
}

TEST(Gmsh, RoundTripEveryVersionAndEncodingExact) {
    Grid g = test::every_cell_type_grid();
    g.cell_properties.add<std::int32_t>("gmsh:physical", {5, 5, 6, 0});
    g.cell_properties.add<std::int32_t>("gmsh:geometrical", {1, 1, 2, 3});
    for (int version : {22, 41})
        for (Encoding e : {Encoding::ascii, Encoding::binary}) {
            WriteOptions o;
            o.encoding = e;
            o.gmsh_version = version;
            const std::string path = test::temp_path("rt.msh");
            write_gmsh(g, path, o);
            SCOPED_TRACE(version * 10 + int(e));
            const Grid back = read_gmsh(path);
            test::expect_same_grid(g, back, 0.0, true);  // views are doubles: "zone" comes back as double
            test::expect_positive_volumes(back);
        }
}

}  // namespace
