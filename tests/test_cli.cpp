// SPDX-License-Identifier: MIT
// `polyvol info` end to end: JSON contents on the bundled data, and clear failures.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

using polyvol::testing::bluntfin_spec;
using polyvol::testing::data;
using polyvol::testing::run_cli;

TEST(CliInfo, BluntFinJson) {
    const auto r = run_cli("info --json " + bluntfin_spec());
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["grids"].size(), 1u);
    const auto& g = j["grids"][0];
    EXPECT_EQ(g["name"], "bluntfinxyz");
    EXPECT_EQ(g["kind"], "curvilinear");
    EXPECT_EQ(g["vertices"], 40960);
    EXPECT_EQ(g["faces"], 115816);
    EXPECT_EQ(g["boundary_faces"], 2 * (31 * 31 + 39 * 31 + 39 * 31));
    EXPECT_EQ(g["cells"], nlohmann::json({{"hex", 37479}}));
    EXPECT_EQ(g["dims"], nlohmann::json({40, 32, 32}));
    EXPECT_NEAR(g["fields"]["density"]["min"].get<double>(), 0.1926, 1e-4);
    EXPECT_NEAR(g["fields"]["density"]["max"].get<double>(), 4.9775, 1e-4);
    EXPECT_EQ(g["fields"]["momentum"]["type"], "vector");
    EXPECT_TRUE(g["fields"].contains("pressure"));
    EXPECT_TRUE(g["fields"].contains("mach"));
    EXPECT_GT(g["bytes"].get<double>(), 40960.0 * 24);
    EXPECT_LT(g["bounds"]["min"][0].get<double>(), g["bounds"]["max"][0].get<double>());
    EXPECT_NEAR(g["attributes"]["mach"].get<double>(), 2.95, 1e-6);
}

TEST(CliInfo, BluntFinText) {
    const auto r = run_cli("info " + bluntfin_spec());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("vertices 40960, faces 115816 (6758 on the boundary), cells hex 37479"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("density"), std::string::npos);
}

TEST(CliInfo, TwoOverlappingBlocks) {
    const auto r = run_cli("info --json " + data("multi-bin.xyz") + "+" + data("multi-bin.q"));
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["grids"].size(), 2u);
    for (const auto& g : j["grids"]) {
        EXPECT_EQ(g["dims"], nlohmann::json({8, 12, 12}));
        EXPECT_EQ(g["vertices"], 8 * 12 * 12);
        EXPECT_EQ(g["cells"]["hex"], 7 * 11 * 11);
    }
    const auto& a = j["grids"][0]["bounds"];
    const auto& b = j["grids"][1]["bounds"];
    for (int axis = 0; axis < 3; ++axis) {
        EXPECT_LE(a["min"][axis].get<double>(), b["max"][axis].get<double>());
        EXPECT_LE(b["min"][axis].get<double>(), a["max"][axis].get<double>());
    }
    EXPECT_EQ(j["grids"][0]["name"], "multi-bin/1");
    EXPECT_EQ(j["grids"][1]["name"], "multi-bin/2");
}

TEST(CliErrors, MissingFile) {
    const auto r = run_cli("info /nonexistent/grid.xyz");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("/nonexistent/grid.xyz"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
}

TEST(CliErrors, TruncatedFile) {
    const auto path = std::filesystem::temp_directory_path() / "polyvol-truncated.xyz";
    {
        const std::string bytes = polyvol::testing::slurp(data("bluntfinxyz.bin"));
        std::ofstream(path, std::ios::binary).write(bytes.data(), 100000);
    }
    const auto r = run_cli("info " + path.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find(path.string()), std::string::npos) << r.err;
    std::filesystem::remove(path);
}

TEST(CliErrors, BadOptionValues) {
    EXPECT_EQ(run_cli("info --real-bytes 5 " + bluntfin_spec()).code, 2);
    EXPECT_EQ(run_cli("info --endian middle " + bluntfin_spec()).code, 2);
    EXPECT_EQ(run_cli("info").code, 2);              // no input
    EXPECT_EQ(run_cli("").code, 2);                  // no command
    EXPECT_EQ(run_cli("frobnicate x").code, 2);      // unknown command
    const auto r = run_cli("info " + data("bluntfinxyz.bin") + "+");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("empty file name"), std::string::npos) << r.err;
}

