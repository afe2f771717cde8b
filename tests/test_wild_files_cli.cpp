// SPDX-License-Identifier: MIT
// Files from the wild, end to end: what `info` and `convert` say and count (--json
// "read_counts") of boundary cells beside the volume and of linear cells listing quadratic
// points; non-manifold surfaces in one note; every surface extension written and read back;
// a volume whose coincident points were never merged gives a closed boundary that
// `tetrahedralize` meshes again. Fixtures: tests/data (hand-written).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

using polyvol::testing::run_cli;

namespace {

std::string fixture(const std::string& name) { return std::string(POLYVOL_TEST_DATA_DIR) + "/" + name; }

std::filesystem::path temp(const std::string& name) {
    return std::filesystem::temp_directory_path() / ("polyvol-wild-" + std::to_string(::getpid()) + "-" + name);
}

#ifdef POLYVOL_HAVE_TETGEN
#define NEEDS_TETGEN() (void)0
#else
#define NEEDS_TETGEN() GTEST_SKIP() << "built without the TetGen helper (POLYVOL_WITH_TETGEN=OFF)"
#endif

nlohmann::json json_of(const polyvol::testing::CliResult& r) {
    EXPECT_EQ(r.code, 0) << r.err;
    return r.code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json::object();
}

std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

const nlohmann::json tets_counts = {{"lines_dropped", 3}, {"points_dropped", 2}, {"surface_cells", 6}, {"surface_triangles", 6}};

}  // namespace

TEST(WildFilesCli, InfoCountsWhatGmshFilesSetAside) {
    for (const char* name : {"tets_boundary41.msh", "tets_boundary22.msh", "tets_boundary.vtk"}) {
        const auto r = run_cli("info " + fixture(name) + " --json");
        const auto j = json_of(r);
        ASSERT_EQ(j["grids"].size(), 1u) << name;
        EXPECT_EQ(j["grids"][0]["cells"], (nlohmann::json{{"tet", 2}})) << name;
        EXPECT_EQ(j["grids"][0]["read_counts"], tets_counts) << name;
        ASSERT_EQ(j["surfaces"].size(), 1u) << name;
        EXPECT_EQ(j["surfaces"][0]["triangles"], 6) << name;
        EXPECT_EQ(j["surfaces"][0]["points"], 5) << name;
        EXPECT_EQ(lines(r.err), 1u) << r.err;
        EXPECT_EQ(r.err.rfind("polyvol: " + fixture(name) + ": 6 triangles kept as a surface, 3 lines and 2 points dropped", 0), 0u)
            << r.err;
    }
}

TEST(WildFilesCli, ConvertWritesTheVolumeAndSaysTheSurfaceIsNot) {
    const auto out = temp("tets.vtu");
    const auto r = run_cli("convert " + fixture("tets_boundary.vtk") + " " + out.string() + " --json");
    const auto j = json_of(r);
    EXPECT_EQ(j["grids"][0]["cells"], (nlohmann::json{{"tet", 2}}));
    EXPECT_EQ(j["grids"][0]["read_counts"], tets_counts);
    EXPECT_NE(r.err.find("polyvol: " + out.string() +
                         ": surface 'tets_boundary' (5 points, 6 triangles) is not written: a vtu file holds volume "
                         "grids; write it to a surface format (.obj .ply .stl .off) or beside them in a .vtm\n"),
              std::string::npos)
        << r.err;
    ASSERT_EQ(j["surfaces_not_written"].size(), 1u);
    EXPECT_EQ(j["surfaces_not_written"][0]["triangles"], 6);
    EXPECT_EQ(lines(r.err), 2u) << r.err;  // what the reader set aside, what the writer left out
    // The volume cells' fields went through: gmsh:physical 10 and 11, quality 0.5 and 0.25.
    const auto info = json_of(run_cli("info " + out.string() + " --json"));
    EXPECT_EQ(info["grids"][0]["cells"], (nlohmann::json{{"tet", 2}}));
    EXPECT_EQ(info["grids"][0]["fields"]["quality"]["min"], 0.25);
    EXPECT_EQ(info["grids"][0]["fields"]["quality"]["max"], 0.5);
    EXPECT_EQ(info["grids"][0]["fields"]["temperature"]["max"], 6.0);
    EXPECT_FALSE(info["grids"][0].contains("read_counts"));
    EXPECT_EQ(info["surfaces"].size(), 0u);
    std::filesystem::remove(out);
}

