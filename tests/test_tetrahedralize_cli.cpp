// SPDX-License-Identifier: MIT
// `polyvol tetrahedralize`, end to end: the blunt fin split 5 and 6 per hexahedron, a surface
// and a CSV point set through TetGen, and errors as exit code 2 with one message.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

using polyvol::testing::bluntfin_spec;
using polyvol::testing::run_cli;

namespace {

std::filesystem::path temp(const std::string& name) {
    return std::filesystem::temp_directory_path() / ("polyvol-tetcli-" + std::to_string(::getpid()) + "-" + name);
}

#ifdef POLYVOL_HAVE_TETGEN
#define NEEDS_TETGEN() (void)0
#else
#define NEEDS_TETGEN() GTEST_SKIP() << "built without the TetGen helper (POLYVOL_WITH_TETGEN=OFF)"
#endif

nlohmann::json json_of(const polyvol::testing::CliResult& r) {
    EXPECT_EQ(r.code, 0) << r.err;
    return nlohmann::json::parse(r.out);
}

}  // namespace

TEST(TetrahedralizeCli, BluntFinFivePerHexahedron) {
    const auto out = temp("fin5.vtu");
    const auto j = json_of(run_cli("tetrahedralize " + bluntfin_spec() + " " + out.string() + " --json"));
    EXPECT_EQ(j["kind"], "split");
    EXPECT_EQ(j["tetrahedra"], 187395);
    EXPECT_EQ(j["input_points"], 40960);
    EXPECT_EQ(j["output_vertices"], 40960);
    // What was written reads back with the same count.
    const auto info = nlohmann::json::parse(run_cli("info " + out.string() + " --json").out);
    EXPECT_EQ(info["grids"][0]["cells"]["tet"], 187395);
    std::filesystem::remove(out);
}

TEST(TetrahedralizeCli, BluntFinSixPerHexahedron) {
    const auto out = temp("fin6.vtk");
    const auto j = json_of(run_cli("tetrahedralize " + bluntfin_spec() + " " + out.string() + " --split 6 --json"));
    EXPECT_EQ(j["tetrahedra"], 6 * 37479);
    EXPECT_EQ(j["tetrahedra"], 224874);
    EXPECT_EQ(j["split"], "6 per hexahedron (Kuhn)");
    std::filesystem::remove(out);
}

TEST(TetrahedralizeCli, SurfaceThroughTetGen) {
    NEEDS_TETGEN();
    const auto in = temp("cube.off"), out = temp("cube.vtu"), boundary = temp("cube-boundary.stl");
    std::ofstream(in) << "OFF\n8 6 12\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
                         "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 3 7 6 2\n4 0 4 7 3\n4 1 2 6 5\n";
    const auto j = json_of(run_cli("tetrahedralize " + in.string() + " " + out.string() +
                                   " --quality 1.4 --max-volume 0.02 --time-limit 60 --json"));
    EXPECT_EQ(j["kind"], "surface");
    EXPECT_EQ(j["input_points"], 8);
    EXPECT_EQ(j["tetgen_switches"], "pzQq1.4a0.02");
    EXPECT_GE(j["tetrahedra"].get<int>(), 50);
    EXPECT_GE(j["output_vertices"].get<int>(), 8);
    // The boundary of the mesh as a surface file.
    const auto b = json_of(run_cli("tetrahedralize " + in.string() + " " + boundary.string() + " --json"));
    EXPECT_TRUE(std::filesystem::exists(boundary));
    EXPECT_EQ(b["tetgen_switches"], "pzQq1.5");
    for (const auto& p : {in, out, boundary}) std::filesystem::remove(p);
}

TEST(TetrahedralizeCli, CsvPointsThroughTetGen) {
    NEEDS_TETGEN();
    const auto in = temp("points.csv"), out = temp("points.vtu");
    std::ofstream(in) << "x,y,z,temperature\n0,0,0,1\n1,0,0,2\n1,1,0,3\n0,1,0,4\n0,0,1,5\n1,0,1,6\n1,1,1,7\n0,1,1,8\n"
                         "0.5,0.5,0.5,9\n";
    const auto j = json_of(run_cli("tetrahedralize " + in.string() + " " + out.string() + " --json"));
    EXPECT_EQ(j["kind"], "delaunay");
    EXPECT_EQ(j["input_points"], 9);
    EXPECT_EQ(j["output_vertices"], 9);
    EXPECT_EQ(j["tetrahedra"], 12);
    const auto info = nlohmann::json::parse(run_cli("info " + out.string() + " --json").out);
    EXPECT_EQ(info["grids"][0]["fields"]["temperature"]["max"], 9.0);
    // With bounds: a second TetGen run refines inside the convex hull.
    const auto q = json_of(run_cli("tetrahedralize " + in.string() + " " + out.string() +
                                   " --quality 1.5 --max-volume 0.01 --json"));
    EXPECT_EQ(q["tetgen_switches"], "zQ then pzQq1.5a0.01 in the convex hull");
    EXPECT_GE(q["tetrahedra"].get<int>(), 100);
    EXPECT_GT(q["output_vertices"].get<int>(), 9);
    for (const auto& p : {in, out}) std::filesystem::remove(p);
}

