// SPDX-License-Identifier: MIT
// Medit .mesh/.sol (hand-written ASCII) and .meshb/.solb (built byte by byte), errors with
// their position, round trips.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "polyvol/convert/medit.hpp"
#include "polyvol/convert/scene_io.hpp"
#include "test_format_util.hpp"

namespace {

using namespace polyvol;
using test::Bytes;
using test::expect_error_at;
using test::write_file;

const char* every_mesh = R"(# Written by hand in Medit's syntax
MeshVersionFormatted 2
Dimension
3
Vertices
23
0 0 0 1  1 0 0 1  0 1 0 1  0 0 1 1
2 0 0 2  3 0 0 2  3 1 0 2  2 1 0 2  2 0 1 2  3 0 1 2  3 1 1 2  2 1 1 2
4 0 0 3  4 1 0 3  5 0 0 3  4 0 1 3  4 1 1 3  5 0 1 3
6 0 0 4  7 0 0 4  7 1 0 4  6 1 0 4  6.5 0.5 1 4
Triangles
1
1 2 3 9
Tetrahedra
1
1 2 3 4 10
Hexahedra
1
5 6 7 8 9 10 11 12 20
Prisms
1
13 14 15 16 17 18 30
Pyramids
1
19 20 21 22 23 40
Corners
1
1
End
)";

const char* every_sol = R"(MeshVersionFormatted 2
Dimension 3
SolAtVertices
23
2 1 2
0 1 0 0  1 1 0 0  2 1 0 0  3 1 0 0  4 1 0 0  5 1 0 0  6 1 0 0  7 1 0 0
8 1 0 0  9 1 0 0  10 1 0 0  11 1 0 0  12 1 0 0  13 1 0 0  14 1 0 0  15 1 0 0
16 1 0 0  17 1 0 0  18 1 0 0  19 1 0 0  20 1 0 0  21 1 0 0  22 -1 -2 -3
SolAtTetrahedra
1
1 1
0.125
SolAtPyramids
1
1 1
-8
End
)";

TEST(Medit, AsciiEveryCellTypeWithSolution) {
    const std::string mesh = write_file("every.mesh", every_mesh);
    const std::string sol = write_file("every_fields.sol", every_sol);
    const Grid g = read_medit(mesh, sol);
    ASSERT_EQ(g.n_vertices(), 23u);
    ASSERT_EQ(g.topology.n_cells(), 4u);
    const CellType expect[] = {CellType::tetrahedron, CellType::hexahedron, CellType::wedge, CellType::pyramid};
    for (Index c = 0; c < 4; ++c) EXPECT_EQ(g.topology.cell_type(CellHandle(c)), expect[c]);
    test::expect_positive_volumes(g);
    EXPECT_DOUBLE_EQ(test::cell_volume(g, 2), 0.5);
    EXPECT_EQ(g.cell_properties.get<std::int32_t>("medit:ref"), (std::vector<std::int32_t>{10, 20, 30, 40}));
    EXPECT_EQ(g.vertex_properties.get<std::int32_t>("medit:ref")[22], 4);
    EXPECT_EQ(g.vertex_properties.get<double>("sol_0")[21], 21.0);
    EXPECT_EQ(g.vertex_properties.get<glm::dvec3>("sol_1")[22], glm::dvec3(-1, -2, -3));
    const auto& c = g.cell_properties.get<double>("cell_sol_0");
    EXPECT_EQ(c[0], 0.125);
    EXPECT_TRUE(std::isnan(c[1]));
    EXPECT_EQ(c[3], -8.0);
}

