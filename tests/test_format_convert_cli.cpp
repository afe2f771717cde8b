// SPDX-License-Identifier: MIT
// `polyvol convert` end to end: formats by extension, --json, --field, scenes to .vtm, and
// failures (exit code 2, the file and position named, no output file).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "polyvol/convert/scene_io.hpp"
#include "polyvol/convert/vtk_xml.hpp"
#include "polyvol/mesh/cell_volume.hpp"
#include "test_format_util.hpp"

namespace {

using polyvol::testing::run_cli;
namespace test = polyvol::test;

const char* tet_vtk = R"(# vtk DataFile Version 3.0
one tetrahedron
ASCII
DATASET UNSTRUCTURED_GRID
POINTS 4 double
0 0 0 1 0 0 0 1 0 0 0 1
CELLS 1 5
4 0 1 2 3
CELL_TYPES 1
10
CELL_DATA 1
SCALARS p double 1
LOOKUP_TABLE default
0.75
POINT_DATA 4
SCALARS t double 1
LOOKUP_TABLE default
1 2 3 4
VECTORS v double
1 0 0 0 1 0 0 0 1 1 1 1
)";

TEST(ConvertCli, VtkToVtuJson) {
    const std::string in = test::write_file("cli_tet.vtk", tet_vtk);
    const std::string out = test::temp_path("cli_tet.vtu");
    std::filesystem::remove(out);
    const auto r = run_cli("convert " + in + " " + out + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["format"], "vtu");
    ASSERT_EQ(j["grids"].size(), 1u);
    EXPECT_EQ(j["grids"][0]["vertices"], 4);
    EXPECT_EQ(j["grids"][0]["cells"], nlohmann::json({{"tet", 1}}));
    const polyvol::Grid g = polyvol::read_vtk_xml(out);
    EXPECT_EQ(g.vertex_properties.get<double>("t"), (std::vector<double>{1, 2, 3, 4}));
    EXPECT_EQ(g.cell_properties.get<double>("p"), (std::vector<double>{0.75}));
}

TEST(ConvertCli, FieldSelectionAndFormatOption) {
    const std::string in = test::write_file("cli_tet2.vtk", tet_vtk);
    const std::string out = test::temp_path("cli_tet2.data");
    const auto r = run_cli("convert " + in + " " + out + " --format gmsh --field t --encoding ascii");
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string spec[1] = {out};
    polyvol::LoadOptions lo;
    lo.format = polyvol::FileFormat::gmsh;
    const auto scene = polyvol::load_scene(spec, lo);
    const auto& g = scene.grids()[0];
    EXPECT_TRUE(g.vertex_properties.contains("t"));
    EXPECT_FALSE(g.vertex_properties.contains("v"));
    EXPECT_FALSE(g.cell_properties.contains("p"));
    const auto bad = run_cli("convert " + in + " " + test::temp_path("cli_nofield.vtu") + " --field nope");
    EXPECT_EQ(bad.code, 2);
    EXPECT_NE(bad.err.find("no vertex or cell field 'nope'"), std::string::npos) << bad.err;
}

TEST(ConvertCli, CompressionLevel) {
    const std::string in = test::write_file("cli_level.vtk", tet_vtk);
    for (const char* level : {"0", "1", "12"}) {
        SCOPED_TRACE(level);
        const std::string out = test::temp_path(std::string("cli_level") + level + ".vtu");
        const auto r = run_cli("convert " + in + " " + out + " --encoding compressed --compression-level " + level);
        ASSERT_EQ(r.code, 0) << r.err;
        const polyvol::Grid g = polyvol::read_vtk_xml(out);
        EXPECT_EQ(g.vertex_properties.get<double>("t"), (std::vector<double>{1, 2, 3, 4}));
        EXPECT_EQ(g.positions[3], glm::dvec3(0, 0, 1));
    }
    const std::string none = test::temp_path("cli_level13.vtu");
    std::filesystem::remove(none);
    const auto bad = run_cli("convert " + in + " " + none + " --encoding compressed --compression-level 13");
    EXPECT_EQ(bad.code, 2);
    EXPECT_NE(bad.err.find("--compression-level"), std::string::npos) << bad.err;
    EXPECT_FALSE(std::filesystem::exists(none));
}

