// SPDX-License-Identifier: MIT
// Inputs that crashed, hung or over-allocated in a reader under fuzzing (fuzz/run.sh), kept in
// fuzz/crashes/<target>/: each must now be rejected with a polyvol::Error naming the file
// (not a crash, a sanitizer report or another exception). Also the absurd-count cases the fuzzer's size limit cannot
// reach: headers claiming 10^12 points in a file of a hundred bytes.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>

#include "polyvol/convert/csv_points.hpp"
#include "polyvol/convert/gmsh.hpp"
#include "polyvol/convert/medit.hpp"
#include "polyvol/convert/off.hpp"
#include "polyvol/convert/plot3d.hpp"
#include "polyvol/convert/surface_io.hpp"
#include "polyvol/convert/tetgen_files.hpp"
#include "polyvol/convert/vtk_legacy.hpp"
#include "polyvol/convert/vtk_xml.hpp"
#include "polyvol/render/transfer_function.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path& dir() {
    static const fs::path d = [] {
        auto p = fs::temp_directory_path() / ("polyvol-fuzz-regressions-" + std::to_string(::getpid()));
        fs::create_directories(p);
        return p;
    }();
    return d;
}

std::string put(const std::string& name, const std::string& bytes) {
    const auto p = dir() / name;
    std::ofstream(p, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    return p.string();
}

std::string slurp(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

/// The error a read throws ("" when it reads fine); any other exception escapes and fails.
std::string outcome(const std::function<void()>& read) {
    try {
        read();
    } catch (const polyvol::Error& e) {
        return e.what();
    }
    return "";
}

/// As the fuzz target of that name does with one input (fuzz/fuzz_<target>.cpp).
void read_like_target(const std::string& target, const std::string& bytes) {
    auto split = [&](std::string& a, std::string& b) {
        const auto at = bytes.find("\n@@\n");
        a = at == std::string::npos ? bytes : bytes.substr(0, at + 1);
        b = at == std::string::npos ? "" : bytes.substr(at + 4);
    };
    if (target == "plot3d_grid") (void)polyvol::read_plot3d(put("in.xyz", bytes), "", {});
    else if (target == "plot3d_q" || target == "plot3d_function") {
        std::string grid;
        const std::int32_t dims[3] = {3, 2, 2};
        grid.append(reinterpret_cast<const char*>(dims), sizeof dims);
        for (int axis = 0; axis < 3; ++axis)
            for (int k = 0; k < 2; ++k)
                for (int j = 0; j < 2; ++j)
                    for (int i = 0; i < 3; ++i) {
                        const float v = static_cast<float>(axis == 0 ? i : axis == 1 ? j + 0.1 * i : k);
                        grid.append(reinterpret_cast<const char*>(&v), sizeof v);
                    }
        const std::string g = put("grid.xyz", grid);
        if (target == "plot3d_q") (void)polyvol::read_plot3d(g, put("in.q", bytes), {});
        else {
            const std::array<std::string, 1> f{put("in.f", bytes)};
            (void)polyvol::read_plot3d(g, "", f);
        }
    } else if (target == "vtk_legacy") (void)polyvol::read_vtk_legacy(put("in.vtk", bytes));
    else if (target == "vtk_xml") (void)polyvol::read_vtk_xml(put("in.vtu", bytes));
    else if (target == "gmsh") (void)polyvol::read_gmsh(put("in.msh", bytes));
    else if (target == "off") (void)polyvol::read_off_tetrahedra(put("in.off", bytes));
    else if (target == "csv_points") (void)polyvol::read_csv_points(put("in.csv", bytes));
    else if (target == "node_points") (void)polyvol::read_node_points(put("pts.node", bytes));
    else if (target == "transfer_function") (void)polyvol::read_transfer_function(put("tf.json", bytes));
    else if (target == "tetgen") {
        std::string node, ele;
        split(node, ele);
        put("in.ele", ele);
        (void)polyvol::read_tetgen(put("in.node", node));
    } else if (target == "medit") {
        std::string mesh, sol;
        split(mesh, sol);
        fs::remove(dir() / "in.sol");
        fs::remove(dir() / "in.solb");
        (void)polyvol::read_medit(put("in.mesh", mesh), sol.empty() ? "" : put("sol.sol", sol));
    } else if (target == "surface") {
        if (bytes.empty()) return;
        static const char* const names[] = {"in.off", "in.obj", "in.ply", "in.stl"};
        (void)polyvol::read_surface(put(names[static_cast<unsigned char>(bytes[0]) % 4], bytes.substr(1)));
    } else {
        FAIL() << "no fuzz target " << target;
    }
}

TEST(FuzzRegressions, EveryKeptInputIsRejectedWithAnError) {
    const fs::path root = POLYVOL_FUZZ_CRASHES;
    std::size_t n = 0;
    ASSERT_TRUE(fs::exists(root)) << "no " << root << ": the repository ships it";
    for (const auto& target : fs::directory_iterator(root)) {
        // open/: found and not fixed yet (see BENCHMARKS.md, Fuzzing); replaying them would hang.
        if (!target.is_directory() || target.path().filename() == "open") continue;
        for (const auto& input : fs::directory_iterator(target.path())) {
            if (!input.is_regular_file()) continue;
            SCOPED_TRACE(input.path().string());
            const std::string bytes = slurp(input.path());
            const std::string e = outcome([&] { read_like_target(target.path().filename().string(), bytes); });
            EXPECT_NE(e.find(dir().string()), std::string::npos) << "not a polyvol::Error naming the file: '" << e << "'";
            ++n;
        }
    }
    RecordProperty("inputs", static_cast<int>(n));
}

// Headers that claim far more than the file holds: an error before any allocation for it.
TEST(FuzzRegressions, AbsurdCountsInTinyFilesAreRejected) {
    const std::map<std::string, std::function<void()>> cases = {
        {"vtk legacy points", [] { (void)polyvol::read_vtk_legacy(put("big.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 1000000000000 double\n0 0 0\n")); }},
        {"vtk legacy binary points", [] { (void)polyvol::read_vtk_legacy(put("bigb.vtk", "# vtk DataFile Version 3.0\nx\nBINARY\nDATASET UNSTRUCTURED_GRID\nPOINTS 1000000000000 double\n\x01\x02")); }},
        {"vtk legacy cells", [] { (void)polyvol::read_vtk_legacy(put("bigc.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 1 double\n0 0 0\nCELLS 1000000000000 5000000000000\n")); }},
        {"vtk legacy structured", [] { (void)polyvol::read_vtk_legacy(put("bigs.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET STRUCTURED_GRID\nDIMENSIONS 100000 100000 100000\nPOINTS 1000000000000000 double\n")); }},
        {"gmsh nodes", [] { (void)polyvol::read_gmsh(put("big.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 1000000000000 1 1000000000000\n3 1 0 1000000000000\n")); }},
        {"gmsh 2.2 nodes", [] { (void)polyvol::read_gmsh(put("big22.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n1000000000000\n1 0 0 0\n")); }},
        {"tetgen nodes", [] { put("bigt.ele", "1 4 0\n1 1 2 3 4\n"); (void)polyvol::read_tetgen(put("bigt.node", "1000000000000 3 0 0\n1 0 0 0\n")); }},
        {"tetgen node attributes", [] { put("bigta.ele", "1 4 0\n1 1 2 3 4\n"); (void)polyvol::read_tetgen(put("bigta.node", "4 3 1000000000 0\n1 0 0 0\n")); }},
        {"off vertices", [] { (void)polyvol::read_off_tetrahedra(put("big.off", "OFF\n1000000000000 1\n0 0 0\n")); }},
        {"medit vertices", [] { (void)polyvol::read_medit(put("big.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n1000000000000\n0 0 0 0\nEnd\n")); }},
        {"medit tetrahedra", [] { (void)polyvol::read_medit(put("bigt.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n1\n0 0 0 0\nTetrahedra\n1000000000000\n1 1 1 1 0\nEnd\n")); }},
        {"plot3d dims", [] {
             std::string s;
             const std::int32_t d[3] = {100000, 100000, 100000};
             s.append(reinterpret_cast<const char*>(d), sizeof d);
             s.append(88, '\0');
             (void)polyvol::read_plot3d(put("big.xyz", s), "", {});
         }},
        {"vtu points", [] { (void)polyvol::read_vtk_xml(put("big.vtu", R"(<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian">
<UnstructuredGrid><Piece NumberOfPoints="1000000000000" NumberOfCells="1000000000000">
<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">0 0 0</DataArray></Points>
</Piece></UnstructuredGrid></VTKFile>
)")); }},
        // The last offset says how much connectivity to read (fuzzing found 2^36 of them).
        {"vtu connectivity", [] { (void)polyvol::read_vtk_xml(put("bigconn.vtu", R"(<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian">
<UnstructuredGrid><Piece NumberOfPoints="1" NumberOfCells="1">
<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">0 0 0</DataArray></Points>
<Cells><DataArray type="Int64" Name="connectivity" format="binary">CAAAAAAAAAAAAAAAAAAAAA==</DataArray>
<DataArray type="Int64" Name="offsets" format="ascii">68719476736</DataArray>
<DataArray type="UInt8" Name="types" format="ascii">10</DataArray></Cells>
</Piece></UnstructuredGrid></VTKFile>
)")); }},
    };
    for (const auto& [name, read] : cases) {
        SCOPED_TRACE(name);
        const std::string e = outcome(read);
        EXPECT_FALSE(e.empty()) << name << " was read";
        EXPECT_NE(e.find(dir().string()), std::string::npos) << "the error does not name the file: " << e;
    }
}

}  // namespace
