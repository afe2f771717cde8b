// SPDX-License-Identifier: MIT
// Tetrahedral .off (the HAVS / Silva data set variant): hand-written files, orientation fix,
// errors.
#include <gtest/gtest.h>

#include "polyvol/convert/off.hpp"
#include "test_format_util.hpp"

namespace {

using namespace polyvol;
using test::expect_error_at;
using test::write_file;

TEST(OffTetrahedra, CountsVerticesWithScalarAndTetrahedra) {
    // The second tetrahedron is listed inverted, as these files often do.
    const std::string p = write_file("two.off", R"(5 2
0 0 0 0.25
1 0 0 0.5
0 1 0 0.75
0 0 1 1
1 1 1 -2
0 1 2 3
1 3 2 4
)");
    const Grid g = read_off_tetrahedra(p);
    ASSERT_EQ(g.topology.n_cells(), 2u);
    EXPECT_EQ(g.vertex_properties.get<double>("scalar"), (std::vector<double>{0.25, 0.5, 0.75, 1, -2}));
    test::expect_positive_volumes(g);
    const auto c1 = g.topology.cell_vertices(CellHandle(1));
    EXPECT_EQ(std::vector<Index>(c1.begin(), c1.end()), (std::vector<Index>{1, 2, 3, 4}));
}

TEST(OffTetrahedra, HeaderKeywordCountPrefixAndNoScalars) {
    const std::string p = write_file("kw.off", "OFF\n4 1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n4 0 1 2 3\n");
    const Grid g = read_off_tetrahedra(p);
    ASSERT_EQ(g.topology.n_cells(), 1u);
    EXPECT_TRUE(g.vertex_properties.names().empty());
    EXPECT_DOUBLE_EQ(test::cell_volume(g, 0), 1.0 / 6);
}

TEST(OffTetrahedra, Errors) {
    const std::string p = write_file("bad.off", "4 1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0 1 2 4\n");
    expect_error_at([&] { read_off_tetrahedra(p); }, p, Error::Where::line, 6, "vertex 4 of only 4");
    const std::string q = write_file("bad2.off", "4 1\n0 0 0\n1 0 0\n0 1 0\n");
    expect_error_at([&] { read_off_tetrahedra(q); }, q, Error::Where::line, 4, "file ends early");
}

}  // namespace