/// tet_vtk with a second tetrahedron `cell` ("4 a b c d") and its cell value 0.5.
std::string tet_vtk_with_second_cell(const std::string& cell) {
    std::string vtk = tet_vtk;
    vtk.replace(vtk.find("CELLS 1 5\n4 0 1 2 3"), 19, "CELLS 2 10\n4 0 1 2 3 " + cell);
    vtk.replace(vtk.find("CELL_TYPES 1\n10"), 15, "CELL_TYPES 2\n10 10");
    vtk.replace(vtk.find("CELL_DATA 1"), 11, "CELL_DATA 2");
    vtk.replace(vtk.find("0.75\n"), 5, "0.75 0.5\n");
    return vtk;
}

TEST(ConvertCli, CellsWithARepeatedVertexAreCounted) {
    const std::string vtk = tet_vtk_with_second_cell("4 0 2 2 3");
    const std::string in = test::write_file("cli_repeated.vtk", vtk);
    const std::string out = test::temp_path("cli_repeated_out.vtk");
    const auto r = run_cli("convert " + in + " " + out + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("grid 'cli_repeated' has 1 cells that list a vertex twice (the first: cell 1)"), std::string::npos)
        << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["grids"][0]["cells_with_repeated_vertices"], 1);
    const auto fine = run_cli("convert " + test::write_file("cli_fine.vtk", tet_vtk) + " " + out + " --json");
    ASSERT_EQ(fine.code, 0) << fine.err;
    EXPECT_EQ(nlohmann::json::parse(fine.out)["grids"][0]["cells_with_repeated_vertices"], 0);
    EXPECT_EQ(fine.err.find("twice"), std::string::npos) << fine.err;
}

// Inverted cells pass through a conversion (the file says so) but are said: a warning
// naming the first, and counts in --json. The tetrahedron (0 2 1 3) is the upright one
// mirrored.
TEST(ConvertCli, InvertedCellsAreCounted) {
    const std::string vtk = tet_vtk_with_second_cell("4 0 2 1 3");
    const std::string in = test::write_file("cli_inverted.vtk", vtk);
    const std::string out = test::temp_path("cli_inverted_out.vtu");
    const auto r = run_cli("convert " + in + " " + out + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("grid 'cli_inverted' has 1 inverted cells, of negative volume (the first: cell 1)"),
              std::string::npos)
        << r.err;
    const auto v = nlohmann::json::parse(r.out)["grids"][0]["cell_volumes"];
    EXPECT_EQ(v["positive"], 1);
    EXPECT_EQ(v["inverted"], 1);
    EXPECT_EQ(v["flat"], 0);
    EXPECT_NEAR(v["total"].get<double>(), 0.0, 1e-15);
    EXPECT_TRUE(std::filesystem::exists(out));  // written all the same
    const auto fine = run_cli("convert " + test::write_file("cli_upright.vtk", tet_vtk) + " " + out + " --json");
    ASSERT_EQ(fine.code, 0) << fine.err;
    EXPECT_EQ(nlohmann::json::parse(fine.out)["grids"][0]["cell_volumes"]["inverted"], 0);
    EXPECT_EQ(fine.err.find("inverted"), std::string::npos) << fine.err;
}

TEST(ConvertCli, SeveralInputsToVtm) {
    const std::string a = test::write_file("cli_a.vtk", tet_vtk);
    const std::string b = test::write_file("cli_b.vtk", tet_vtk);
    const std::string out = test::temp_path("cli_scene.vtm");
    const auto r = run_cli("convert " + a + " " + b + " " + out);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto grids = polyvol::read_vtm(out);
    ASSERT_EQ(grids.size(), 2u);
    EXPECT_EQ(grids[0].name, "cli_a");
    EXPECT_EQ(grids[1].name, "cli_b");
    const auto one = run_cli("convert " + a + " " + b + " " + test::temp_path("cli_two.vtu"));
    EXPECT_EQ(one.code, 2);
    EXPECT_NE(one.err.find("write .vtm"), std::string::npos) << one.err;
}