// Vertex orders confirmed by other programs' published files and code, not by polyvol:
// - Hexahedra as in the published hexahexa_2x2x2.mesh (J. Burkardt's Medit data after
//   P. Frey's MEDIT report; github.com/sandialabs/sibl geo/data/mesh/hexahexa_2x2x2.mesh):
//   bottom (i,j) (i+1,j) (i+1,j+1) (i,j+1) counter-clockwise seen from above, then the top;
//   its boundary Quadrilaterals face outwards ("1 4 5 2" on z = 0).
// - Prisms as Mmg reads them (github.com/MmgTools/mmg, src/mmg3d/mmg3d.h MMG5_idir_pr
//   {0,1,2} {3,5,4} {1,4,5,2} {0,2,5,3} {0,3,4,1}, faces oriented as its tetrahedron faces
//   MMG5_idir, which point out of a tetrahedron with MMG5_orvol > 0): triangle (0,1,2)
//   clockwise seen from (3,4,5) above it.
// - Tetrahedra with (1-0)x(2-0).(3-0) > 0: Mmg's MMG5_orvol > 0 (src/common; its readers
//   swap vertices 2 and 3 of a tetrahedron of negative volume, "BAD ORIENTATION").
// Pyramids are not in this fixture: no published source here confirms their order.
// Each is VTK's order, so every cell must come out with positive volume and the shared
// faces must pair up with opposite orientations (else the topology kernel rejects them).
const char* published_order_mesh = R"(MeshVersionFormatted 1
Dimension 3
Vertices
24
0 0 0 1  1 0 0 1  2 0 0 1  0 1 0 1  1 1 0 1  2 1 0 1
0 0 1 1  1 0 1 1  2 0 1 1  0 1 1 1  1 1 1 1  2 1 1 1
4 0 0 2  5 0 0 2  5 1 0 2  4 1 0 2  4 0 1 2  5 0 1 2  5 1 1 2  4 1 1 2
7 0 0 3  8 0 0 3  7 1 0 3  7 0 1 3
Quadrilaterals
2
1 4 5 2 1
2 5 6 3 1
Hexahedra
2
1 2 5 4 7 8 11 10 1
2 3 6 5 8 9 12 11 1
Prisms
2
13 16 15 17 20 19 2
13 15 14 17 19 18 2
Tetrahedra
1
21 22 23 24 3
End
)";

TEST(Medit, PublishedVertexOrdersGivePositiveVolumes) {
    const std::string p = write_file("published_order.mesh", published_order_mesh);
    const Grid g = read_medit(p);
    ASSERT_EQ(g.n_vertices(), 24u);
    ASSERT_EQ(g.topology.n_cells(), 5u);
    const CellType expect[] = {CellType::hexahedron, CellType::hexahedron, CellType::wedge, CellType::wedge,
                               CellType::tetrahedron};
    for (Index c = 0; c < 5; ++c) EXPECT_EQ(g.topology.cell_type(CellHandle(c)), expect[c]) << c;
    test::expect_positive_volumes(g);
    const double volume[] = {1.0, 1.0, 0.5, 0.5, 1.0 / 6};
    for (Index c = 0; c < 5; ++c) EXPECT_DOUBLE_EQ(test::cell_volume(g, c), volume[c]) << c;
    // 6 + 6 - 1 shared quad, 5 + 5 - 1 shared quad, 4.
    EXPECT_EQ(g.topology.n_faces(), 24u);
    EXPECT_EQ(g.cell_properties.get<std::int32_t>("medit:ref"), (std::vector<std::int32_t>{1, 1, 2, 2, 3}));
}

// .meshb version 2 (int32 indices, float64 reals) built by hand: keyword, position of the
// next keyword, count, lines.
std::vector<std::uint8_t> meshb_v2(bool big_endian) {
    Bytes b;
    b.endian = big_endian ? Endian::big : Endian::little;
    b.put<std::int32_t>(1).put<std::int32_t>(2);
    auto keyword = [&](std::int32_t code, const std::function<void()>& body) {
        b.put(code);
        const std::size_t at = b.b.size();
        b.put<std::int32_t>(0);
        body();
        Bytes pos;
        pos.endian = b.endian;
        pos.put(static_cast<std::int32_t>(b.b.size()));
        std::copy(pos.b.begin(), pos.b.end(), b.b.begin() + long(at));
    };
    keyword(3, [&] { b.put<std::int32_t>(3); });
    keyword(4, [&] {
        b.put<std::int32_t>(5);
        const double xyz[5][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 0.75}};
        for (int i = 0; i < 5; ++i) b.put(xyz[i][0]).put(xyz[i][1]).put(xyz[i][2]).put<std::int32_t>(i);
    });
    keyword(6, [&] { b.put<std::int32_t>(1).put_all<std::int32_t>({1, 2, 3, 0}); });  // a triangle, skipped
    keyword(49, [&] { b.put<std::int32_t>(1).put_all<std::int32_t>({1, 2, 3, 4, 5, 77}); });
    b.put<std::int32_t>(54).put<std::int32_t>(0);
    return b.b;
}

