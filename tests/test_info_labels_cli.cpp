// SPDX-License-Identifier: MIT
// Integer arrays (iblank, Gmsh tags, Medit refs, global ids) are labels: `info` lists them with
// their range, and `render` names them apart when a field is missing (issue 19). A tensor's
// component is a field by NAME_K, a vector's by NAME_x, in every command.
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

TEST(InfoLabels, ATensorComponentIsAFieldInEveryCommand) {
    // VTK's own file (tests/data/make_vtk_fidelity.py): stress = 2 * (0..44) as 5 x 9, so
    // stress_4 is 8, 26, 44, 62, 80 at the five points and its two uniform buckets meet at 44.
    const std::string vtu = std::string(POLYVOL_TEST_DATA_DIR) + "/vtk91_arrays.vtu";
    const auto d = run_cli("decimate " + vtu + " --field stress_4 --strategy uniform-range --buckets 2 --json");
    ASSERT_EQ(d.code, 0) << d.err;
    EXPECT_EQ(nlohmann::json::parse(d.out)["boundaries"], nlohmann::json::array({44.0}));
    const auto v = run_cli("decimate " + vtu + " --field velocity_y --strategy uniform-range --buckets 2 --json");
    ASSERT_EQ(v.code, 0) << v.err;  // velocity = 0.5 * (0..14) as 5 x 3: y is 0.5 .. 6.5
    EXPECT_EQ(nlohmann::json::parse(v.out)["boundaries"], nlohmann::json::array({3.5}));
    // render: the component, against the same values written as a scalar of that name (TetGen
    // holds 1 and 3 components, so convert splits the tensor into stress_0 .. stress_8).
    const fs::path dir = fs::temp_directory_path() / ("polyvol_test_tensor_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    ASSERT_EQ(run_cli("convert " + vtu + " " + (dir / "t.node").string()).code, 0);
    const std::string view = " --xray 0,80 --size 24x24 --view 30,20";
    const auto a = run_cli("render " + vtu + " --field stress_3" + view + " --out " + (dir / "a.pfm").string() + " --json");
    ASSERT_EQ(a.code, 0) << a.err;
    EXPECT_EQ(nlohmann::json::parse(a.out)["fields"][0]["association"], "vertex, component");
    const auto b = run_cli("render " + (dir / "t.node").string() + " --field stress_3" + view + " --out " + (dir / "b.pfm").string());
    ASSERT_EQ(b.code, 0) << b.err;
    std::ifstream fa(dir / "a.pfm", std::ios::binary), fb(dir / "b.pfm", std::ios::binary);
    const std::string pa{std::istreambuf_iterator<char>(fa), {}}, pb{std::istreambuf_iterator<char>(fb), {}};
    EXPECT_GT(pa.size(), 24u * 24u * 4u);
    EXPECT_EQ(pa, pb);
    // The tensor by its own name is no field: named with the way to pick a component.
    const auto t = run_cli("render " + vtu + " --field stress" + view + " --json");
    EXPECT_EQ(t.code, 2);
    EXPECT_NE(t.err.find("arrays of several components (tensors), one component a field as NAME_0, NAME_1, ...: strain, "
                         "stress, uv, cell_stress (cell), pair (cell)"), std::string::npos) << t.err;
    const auto out_of_range = run_cli("render " + vtu + " --field stress_9" + view + " --json");
    EXPECT_NE(out_of_range.err.find("has no field 'stress_9'"), std::string::npos) << out_of_range.err;
    EXPECT_EQ(out_of_range.code, 2);
    fs::remove_all(dir);
}