TEST(CliErrors, UnknownExtension) {
    const auto r = run_cli("info grid.unknownext");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("grid.unknownext"), std::string::npos) << r.err;
}

TEST(CliHelp, ExitsZero) {
    const auto r = run_cli("--help");
    EXPECT_EQ(r.code, 0);
    EXPECT_NE(r.out.find("info"), std::string::npos);
}

TEST(CliConvert, BluntFinRoundTripsThroughPlot3d) {
    const auto dir = std::filesystem::temp_directory_path() / ("polyvol-p3d-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string out = (dir / "fin.xyz").string();
    const auto c = run_cli("convert " + bluntfin_spec() + " " + out);
    ASSERT_EQ(c.code, 0) << c.err;
    ASSERT_TRUE(std::filesystem::exists(dir / "fin.q"));
    const auto a = nlohmann::json::parse(run_cli("info --json " + bluntfin_spec()).out)["grids"][0];
    const auto r = run_cli("info --json " + out + "+" + (dir / "fin.q").string());
    ASSERT_EQ(r.code, 0) << r.err;
    const auto b = nlohmann::json::parse(r.out)["grids"][0];
    EXPECT_EQ(b["faces"], a["faces"]);
    EXPECT_EQ(b["dims"], a["dims"]);
    EXPECT_EQ(b["bounds"], a["bounds"]);              // float32 values survive float64 exactly
    EXPECT_EQ(b["fields"]["density"], a["fields"]["density"]);
    EXPECT_EQ(b["fields"]["mach"], a["fields"]["mach"]);
    EXPECT_EQ(b["attributes"], a["attributes"]);
    // An unstructured grid cannot become PLOT3D: exit 2 and no file.
    const std::string tets = (dir / "tets.vtu").string();
    ASSERT_EQ(run_cli("tetrahedralize " + bluntfin_spec() + " " + tets).code, 0);
    const auto bad = run_cli("convert " + tets + " " + (dir / "tets.xyz").string());
    EXPECT_EQ(bad.code, 2);
    EXPECT_NE(bad.err.find("curvilinear blocks only"), std::string::npos) << bad.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "tets.xyz"));
    std::filesystem::remove_all(dir);
}

TEST(CliSurfaces, BoundaryExportedAndReadBackAsAnOpaqueSurface) {
    const auto dir = std::filesystem::temp_directory_path() / ("polyvol-surf-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string obj = (dir / "fin.obj").string();
    const auto c = run_cli("convert " + bluntfin_spec() + " " + obj);
    ASSERT_EQ(c.code, 0) << c.err;
    // The blunt fin repeats 39 points along its collapsed line: merged, and the faces along
    // it that have no area left go.
    // A surface holds no fields: what is not written is named (issue 19).
    EXPECT_EQ(c.err, "polyvol: " + obj +
                         ": not written (a surface file holds points and triangles): fields density, energy, mach, momentum, "
                         "pressure, velocity, velocity_magnitude; whole-grid data alpha, mach, reynolds, time\n"
                         "polyvol: " + obj +
                         ": 39 coincident boundary points merged; 38 faces left out as collapsed (under 3 corners)\n");
    const auto r = run_cli("info --json " + bluntfin_spec() + " " + obj);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["grids"].size(), 1u);
    ASSERT_EQ(j["surfaces"].size(), 1u);
    const auto& s = j["surfaces"][0];
    EXPECT_EQ(s["name"], "fin");
    EXPECT_EQ(s["triangles"], 2 * 6758 - 78);  // every boundary quad as two triangles, but the collapsed
    EXPECT_EQ(s["points"], 6760 - 39);         // the boundary's vertices, coincident ones merged
    // the boundary surface spans the grid (to float precision: OpenMesh reads float32)
    for (int axis = 0; axis < 3; ++axis) {
        EXPECT_NEAR(s["bounds"]["min"][axis].get<double>(), j["grids"][0]["bounds"]["min"][axis].get<double>(), 1e-5);
        EXPECT_NEAR(s["bounds"]["max"][axis].get<double>(), j["grids"][0]["bounds"]["max"][axis].get<double>(), 1e-5);
    }
    // STL has no shared vertices: reading merges repeated corners, to the same surface.
    const std::string stl = (dir / "fin.stl").string();
    ASSERT_EQ(run_cli("convert " + bluntfin_spec() + " " + stl).code, 0);
    const auto t = nlohmann::json::parse(run_cli("info --json " + stl).out)["surfaces"][0];
    EXPECT_EQ(t["points"], 6760 - 39);
    EXPECT_EQ(t["triangles"], 2 * 6758 - 78);
    EXPECT_NEAR(t["area"].get<double>(), s["area"].get<double>(), 1e-3);
    std::filesystem::remove_all(dir);
}