TEST(TetrahedralizeCli, BluntFinVerticesDelaunayAfterMerging) {
    NEEDS_TETGEN();
    const auto out = temp("finpoints.vtu");
    auto r = run_cli("tetrahedralize " + bluntfin_spec() + " " + out.string() + " --points");
    EXPECT_EQ(r.code, 2);  // the grid repeats points along its collapsed line
    EXPECT_NE(r.err.find("are equal"), std::string::npos) << r.err;
    const auto j = json_of(run_cli("tetrahedralize " + bluntfin_spec() + " " + out.string() +
                                   " --points --merge-points --time-limit 120 --json"));
    EXPECT_EQ(j["kind"], "delaunay");
    EXPECT_EQ(j["input_points"], 40960);
    EXPECT_EQ(j["output_vertices"].get<int>() + j["merged_points"].get<int>(), 40960);
    EXPECT_GT(j["merged_points"].get<int>(), 0);
    EXPECT_GT(j["tetrahedra"].get<int>(), 100000);
    const auto info = nlohmann::json::parse(run_cli("info " + out.string() + " --json").out);
    EXPECT_TRUE(info["grids"][0]["fields"].contains("density"));
    EXPECT_TRUE(info["grids"][0]["fields"].contains("momentum_x"));
    std::filesystem::remove(out);
}

TEST(TetrahedralizeCli, ErrorsAreExitCodeTwoWithOneMessage) {
    NEEDS_TETGEN();
    const auto in = temp("bad.csv"), out = temp("bad.vtu");
    std::ofstream(in) << "x,y,z\n0,0,0\n1,0\n";
    auto r = run_cli("tetrahedralize " + in.string() + " " + out.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find(in.string() + ": line 3: expected 3 fields"), std::string::npos) << r.err;

    std::ofstream(in) << "x,y,z\n0,0,0\n1,0,0\n0,1,0\n1,1,0\n";  // coplanar
    r = run_cli("tetrahedralize " + in.string() + " " + out.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("coplanar"), std::string::npos) << r.err;

    r = run_cli("tetrahedralize " + in.string() + " " + out.string() + " --quality 0.5");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("radius-edge bound must be above 1"), std::string::npos) << r.err;

    r = run_cli("tetrahedralize " + bluntfin_spec() + " " + out.string() + " --quality 2");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("split without TetGen"), std::string::npos) << r.err;

    r = run_cli("tetrahedralize " + bluntfin_spec() + " " + temp("fin.xyz").string());
    EXPECT_EQ(r.code, 2);

    std::ofstream(in) << "x,y,z\n0,0,0\n1,0,0\n0,1,0\n0,0,1\n";
    ::setenv("POLYVOL_TETGEN", "/nonexistent", 1);  // inherited by the polyvol run_cli starts
    r = run_cli("tetrahedralize " + in.string() + " " + out.string());
    ::unsetenv("POLYVOL_TETGEN");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("POLYVOL_TETGEN names no executable file: /nonexistent"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
    std::filesystem::remove(in);
    std::filesystem::remove(out);
}

namespace {
/// One hexahedron (a 2 x 2 x 2 block) whose corner (0, 1, 0) is pulled to (0.4, 0.6, 0.5):
/// the 5 split (even parity) turns one tetrahedron over, the 6 split (Kuhn) none.
std::filesystem::path warped_hexahedron() {
    const auto p = std::filesystem::temp_directory_path() / ("polyvol_warped_hex_" + std::to_string(::getpid()) + ".vtk");
    std::ofstream o(p);
    o << "# vtk DataFile Version 3.0\nwarped\nASCII\nDATASET STRUCTURED_GRID\nDIMENSIONS 2 2 2\nPOINTS 8 double\n"
         "0 0 0\n1 0 0\n0.4 0.6 0.5\n1 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n";
    return p;
}
}  // namespace

TEST(TetrahedralizeCli, AWarpedHexahedronIsSplitSoThatNoTetrahedronTurnsOver) {
    const auto in = warped_hexahedron();
    const auto out = in.string() + ".vtu";
    const auto r = run_cli("tetrahedralize " + in.string() + " " + out + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["split"], "6 per hexahedron (Kuhn)");
    EXPECT_EQ(j["tetrahedra"], 6);
    EXPECT_EQ(j["inverted_tetrahedra"], 0);
    EXPECT_NE(r.err.find("the 5 split turns 1 tetrahedra over; split 6 per hexahedron instead (0)"), std::string::npos)
        << r.err;
    // Asked for, the 5 split is kept, and what it turns over is said.
    const auto five = run_cli("tetrahedralize " + in.string() + " " + out + " --split 5 --json");
    ASSERT_EQ(five.code, 0) << five.err;
    const auto j5 = nlohmann::json::parse(five.out);
    EXPECT_EQ(j5["tetrahedra"], 5);
    EXPECT_EQ(j5["inverted_tetrahedra"], 1);
    EXPECT_NE(five.err.find("1 of 5 tetrahedra inverted"), std::string::npos) << five.err;
    EXPECT_NE(five.err.find("try the other --split"), std::string::npos) << five.err;
    // An unwarped block: the 5 split, nothing said.
    const auto fin = run_cli("tetrahedralize " + bluntfin_spec() + " " + out + " --json");
    ASSERT_EQ(fin.code, 0) << fin.err;
    EXPECT_EQ(nlohmann::json::parse(fin.out)["split"], "5 per hexahedron (parity)");
    EXPECT_EQ(fin.err.find("inverted"), std::string::npos) << fin.err;
}
