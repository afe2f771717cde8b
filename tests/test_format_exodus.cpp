// SPDX-License-Identifier: MIT
// Exodus II: tests/data/exodus_four_blocks.cdl (netCDF's text form, hand-written) compiled
// by ncgen at test time, read at each time step; bad files (an out-of-range node, a cut
// file, a time no step has) fail naming the file and the block, and the CLI exits 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "polyvol/convert/cgns.hpp"
#include "polyvol/convert/exodus.hpp"
#include "polyvol/convert/scene_io.hpp"
#include "test_format_util.hpp"

namespace {

using namespace polyvol;
using polyvol::testing::run_cli;

bool have_ncgen() { return std::system("command -v ncgen >/dev/null 2>&1") == 0; }

std::string cdl_text() {
    std::ifstream f(std::string(POLYVOL_TESTS_DATA_DIR) + "/exodus_four_blocks.cdl");
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

/// The CDL (after replacing `from` by `to`) compiled to an Exodus file by ncgen.
std::string compile(const std::string& name, const std::string& from = "", const std::string& to = "",
                    const std::string& kind = "classic") {
    std::string cdl = cdl_text();
    if (!from.empty()) {
        const std::size_t at = cdl.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        cdl.replace(at, from.size(), to);
    }
    const std::string src = test::write_file(name + ".cdl", cdl);
    const std::string out = test::temp_path(name + ".exo");
    std::filesystem::remove(out);
    EXPECT_EQ(std::system(("ncgen -k " + kind + " -o " + out + " " + src).c_str()), 0);
    return out;
}

#define REQUIRE_NCGEN() \
    if (!have_ncgen()) GTEST_SKIP() << "ncgen (Debian netcdf-bin) not installed"

TEST(FormatExodus, FourLinearBlocksAtTheLatestStep) {
    REQUIRE_NCGEN();
    const std::string path = compile("four");
    const std::string spec[1] = {path};
    const Scene s = load_scene(spec);  // LoadOptions::time empty: the latest step
    ASSERT_EQ(s.size(), 1u);
    const Grid& g = s.grids()[0];
    EXPECT_EQ(g.name, "four");
    EXPECT_EQ(g.n_vertices(), 23u);
    ASSERT_EQ(g.topology.n_cells(), 4);
    EXPECT_EQ(g.topology.cell_type(CellHandle(0)), CellType::hexahedron);
    EXPECT_EQ(g.topology.cell_type(CellHandle(1)), CellType::tetrahedron);
    EXPECT_EQ(g.topology.cell_type(CellHandle(2)), CellType::wedge);
    EXPECT_EQ(g.topology.cell_type(CellHandle(3)), CellType::pyramid);
    test::expect_positive_volumes(g);
    EXPECT_NEAR(test::cell_volume(g, 0), 1.0, 1e-15);
    EXPECT_NEAR(test::cell_volume(g, 1), 1.0 / 6.0, 1e-15);
    EXPECT_NEAR(test::cell_volume(g, 2), 0.5, 1e-15);
    EXPECT_NEAR(test::cell_volume(g, 3), 1.0 / 3.0, 1e-15);
    EXPECT_EQ(g.cell_properties.get<std::int32_t>("exodus:block"), (std::vector<std::int32_t>{10, 20, 30, 40}));
    const auto& pres = g.cell_properties.get<double>("pres");
    EXPECT_EQ(pres[0], 11.0);
    EXPECT_EQ(pres[1], 12.0);
    EXPECT_EQ(pres[2], 13.0);
    EXPECT_TRUE(std::isnan(pres[3]));  // the pyramid's block has no "pres" (truth table)
    const auto& temp = g.vertex_properties.get<double>("temp");
    for (std::size_t i = 0; i < 23; ++i) EXPECT_EQ(temp[i], 10.0 * double(i + 1));
    EXPECT_EQ(g.attributes.at("time"), 0.5);
    EXPECT_EQ(g.attributes.at("exodus:skipped_elements"), 1.0);  // the QUAD4 shell
    EXPECT_TRUE(takes_time(FileFormat::exodus));
}

TEST(FormatExodus, TimeValuePicksItsStepAndAMissingOneListsTheTimes) {
    REQUIRE_NCGEN();
    const std::string path = compile("four_t");
    const std::vector<MeshData> m0 = read_exodus_meshes(path, "0");
    ASSERT_EQ(m0.size(), 1u);
    EXPECT_EQ(m0[0].attributes.at("time"), 0.0);
    const auto& temp = m0[0].vertex_properties.get<double>("temp");
    for (std::size_t i = 0; i < 23; ++i) EXPECT_EQ(temp[i], double(i + 1));
    EXPECT_EQ(m0[0].cell_properties.get<double>("pres")[2], 3.0);
    EXPECT_EQ(read_exodus_meshes(path, "latest")[0].attributes.at("time"), 0.5);
    test::expect_error_at([&] { read_exodus_meshes(path, "0.25"); }, path, Error::Where::none, 0,
                          "--time 0.25: no time step has that time; the file has 2 steps at 0, 0.5");
    const std::string spec = path;
    const auto r = run_cli("convert " + spec + " " + test::temp_path("never.vtu") + " --time 0.25");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("0, 0.5"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(test::temp_path("never.vtu")));
}

TEST(FormatExodus, OutOfRangeNodeNamesTheBlock) {
    REQUIRE_NCGEN();
    const std::string path = compile("four_bad", "connect2 = 9, 10, 11, 12 ;", "connect2 = 9, 10, 11, 99 ;");
    test::expect_error_at([&] { read_exodus_meshes(path); }, path, Error::Where::none, 0,
                          "element block 20: element 1: node 99 is out of range 1..23");
    const std::string out = test::temp_path("four_bad.vtu");
    std::filesystem::remove(out);
    const auto r = run_cli("convert " + path + " " + out);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("element block 20"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
    // Wrong counts: a block that says HEX8 with 6 nodes an element.
    const std::string counts = compile("four_counts", "connect3:elem_type = \"WEDGE\"", "connect3:elem_type = \"HEX8\"");
    test::expect_error_at([&] { read_exodus_meshes(counts); }, counts, Error::Where::none, 0,
                          "element block 30: element type 'HEX8' with 6 nodes is not read by polyvol");
}

TEST(FormatExodus, TruncatedFileFailsNamingIt) {
    REQUIRE_NCGEN();
    const std::string path = compile("four_cut");
    const auto bytes = read_file_bytes(path);
    for (std::size_t n : {std::size_t(0), std::size_t(3), std::size_t(200), bytes.size() / 2, bytes.size() - 40}) {
        const std::string cut =
            test::write_file("four_cut_" + std::to_string(n) + ".exo", std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + long(n)));
        try {
            read_exodus_meshes(cut);
            ADD_FAILURE() << "a file cut at byte " << n << " read";
        } catch (const Error& e) {
            EXPECT_EQ(e.file(), cut) << e.what();
        }
    }
}

TEST(FormatExodus, EveryNetcdfKindReadsTheSameAndACutOneFails) {
    REQUIRE_NCGEN();
    for (const char* kind : {"classic", "64-bit-offset", "cdf5", "nc4"}) {
        SCOPED_TRACE(kind);
        const std::string path = compile(std::string("four_") + kind, "", "", kind);
        EXPECT_NO_THROW(check_magic(path, FileFormat::exodus));
        const std::vector<MeshData> m = read_exodus_meshes(path);
        ASSERT_EQ(m.size(), 1u);
        EXPECT_EQ(m[0].cells.size(), 4u);
        EXPECT_EQ(m[0].vertex_properties.get<double>("temp")[22], 230.0);
        const auto bytes = read_file_bytes(path);
        const std::string cut = test::write_file(std::string("four_cut_") + kind + ".exo",
                                                 std::vector<std::uint8_t>(bytes.begin(), bytes.end() - 40));
        EXPECT_THROW(read_exodus_meshes(cut), Error);
    }
}

// A netCDF-4 file of a few kilobytes can declare two billion nodes (HDF5 leaves unwritten
// chunks out): refused from the header's counts, before anything is allocated (it took 24 GB
// and the kernel's OOM kill before).
TEST(FormatExodus, CountsNoMemoryHoldsAreRefusedBeforeAllocating) {
    REQUIRE_NCGEN();
    std::string cdl = cdl_text();
    const std::string nodes = "num_nodes = 23 ;";
    ASSERT_NE(cdl.find(nodes), std::string::npos);
    cdl.replace(cdl.find(nodes), nodes.size(), "num_nodes = 2000000000 ;");
    for (const std::string v : {"coordx", "coordy", "coordz", "vals_nod_var1"}) {  // their data left out
        const std::size_t at = cdl.find("\n " + v + " = ");
        ASSERT_NE(at, std::string::npos) << v;
        cdl.erase(at, cdl.find(';', at) + 1 - at);
    }
    const std::string src = test::write_file("huge.cdl", cdl);
    const std::string path = test::temp_path("huge.exo");
    std::filesystem::remove(path);
    ASSERT_EQ(std::system(("ncgen -k nc4 -o " + path + " " + src).c_str()), 0);
    EXPECT_LT(std::filesystem::file_size(path), 1u << 20);
    try {
        read_exodus_meshes(path);
        FAIL() << "read";
    } catch (const Error& e) {
        EXPECT_EQ(e.file(), path);
        EXPECT_NE(std::string(e.what()).find("the header: 2000000000 nodes and 5 elements"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("memory limit"), std::string::npos) << e.what();
    }
    const auto r = run_cli("info " + path);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("2000000000 nodes"), std::string::npos) << r.err;
}

TEST(FormatExodus, CliInfoAndConvertToVtu) {
    REQUIRE_NCGEN();
    const std::string path = compile("four_cli");
    const auto info = run_cli("info " + path + " --json --time 0");
    ASSERT_EQ(info.code, 0) << info.err;
    EXPECT_NE(info.err.find("1 2D and 1D elements"), std::string::npos) << info.err;
    const auto j = nlohmann::json::parse(info.out);
    const auto& gi = j["grids"][0];
    EXPECT_EQ(gi["attributes"]["time"], 0.0);
    EXPECT_EQ(gi["attributes"]["exodus:skipped_elements"], 1.0);
    EXPECT_EQ(gi["fields"]["temp"]["max"], 23.0);
    EXPECT_EQ(gi["fields"]["pres"]["max"], 3.0);
    EXPECT_EQ(gi["fields"]["pres"]["nonfinite"], 1);
    EXPECT_EQ(gi["cell_volumes"]["inverted"], 0);
    EXPECT_EQ(gi["cell_volumes"]["positive"], 4);
    const std::string out = test::temp_path("four_cli.vtu");
    const auto conv = run_cli("convert " + path + " " + out + " --json");
    ASSERT_EQ(conv.code, 0) << conv.err;
    const auto c = nlohmann::json::parse(conv.out);
    EXPECT_EQ(c["grids"][0]["vertices"], 23);
    EXPECT_EQ(c["grids"][0]["cells"], nlohmann::json({{"hex", 1}, {"tet", 1}, {"wedge", 1}, {"pyramid", 1}}));
    EXPECT_EQ(c["grids"][0]["cell_volumes"]["inverted"], 0);
    const std::string spec[1] = {out};
    const Scene back = load_scene(spec);
    EXPECT_EQ(back.grids()[0].vertex_properties.get<double>("temp")[22], 230.0);
}


/// Whether this process has mapped a shared object whose path contains `name`.
bool mapped(const std::string& name) {
    std::ifstream maps("/proc/self/maps");
    for (std::string line; std::getline(maps, line);)
        if (line.find(name) != std::string::npos) return true;
    return false;
}

// libexoIIv2c and libcgns (with netCDF, MPI, HDF5, curl behind them) are opened when the
// first file of their format is read or written, not at start-up; once opened they serve
// every later file. (CTest runs each test in a process of its own; run it alone, as
// `--gtest_filter=*FormatLibraries*`, outside CTest.)
TEST(FormatExodus, FormatLibrariesLoadWhenTheirFirstFileIsRead) {
    REQUIRE_NCGEN();
    const std::string path = compile("lazy");
    EXPECT_FALSE(mapped("libexoIIv2c")) << "linked, or an earlier test of this process read an Exodus file";
    EXPECT_FALSE(mapped("libcgns")) << "linked, or an earlier test of this process read a CGNS file";
    EXPECT_FALSE(mapped("libnetcdf"));
    EXPECT_FALSE(mapped("libhdf5"));
    const std::vector<MeshData> read = read_exodus_meshes(path);
    EXPECT_EQ(read.at(0).cells.size(), 4u);
    EXPECT_TRUE(mapped("libexoIIv2c"));
    EXPECT_FALSE(mapped("libcgns"));
    EXPECT_EQ(read_exodus_meshes(path).at(0).cells.size(), 4u);

    const std::string cgns = test::temp_path("lazy.cgns");
    const MeshView view(read[0]);
    write_cgns(std::span(&view, 1), cgns);
    EXPECT_TRUE(mapped("libcgns"));
    EXPECT_EQ(read_cgns_meshes(cgns).at(0).cells.size(), 4u);
}

}  // namespace
