// SPDX-License-Identifier: MIT
// OpenFOAM cases through the CLI: `info --json` (counts, fields, attributes, notes), --time,
// `convert` to .vtu read back, `tetrahedralize` of polyhedra, and bad input (exit 2, the file
// and line named, no output left).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "polyvol/convert/vtk_xml.hpp"
#include "test_format_util.hpp"

namespace {

using polyvol::testing::run_cli;
namespace test = polyvol::test;
namespace fs = std::filesystem;

std::string data(const std::string& name) { return std::string(POLYVOL_TEST_DATA_DIR) + "/" + name; }

TEST(OpenFoamCli, InfoJsonCountsFieldsAttributesAndNotes) {
    const auto r = run_cli("info --json " + data("foam_hex"));
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    const auto& g = j["grids"][0];
    EXPECT_EQ(g["name"], "foam_hex");
    EXPECT_EQ(g["vertices"], 27);
    EXPECT_EQ(g["cells"].size(), 1u);
    EXPECT_EQ(g["cells"]["hex"], 8);
    EXPECT_EQ(g["faces"], 36);
    EXPECT_EQ(g["boundary_faces"], 24);
    EXPECT_EQ(g["cell_volumes"]["positive"], 8);
    EXPECT_EQ(g["attributes"]["time"], 0.5);
    EXPECT_EQ(g["attributes"]["openfoam:boundary_patches"], 6.0);
    EXPECT_EQ(g["attributes"]["openfoam:fields_not_read"], 1.0);
    EXPECT_EQ(g["attributes"]["cellZone:corner"], 1.0);
    EXPECT_EQ(g["fields"]["p"]["association"], "cell");
    EXPECT_EQ(g["fields"]["p"]["min"], 0.8607050615285764);
    EXPECT_EQ(g["fields"]["p"]["max"], 1.682847476532115);
    EXPECT_EQ(g["fields"]["U"]["type"], "vector");
    EXPECT_EQ(g["fields"]["U"]["max"], 2.71875);  // |(1.5 + 0.75, -1.5, 0.28125)| of cell 7
    EXPECT_EQ(g["attributes"]["cellZone:left"], 0.0);
    EXPECT_NE(r.err.find("6 boundary patches not read"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("1 files not read (only volScalarField and volVectorField are): phi (surfaceScalarField)"),
              std::string::npos)
        << r.err;
}

TEST(OpenFoamCli, TimeOptionChoosesTheDirectory) {
    const auto r = run_cli("info --json --time 0 " + data("foam_hex/foam_hex.foam"));
    ASSERT_EQ(r.code, 0) << r.err;
    const auto g = nlohmann::json::parse(r.out)["grids"][0];
    EXPECT_EQ(g["attributes"]["time"], 0.0);
    EXPECT_EQ(g["fields"]["p"]["min"], 0.0);
    EXPECT_EQ(g["fields"]["p"]["max"], 0.0);
    EXPECT_EQ(g["fields"]["U"]["max"], 1.0);

    const auto bad = run_cli("info --time 3 " + data("foam_hex/system/controlDict"));
    EXPECT_EQ(bad.code, 2);
    EXPECT_NE(bad.err.find(data("foam_hex") + ": --time 3: no such time directory; the case has 0, 0.5"), std::string::npos)
        << bad.err;
}

TEST(OpenFoamCli, ConvertToVtuKeepsShapesAndFields) {
    const std::string out = test::temp_path("foam_mix.vtu");
    fs::remove(out);
    const auto r = run_cli("convert " + data("foam_mix") + " " + out);
    ASSERT_EQ(r.code, 0) << r.err;
    const polyvol::MeshData m = polyvol::read_vtk_xml_data(out);
    ASSERT_EQ(m.cells.size(), 3u);
    EXPECT_EQ(m.cells.type[0], polyvol::CellType::pyramid);
    EXPECT_EQ(m.cells.type[1], polyvol::CellType::tetrahedron);
    EXPECT_EQ(m.cells.type[2], polyvol::CellType::wedge);
    EXPECT_EQ(*m.cell_properties.find<double>("T"), (std::vector<double>{1.5, 2.5, 3.5}));
}

TEST(OpenFoamCli, TetrahedralizeSplitsPolyhedraAroundAVertexInside) {
    const std::string out = test::temp_path("foam_split_tets.vtu");
    fs::remove(out);
    const auto r = run_cli("tetrahedralize --json " + data("foam_split") + " " + out);
    ASSERT_EQ(r.code, 0) << r.err;
    const polyvol::MeshData m = polyvol::read_vtk_xml_data(out);
    // 12 vertices and one inside each of the two cells; each cell's 5 quads and 2 triangles
    // give 12 triangles, each coned to its inside vertex.
    EXPECT_EQ(m.positions.size(), 14u);
    EXPECT_EQ(m.positions[12], glm::dvec3(0.5, 0.5, 0.5));
    EXPECT_EQ(m.positions[13], glm::dvec3(1.5, 0.5, 0.5));
    EXPECT_EQ(m.cells.size(), 24u);
    std::vector<double> rho(12, 0.25);  // cell 0's tetrahedra, then cell 1's
    rho.resize(24, 0.75);
    EXPECT_EQ(*m.cell_properties.find<double>("rho"), rho);
}

TEST(OpenFoamCli, BadCaseExitsTwoNamingTheLineAndLeavesNoOutput) {
    const fs::path dir = fs::path(test::temp_path("openfoam_cli")) / "mix_bad_count";
    fs::remove_all(dir);
    fs::create_directories(dir.parent_path());
    fs::copy(data("foam_mix"), dir, fs::copy_options::recursive);
    const std::string faces = (dir / "constant/polyMesh/faces").string();
    std::stringstream s;
    s << std::ifstream(faces).rdbuf();
    std::string text = s.str();
    text.replace(text.find("4(0 3 7 6)\n"), 11, "");
    std::ofstream(faces) << text;
    const std::string out = test::temp_path("foam_bad.vtu");
    fs::remove(out);
    const auto r = run_cli("convert " + dir.string() + " " + out);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find(faces + ": line 24: the list says 12 faces but holds 11"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
}

}  // namespace
