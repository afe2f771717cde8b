// SPDX-License-Identifier: MIT
// PLOT3D output keeps what is not a Q field (issue 19): a function file for every real vertex
// field, vectors as components, the names in a names file read back; what cannot be kept said.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "polyvol/convert/scene_io.hpp"

namespace fs = std::filesystem;
using polyvol::testing::run_cli;
using polyvol::testing::slurp;

namespace {

fs::path dir() {
    static const fs::path d = [] {
        // One directory a process: ctest runs each test in its own, side by side.
        const fs::path p = fs::temp_directory_path() / ("polyvol_test_plot3d_fields_" + std::to_string(::getpid()));
        fs::remove_all(p);
        fs::create_directories(p);
        return p;
    }();
    return d;
}

/// A 3 x 3 x 3 block with a scalar t = x + 10 y + 100 z, a vector (x, y, z), an integer tag
/// per point and a value per cell.
fs::path block() {
    const fs::path p = dir() / "block.vtk";
    std::ofstream o(p);
    o << "# vtk DataFile Version 3.0\nblock\nASCII\nDATASET STRUCTURED_GRID\nDIMENSIONS 3 3 3\nPOINTS 27 double\n";
    for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 3; ++i) o << i << ' ' << j << ' ' << k << '\n';
    o << "POINT_DATA 27\nSCALARS t double 1\nLOOKUP_TABLE default\n";
    for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 3; ++i) o << i + 10 * j + 100 * k << '\n';
    o << "VECTORS v double\n";
    for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 3; ++i) o << i << ' ' << j << ' ' << k << '\n';
    o << "SCALARS tag int 1\nLOOKUP_TABLE default\n";
    for (int n = 0; n < 27; ++n) o << n % 3 << '\n';
    o << "CELL_DATA 8\nSCALARS c double 1\nLOOKUP_TABLE default\n";
    for (int n = 0; n < 8; ++n) o << n << '\n';
    return p;
}

}  // namespace

TEST(Plot3dFields, EveryRealVertexFieldGoesToTheFunctionFileByName) {
    const fs::path out = dir() / "b.xyz";
    const auto r = run_cli("convert " + block().string() + " " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    // Said: the vector as components, the integer tag and the cell field not written.
    EXPECT_NE(r.err.find("vector fields written as their x, y and z components (NAME_x ...): v"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("not written (PLOT3D holds real vertex fields of every grid): c (per cell), tag (integer)"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(slurp(dir() / "b.nam"), "t\nv_x\nv_y\nv_z\n");
    // Read back with its names, the values as written.
    const std::string spec = out.string() + "+" + (dir() / "b.f").string();
    const polyvol::Scene s = polyvol::load_scene(std::span<const std::string>(&spec, 1));
    const polyvol::Grid& g = s.grids()[0];
    const auto* t = g.vertex_properties.find<double>("t");
    const auto* vy = g.vertex_properties.find<double>("v_y");
    ASSERT_TRUE(t && vy);
    for (int k = 0, n = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 3; ++i, ++n) {
                EXPECT_EQ((*t)[std::size_t(n)], i + 10 * j + 100 * k);
                EXPECT_EQ((*vy)[std::size_t(n)], j);
            }
    EXPECT_FALSE(g.vertex_properties.contains("f0"));
}

TEST(Plot3dFields, FieldAskedForKeepsItsName) {
    const fs::path out = dir() / "only.xyz";
    const auto r = run_cli("convert " + block().string() + " " + out.string() + " --field t");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(slurp(dir() / "only.nam"), "t\n");
    const auto info = run_cli("info " + out.string() + "+" + (dir() / "only.f").string() + " --json");
    ASSERT_EQ(info.code, 0) << info.err;
    const auto fields = nlohmann::json::parse(info.out)["grids"][0]["fields"];
    EXPECT_TRUE(fields.contains("t")) << fields.dump();
    EXPECT_EQ(fields["t"]["max"], 222.0);
}

TEST(Plot3dFields, AFunctionFileOfAPlot3dInputIsKeptBesideItsQFile) {
    // The blunt fin with its Q file and a function file (pressure, named p_copy): before,
    // the Q file was written again and the function file's variable dropped.
    const std::string fin = polyvol::testing::bluntfin_spec();
    const fs::path x = dir() / "extra.xyz";
    ASSERT_EQ(run_cli("convert " + fin + " " + x.string() + " --field pressure").code, 0);
    EXPECT_FALSE(fs::exists(dir() / "extra.q"));  // only pressure was asked for
    std::ofstream(dir() / "extra.nam") << "p_copy\n";
    const std::string in = polyvol::testing::data("bluntfinxyz.bin") + "+" + polyvol::testing::data("bluntfinq.bin") +
                           "+" + (dir() / "extra.f").string();
    const fs::path out = dir() / "again.xyz";
    const auto r = run_cli("convert " + in + " " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(dir() / "again.q"));
    EXPECT_EQ(slurp(dir() / "again.nam"), "p_copy\n");
    const auto info = run_cli("info " + out.string() + "+" + (dir() / "again.q").string() + "+" +
                              (dir() / "again.f").string() + " --json");
    ASSERT_EQ(info.code, 0) << info.err;
    const auto fields = nlohmann::json::parse(info.out)["grids"][0]["fields"];
    ASSERT_TRUE(fields.contains("p_copy")) << fields.dump();
    EXPECT_EQ(fields["p_copy"]["min"], fields["pressure"]["min"]);
    EXPECT_EQ(fields["p_copy"]["max"], fields["pressure"]["max"]);
}

TEST(Plot3dFields, ANamesFileWithARepeatedNameIsRefusedNamingItsLine) {
    const fs::path out = dir() / "dup.xyz";
    ASSERT_EQ(run_cli("convert " + block().string() + " " + out.string()).code, 0);
    std::ofstream(dir() / "dup.nam") << "t\nv_x\nt\nv_z\n";
    const auto r = run_cli("info " + out.string() + "+" + (dir() / "dup.f").string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("dup.nam: line 3: function name 't' is given twice"), std::string::npos) << r.err;
    std::ofstream(dir() / "dup.nam") << "t\nv_x\n";
    const auto short_names = run_cli("info " + out.string() + "+" + (dir() / "dup.f").string());
    EXPECT_EQ(short_names.code, 2);
    EXPECT_NE(short_names.err.find("dup.nam: 2 names for the 4 variables a block of"), std::string::npos)
        << short_names.err;
}