TEST(ConvertCli, BluntFinToVts) {
    const std::string out = test::temp_path("cli_bluntfin.vts");
    const auto r = run_cli("convert " + polyvol::testing::bluntfin_spec() + " " + out + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const polyvol::Grid g = polyvol::read_vtk_xml(out);
    EXPECT_EQ(g.kind, polyvol::GridKind::curvilinear);
    EXPECT_EQ(g.dims, (std::array<polyvol::Index, 3>{40, 32, 32}));
    EXPECT_TRUE(g.vertex_properties.contains("density"));
    // The block's cells, checked without faces, as `info` checks the Grid: all 39 * 31 * 31
    // upright (the fin cuts none out of the file's block).
    const auto v = nlohmann::json::parse(r.out)["grids"][0]["cell_volumes"];
    EXPECT_EQ(v["positive"], 39 * 31 * 31);
    EXPECT_EQ(v["flat"], 0);
    EXPECT_EQ(v["inverted"], 0);
    EXPECT_EQ(v["total"].get<double>(), polyvol::check_cell_volumes(g).total);
    EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
}

TEST(ConvertCli, BadInputExitsTwoWithoutOutput) {
    std::string truncated = tet_vtk;
    truncated.resize(truncated.find("CELL_TYPES"));
    const std::string in = test::write_file("cli_trunc.vtk", truncated);
    const std::string out = test::temp_path("cli_trunc.vtu");
    std::filesystem::remove(out);
    const auto r = run_cli("convert " + in + " " + out);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find(in + ": line "), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));

    const std::string liar = test::write_file("cli_liar.msh", tet_vtk);  // VTK text behind a .msh name
    const auto m = run_cli("convert " + liar + " " + out);
    EXPECT_EQ(m.code, 2);
    EXPECT_NE(m.err.find("does not start like a gmsh file"), std::string::npos) << m.err;
    EXPECT_FALSE(std::filesystem::exists(out));

    const auto e = run_cli("convert " + in + " " + test::temp_path("cli_out.xyz9"));
    EXPECT_EQ(e.code, 2);
}

}  // namespace

TEST(ConvertCli, ASurfaceAVolumeFormatCannotHoldIsNamed) {
    // The blunt fin and its boundary as an STL: a .vtm holds the grid; the surface is named
    // as not written, on stderr and in --json, and the exit is 0 (the grid is written whole).
    const std::string fin = polyvol::testing::data("bluntfinxyz.bin") + "+" + polyvol::testing::data("bluntfinq.bin");
    const std::string stl = test::temp_path("cli_fin_boundary.stl");
    ASSERT_EQ(run_cli("convert " + fin + " " + stl).code, 0);
    const std::string out = test::temp_path("cli_fin_and_surface.vtm");
    // A .vtm holds both: the surface as a PolyData block, read back as the same triangles.
    const auto r = run_cli("convert " + fin + " " + stl + " " + out + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["grids"].size(), 1u);
    EXPECT_TRUE(j["surfaces_not_written"].empty());
    EXPECT_EQ(r.err, "");
    const auto text = run_cli("convert " + fin + " " + stl + " " + out);
    EXPECT_EQ(text.out, "wrote " + out + " (vtm): 1 grid, 40960 vertices, 37479 cells, 1 surface\n");
    const polyvol::Scene back = polyvol::load_scene(std::vector<std::string>{out});
    const polyvol::Scene boundary = polyvol::load_scene(std::vector<std::string>{stl});
    ASSERT_EQ(back.size(), 1u);
    ASSERT_EQ(back.surfaces().size(), 1u);
    EXPECT_EQ(back.surfaces()[0].name, "cli_fin_boundary");
    EXPECT_EQ(back.surfaces()[0].triangles, boundary.surfaces()[0].triangles);
    EXPECT_EQ(back.surfaces()[0].positions, boundary.surfaces()[0].positions);
    // PLOT3D holds blocks only: the surface is named as not written.
    const auto p3 = run_cli("convert " + fin + " " + stl + " " + test::temp_path("cli_fin_and_surface.xyz") + " --json");
    ASSERT_EQ(p3.code, 0) << p3.err;
    const auto jp = nlohmann::json::parse(p3.out);
    ASSERT_EQ(jp["surfaces_not_written"].size(), 1u);
    EXPECT_EQ(jp["surfaces_not_written"][0]["name"], "cli_fin_boundary");
    EXPECT_EQ(jp["surfaces_not_written"][0]["triangles"], 13438);
    EXPECT_NE(p3.err.find("surface 'cli_fin_boundary' (6721 points, 13438 triangles) is not written: a plot3d file holds "
                          "volume grids"), std::string::npos) << p3.err;
    // A surface file written as the grids' boundary holds no other surface: named the same way.
    const auto ply = run_cli("convert " + fin + " " + stl + " " + test::temp_path("cli_fin_and_surface.ply") + " --json");
    ASSERT_EQ(ply.code, 0) << ply.err;
    const auto jply = nlohmann::json::parse(ply.out);
    ASSERT_EQ(jply["surfaces_not_written"].size(), 1u);
    EXPECT_EQ(jply["surfaces_not_written"][0]["name"], "cli_fin_boundary");
    EXPECT_EQ(jply["surface_written"]["triangles"], 13438);
    EXPECT_NE(ply.err.find("surface 'cli_fin_boundary' (6721 points, 13438 triangles) is not written: the file holds the "
                           "grids' boundary"), std::string::npos) << ply.err;
    // .vtu too, from load_meshes' path.
    const auto vtu = run_cli("convert " + fin + " " + stl + " " + test::temp_path("cli_fin_and_surface.vtu") + " --json");
    ASSERT_EQ(vtu.code, 0) << vtu.err;
    EXPECT_EQ(nlohmann::json::parse(vtu.out)["surfaces_not_written"].size(), 1u);
    EXPECT_NE(vtu.err.find("is not written: a vtu file holds volume grids"), std::string::npos) << vtu.err;
    // A grid alone: nothing to name.
    const auto alone = run_cli("convert " + fin + " " + out + " --json");
    ASSERT_EQ(alone.code, 0) << alone.err;
    EXPECT_TRUE(nlohmann::json::parse(alone.out)["surfaces_not_written"].empty());
    EXPECT_EQ(alone.err.find("is not written"), std::string::npos) << alone.err;
}

