// SPDX-License-Identifier: MIT
// Integer arrays (iblank, Gmsh tags, Medit refs, global ids) are labels: `info` lists them with
// their range, and `render` names them apart when a field is missing (issue 19).
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace fs = std::filesystem;
using polyvol::testing::run_cli;

namespace {

/// Two tetrahedra with a scalar field and an integer tag per point and per cell.
fs::path labelled_tets() {
    const fs::path p = fs::temp_directory_path() / ("polyvol_test_info_labels_" + std::to_string(::getpid()) + ".vtk");
    std::ofstream o(p);
    o << "# vtk DataFile Version 3.0\nlabels\nASCII\nDATASET UNSTRUCTURED_GRID\n"
         "POINTS 5 double\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\n"
         "CELLS 2 10\n4 0 1 2 3\n4 1 2 3 4\nCELL_TYPES 2\n10\n10\n"
         "POINT_DATA 5\nSCALARS density double 1\nLOOKUP_TABLE default\n1 2 3 4 5\n"
         "SCALARS node_id int 1\nLOOKUP_TABLE default\n10 11 12 13 17\n"
         "CELL_DATA 2\nSCALARS physical int 1\nLOOKUP_TABLE default\n3 -2\n";
    return p;
}

}  // namespace

TEST(InfoLabels, ListsIntegerArraysWithTheirRange) {
    const fs::path f = labelled_tets();
    const auto r = run_cli("info " + f.string() + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto fields = nlohmann::json::parse(r.out)["grids"][0]["fields"];
    ASSERT_TRUE(fields.contains("node_id")) << fields.dump();
    EXPECT_EQ(fields["node_id"]["type"], "integer");
    EXPECT_EQ(fields["node_id"]["association"], "vertex");
    EXPECT_EQ(fields["node_id"]["min"], 10.0);
    EXPECT_EQ(fields["node_id"]["max"], 17.0);
    ASSERT_TRUE(fields.contains("physical"));
    EXPECT_EQ(fields["physical"]["type"], "integer");
    EXPECT_EQ(fields["physical"]["association"], "cell");
    EXPECT_EQ(fields["physical"]["min"], -2.0);
    EXPECT_EQ(fields["physical"]["max"], 3.0);
    EXPECT_EQ(fields["density"]["type"], "scalar");
    const auto h = run_cli("info " + f.string());
    ASSERT_EQ(h.code, 0);
    EXPECT_NE(h.out.find("node_id"), std::string::npos) << h.out;
    EXPECT_NE(h.out.find("int 10 .. 17  integer labels, not a field to render or decimate by"), std::string::npos)
        << h.out;
}

TEST(InfoLabels, RenderNamesLabelsApartFromFields) {
    const fs::path f = labelled_tets();
    const auto r = run_cli("render " + f.string() + " --field node_id --xray 0,1 --size 8x8 --json");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("has no field 'node_id'; it has: density; integer labels, not fields: node_id, physical (cell)"),
              std::string::npos)
        << r.err;
}