TEST(Medit, BinaryBuiltByHandEitherByteOrder) {
    for (bool big : {false, true}) {
        const std::string p = write_file(big ? "be.meshb" : "le.meshb", meshb_v2(big));
        const Grid g = read_medit(p);
        ASSERT_EQ(g.topology.n_cells(), 1u);
        EXPECT_EQ(g.topology.cell_type(CellHandle(0)), CellType::pyramid);
        EXPECT_DOUBLE_EQ(test::cell_volume(g, 0), 0.25);
        EXPECT_EQ(g.cell_properties.get<std::int32_t>("medit:ref")[0], 77);
        EXPECT_EQ(g.positions[4], glm::dvec3(0.5, 0.5, 0.75));
    }
}

TEST(Medit, Errors) {
    std::string bad = every_mesh;
    bad.replace(bad.find("19 20 21 22 23 40"), 17, "19 20 21 22 24 40");
    const std::string p = write_file("bad.mesh", bad);
    expect_error_at([&] { read_medit(p); }, p, Error::Where::line, 25, "vertex 24 of only 23");
    bad = every_mesh;
    bad.replace(bad.find("Corners"), 7, "Cornets");
    const std::string q = write_file("bad2.mesh", bad);
    expect_error_at([&] { read_medit(q); }, q, Error::Where::line, 26, "unknown Medit keyword");
    auto bytes = meshb_v2(false);
    bytes.resize(60);  // inside the vertices: the Vertices keyword (at byte 20) points past the end
    const std::string r = write_file("bad.meshb", bytes);
    expect_error_at([&] { read_medit(r); }, r, Error::Where::byte, 20, "points past the file");
}

TEST(Medit, RoundTripAsciiAndBinaryKeepNamesAndValues) {
    const Grid g = test::every_cell_type_grid();
    WriteOptions o;
    write_medit(g, test::temp_path("rt.mesh"), o);
    test::expect_same_grid(g, read_medit(test::temp_path("rt.mesh")));
    write_medit(g, test::temp_path("rt.meshb"), o);
    const Grid b = read_medit(test::temp_path("rt.meshb"));
    ASSERT_EQ(b.topology.n_cells(), 4u);
    test::expect_positive_volumes(b);
    // A .solb names its fields with libMeshb's ReferenceStrings (issue 19: they were sol_0 ...).
    EXPECT_EQ(b.vertex_properties.names(), (std::vector<std::string>{"medit:ref", "temperature", "velocity"}));
    EXPECT_EQ(b.vertex_properties.get<double>("temperature"), g.vertex_properties.get<double>("temperature"));
    EXPECT_EQ(b.vertex_properties.get<glm::dvec3>("velocity"), g.vertex_properties.get<glm::dvec3>("velocity"));
    EXPECT_EQ(b.cell_properties.get<double>("pressure"), g.cell_properties.get<double>("pressure"));
}

TEST(Medit, ASpecNamesItsSolutionFile) {
    // "mesh.mesh+other.sol": the solution named, not the one beside the mesh by its name.
    const Grid g = test::every_cell_type_grid();
    const std::string mesh = test::temp_path("spec.mesh"), other = test::temp_path("spec_other.sol");
    write_medit(g, mesh, WriteOptions{});
    std::filesystem::rename(test::temp_path("spec.sol"), other);
    const Scene named = load_scene(std::vector<std::string>{mesh + "+" + other});
    ASSERT_EQ(named.size(), 1u);
    EXPECT_EQ(named.grids()[0].vertex_properties.get<double>("temperature"), g.vertex_properties.get<double>("temperature"));
    EXPECT_EQ(named.grids()[0].cell_properties.get<double>("pressure"), g.cell_properties.get<double>("pressure"));
    const Scene alone = load_scene(std::vector<std::string>{mesh});  // no spec.sol beside it now
    EXPECT_FALSE(alone.grids()[0].vertex_properties.contains("temperature"));
}

}  // namespace