TEST(ConvertCli, ASurfaceFileReportsWhatItHolds) {
    // The blunt fin to STL: the file holds its boundary, x, y, z only. The summary gives the
    // boundary's counts (not the volume's), and every note is in --json as it is on stderr.
    const std::string fin = polyvol::testing::data("bluntfinxyz.bin") + "+" + polyvol::testing::data("bluntfinq.bin");
    const std::string stl = test::temp_path("cli_fin_summary.stl");
    const auto r = run_cli("convert " + fin + " " + stl + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["surface_written"], (nlohmann::json{{"points", 6721}, {"triangles", 13438}, {"of", "boundary"}}));
    ASSERT_EQ(j["notes"].size(), 2u);
    std::string err;
    for (const auto& n : j["notes"]) {
        EXPECT_EQ(n["file"], stl);
        err += "polyvol: " + n["file"].get<std::string>() + ": " + n["text"].get<std::string>() + "\n";
    }
    EXPECT_EQ(r.err, err);
    EXPECT_EQ(j["notes"][0]["text"].get<std::string>().rfind("not written (a surface file holds points and triangles): "
                                                              "fields density, energy, mach, momentum, pressure, velocity, "
                                                              "velocity_magnitude; whole-grid data alpha, mach, reynolds, time", 0), 0u);
    EXPECT_EQ(j["notes"][1]["text"], "39 coincident boundary points merged; 38 faces left out as collapsed (under 3 corners)");
    const auto text = run_cli("convert " + fin + " " + stl);
    EXPECT_EQ(text.out, "wrote " + stl + " (surface): the boundary of 1 grid, 6721 points, 13438 triangles\n");
    // Two surface files to one OBJ: joined, their counts summed, nothing to note.
    const std::string obj = test::temp_path("cli_fin_joined.obj");
    const auto joined = run_cli("convert " + stl + " " + stl + " " + obj + " --json");
    ASSERT_EQ(joined.code, 0) << joined.err;
    const auto jj = nlohmann::json::parse(joined.out);
    EXPECT_EQ(jj["surface_written"], (nlohmann::json{{"points", 2 * 6721}, {"triangles", 2 * 13438}, {"of", "surfaces"}}));
    EXPECT_TRUE(jj["notes"].empty());
    EXPECT_EQ(joined.err, "");
    const auto back = run_cli("info " + obj + " --json");
    ASSERT_EQ(back.code, 0) << back.err;
    const auto surfaces = nlohmann::json::parse(back.out)["surfaces"];
    ASSERT_EQ(surfaces.size(), 1u);
    EXPECT_EQ(surfaces[0]["points"], 2 * 6721);
    EXPECT_EQ(surfaces[0]["triangles"], 2 * 13438);
}