// Two separate tetrahedra, the second listed inside out, a cell field and a NaN vertex
// value: `info` lists the cell field as such (and how it renders), counts the NaN and the
// inverted cell.
TEST(CliInfo, CellFieldsNonFiniteValuesAndInvertedCells) {
    const auto dir = std::filesystem::temp_directory_path() / ("polyvol-info-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string path = (dir / "two.vtk").string();
    {
        std::ofstream f(path);
        f << "# vtk DataFile Version 3.0\ntwo tets\nASCII\nDATASET UNSTRUCTURED_GRID\n"
             "POINTS 8 double\n0 0 0  1 0 0  0 1 0  0 0 1\n5 0 0  6 0 0  5 1 0  5 0 1\n"
             "CELLS 2 10\n4 0 1 2 3\n4 4 5 7 6\nCELL_TYPES 2\n10\n10\n"
             "POINT_DATA 8\nSCALARS density double 1\nLOOKUP_TABLE default\n1 2 3 nan 5 6 7 8\n"
             "CELL_DATA 2\nSCALARS pressure double 1\nLOOKUP_TABLE default\n0.5 1.5\n";
    }
    const auto r = run_cli("info --json " + path);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto g = nlohmann::json::parse(r.out)["grids"][0];
    EXPECT_EQ(g["fields"]["density"]["association"], "vertex");
    EXPECT_EQ(g["fields"]["density"]["nonfinite"], 1);
    EXPECT_EQ(g["fields"]["density"]["min"], 1.0);
    EXPECT_EQ(g["fields"]["density"]["max"], 8.0);
    EXPECT_EQ(g["fields"]["pressure"]["association"], "cell");
    EXPECT_EQ(g["fields"]["pressure"]["nonfinite"], 0);
    EXPECT_EQ(g["fields"]["pressure"]["min"], 0.5);
    EXPECT_EQ(g["fields"]["pressure"]["max"], 1.5);
    EXPECT_NE(g["fields"]["pressure"]["rendered"].get<std::string>().find("averaged to vertices"), std::string::npos);
    EXPECT_EQ(g["cell_volumes"]["positive"], 1);
    EXPECT_EQ(g["cell_volumes"]["inverted"], 1);
    EXPECT_EQ(g["cell_volumes"]["flat"], 0);
    EXPECT_NEAR(g["cell_volumes"]["total"].get<double>(), 0.0, 1e-15);  // +1/6 - 1/6
    const auto t = run_cli("info " + path);
    ASSERT_EQ(t.code, 0) << t.err;
    EXPECT_NE(t.out.find("per cell, rendered averaged to vertices"), std::string::npos) << t.out;
    EXPECT_NE(t.out.find("(1 NaN or infinite"), std::string::npos) << t.out;
    EXPECT_NE(t.out.find("inverted 1"), std::string::npos) << t.out;
    std::filesystem::remove_all(dir);
}