TEST(WildFilesCli, FileOfSurfaceCellsOnlyIsASurface) {
    const auto in = temp("boundary_only.msh"), vtu = temp("boundary_only.vtu"), obj = temp("boundary_only.obj");
    std::ofstream(in) << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n"
                         "$Elements\n5\n1 2 2 0 1 1 3 2\n2 2 2 0 1 1 2 4\n3 2 2 0 1 1 4 3\n4 2 2 0 1 2 3 4\n5 1 2 0 1 1 2\n"
                         "$EndElements\n";
    const auto j = json_of(run_cli("info " + in.string() + " --json"));
    EXPECT_EQ(j["grids"].size(), 0u);
    ASSERT_EQ(j["surfaces"].size(), 1u);
    EXPECT_EQ(j["surfaces"][0]["triangles"], 4);
    EXPECT_EQ(j["surfaces"][0]["read_counts"],
              (nlohmann::json{{"lines_dropped", 1}, {"surface_cells", 4}, {"surface_triangles", 4}}));
    // No volume to write into a volume format: exit 2 naming the output; a surface format takes it.
    const auto r = run_cli("convert " + in.string() + " " + vtu.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find(vtu.string() + ": the inputs hold no volume grid to write, only surfaces"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(vtu));
    const auto w = run_cli("convert " + in.string() + " " + obj.string());
    EXPECT_EQ(w.code, 0) << w.err;
    EXPECT_EQ(w.out, "wrote " + obj.string() + " (surface): 1 surface, 4 points, 4 triangles\n");
    const auto s = json_of(run_cli("info " + obj.string() + " --json"));
    EXPECT_EQ(s["surfaces"][0]["triangles"], 4);
    EXPECT_DOUBLE_EQ(s["surfaces"][0]["area"].get<double>(), 1.5 + std::sqrt(3.0) / 2.0);
    for (const auto& p : {in, vtu, obj}) std::filesystem::remove(p);
}

TEST(WildFilesCli, LinearCellsListingQuadraticPointsConvert) {
    const auto out = temp("hex20.vtk");
    const auto r = run_cli("convert " + fixture("hex20_wedge15.vtu") + " " + out.string() + " --json");
    const auto j = json_of(r);
    EXPECT_EQ(j["grids"][0]["cells"], (nlohmann::json{{"hex", 1}, {"wedge", 1}}));
    EXPECT_EQ(j["grids"][0]["vertices"], 35);
    EXPECT_EQ(j["grids"][0]["read_counts"],
              (nlohmann::json{{"cells_read_by_corners", 2}, {"surface_cells", 1}, {"surface_triangles", 2}}));
    EXPECT_NE(r.err.find(": 1 hexahedron lists 20 points: read by its 8 corners; 1 wedge lists 15 points: read by its 6 corners"),
              std::string::npos)
        << r.err;
    const auto info = json_of(run_cli("info " + out.string() + " --json"));
    EXPECT_EQ(info["grids"][0]["cell_volumes"]["total"], 1.5);
    EXPECT_EQ(info["grids"][0]["cells"], (nlohmann::json{{"hex", 1}, {"wedge", 1}}));
    EXPECT_EQ(info["grids"][0]["vertices"], 35);  // the mid-edge points stay, unused
    std::filesystem::remove(out);
}

TEST(WildFilesCli, BadCellStillExitsTwoNamingFileAndLine) {
    const auto in = temp("bad_type.vtk");
    std::ofstream(in) << "# vtk DataFile Version 4.2\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 float\n"
                         "0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 2 7\n4 0 1 2 3\n1 3\nCELL_TYPES 2\n10\n11\n";
    const auto r = run_cli("info " + in.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find(in.string() + ": line 12: cell 1 has VTK cell type 11, which is no cell polyvol reads"),
              std::string::npos)
        << r.err;
    std::filesystem::remove(in);
}

TEST(WildFilesCli, NonManifoldSurfacesInOneNote) {
    const auto off = run_cli("info " + fixture("nonmanifold.off") + " --json");
    const auto j = json_of(off);
    EXPECT_EQ(lines(off.err), 1u) << off.err;
    EXPECT_EQ(off.err, "polyvol: " + fixture("nonmanifold.off") +
                           ": not a manifold surface: 1 face at a complex edge kept apart, with copies of their "
                           "corners; 1 face with a repeated or invalid corner dropped\n");
    EXPECT_EQ(j["surfaces"][0]["triangles"], 3);
    EXPECT_EQ(j["surfaces"][0]["read_counts"], (nlohmann::json{{"complex_edges", 1},
                                                               {"complex_vertices", 0},
                                                               {"faces_dropped", 1},
                                                               {"faces_kept_apart", 1}}));
    const auto obj = run_cli("info " + fixture("nonmanifold.obj") + " --json");
    const auto k = json_of(obj);
    // Two closed tetrahedra that share vertex 1 only: the second one's three faces there.
    EXPECT_EQ(obj.err, "polyvol: " + fixture("nonmanifold.obj") +
                           ": not a manifold surface: 3 faces at a complex vertex kept apart, with copies of their "
                           "corners\n");
    EXPECT_EQ(k["surfaces"][0]["read_counts"],
              (nlohmann::json{{"complex_edges", 0}, {"complex_vertices", 3}, {"faces_kept_apart", 3}}));
    EXPECT_EQ(k["surfaces"][0]["points"], 16);  // 7 and three copies of each kept-apart face's corners
    EXPECT_EQ(k["surfaces"][0]["triangles"], 8);
    EXPECT_EQ(k["surfaces"][0]["area"], 2 * (1.5 + std::sqrt(3.0) / 2.0));
}

TEST(WildFilesCli, EverySurfaceExtensionRoundTrips) {
    const auto in = temp("cube.off");
    std::ofstream(in) << "OFF\n8 6 12\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
                         "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 3 7 6 2\n4 0 4 7 3\n4 1 2 6 5\n";
    for (const char* ext : {".off", ".obj", ".ply", ".stl"}) {
        const auto out = temp(std::string("cube-out") + ext);
        const auto r = run_cli("convert " + in.string() + " " + out.string());
        EXPECT_EQ(r.code, 0) << ext << ": " << r.err;
        const auto j = json_of(run_cli("info " + out.string() + " --json"));
        ASSERT_EQ(j["surfaces"].size(), 1u) << ext;
        EXPECT_EQ(j["surfaces"][0]["triangles"], 12) << ext;
        EXPECT_EQ(j["surfaces"][0]["points"], 8) << ext;  // STL's repeated corners merged on reading
        EXPECT_EQ(j["surfaces"][0]["area"], 6.0) << ext;
        std::filesystem::remove(out);
    }
    std::filesystem::remove(in);
}

TEST(WildFilesCli, MultiBlockBoundaryIsClosedAndMeshesAgain) {
    NEEDS_TETGEN();
    const auto surface = temp("two_blocks.obj"), mesh = temp("two_blocks.vtu");
    const auto r = run_cli("convert " + fixture("two_blocks.vtm") + " " + surface.string());
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "polyvol: " + surface.string() + ": not written (a surface file holds points and triangles): fields x\n" +
                         "polyvol: " + surface.string() +
                         ": 4 coincident boundary points merged; 2 faces between them left out (inner walls)\n");
    const auto s = json_of(run_cli("info " + surface.string() + " --json"));
    EXPECT_EQ(s["surfaces"][0]["points"], 12);
    EXPECT_EQ(s["surfaces"][0]["triangles"], 20);
    EXPECT_EQ(s["surfaces"][0]["area"], 10.0);
    const auto t = json_of(run_cli("tetrahedralize " + surface.string() + " " + mesh.string() + " --json"));
    EXPECT_EQ(t["kind"], "surface");
    EXPECT_EQ(t["input_points"], 12);
    const auto info = json_of(run_cli("info " + mesh.string() + " --json"));
    EXPECT_DOUBLE_EQ(info["grids"][0]["cell_volumes"]["total"].get<double>(), 2.0);
    EXPECT_EQ(info["grids"][0]["cell_volumes"]["inverted"], 0);
    for (const auto& p : {surface, mesh}) std::filesystem::remove(p);
}

TEST(WildFilesCli, PartitionedVtuBoundaryMeshesAgain) {
    NEEDS_TETGEN();
    // Two pieces that each repeat the five points: the tetrahedra share no point until merged.
    const auto surface = temp("tets.stl"), mesh = temp("tets.vtu");
    const auto r = run_cli("convert " + fixture("tets_boundary.vtu") + " " + surface.string());
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find(": 3 coincident boundary points merged; 2 faces between them left out (inner walls)\n"), std::string::npos)
        << r.err;
    const auto s = json_of(run_cli("info " + surface.string() + " --json"));
    EXPECT_EQ(s["surfaces"][0]["points"], 5);
    EXPECT_EQ(s["surfaces"][0]["triangles"], 6);
    const auto t = json_of(run_cli("tetrahedralize " + surface.string() + " " + mesh.string() + " --json"));
    EXPECT_EQ(t["kind"], "surface");
    const auto info = json_of(run_cli("info " + mesh.string() + " --json"));
    EXPECT_DOUBLE_EQ(info["grids"][0]["cell_volumes"]["total"].get<double>(), 0.5);
    for (const auto& p : {surface, mesh}) std::filesystem::remove(p);
}

TEST(WildFilesCli, RepeatedPointsErrorNamesMergePoints) {
    NEEDS_TETGEN();
    const auto in = temp("repeated.csv"), out = temp("repeated.vtu");
    std::ofstream(in) << "x,y,z\n0,0,0\n1,0,0\n0,1,0\n0,0,1\n1,0,0\n";
    const auto r = run_cli("tetrahedralize " + in.string() + " " + out.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("points 1 and 4 are equal (1.000000, 0.000000, 0.000000); remove repeated points before "
                         "tetrahedralizing (polyvol tetrahedralize --merge-points keeps the first of each)"),
              std::string::npos)
        << r.err;
    const auto j = json_of(run_cli("tetrahedralize " + in.string() + " " + out.string() + " --merge-points --json"));
    EXPECT_EQ(j["merged_points"], 1);
    EXPECT_EQ(j["tetrahedra"], 1);
    for (const auto& p : {in, out}) std::filesystem::remove(p);
}
