// SPDX-License-Identifier: MIT
// Issue 20: tests for what mutation testing of mesh/ (scripts/mutants.py --module mesh)
// found the mesh tests did not notice. Expected values are worked out by hand in the
// comments.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "error_of.hpp"
#include "polyvol/mesh/atomic_file.hpp"
#include "polyvol/mesh/cell_volume.hpp"
#include "polyvol/mesh/error.hpp"
#include "polyvol/mesh/grid.hpp"
#include "polyvol/mesh/scene.hpp"
#include "polyvol/mesh/topology.hpp"

namespace fs = std::filesystem;
using namespace polyvol;

namespace {

/// A fresh, empty directory of this test's own.
fs::path scratch_dir(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("polyvol_mutants_mesh_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

std::string read_all(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// The files in d, by name, so that a left-over PATH.tmp-XXXXXX shows.
std::vector<std::string> files_in(const fs::path& d) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(d)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

// --- atomic_file.cpp ---------------------------------------------------------------------

TEST(MutantsAtomicFile, WritesWhatFillWritesAndLeavesNoTemporary) {
    const fs::path d = scratch_dir("write");
    const std::string out = (d / "out.txt").string();
    write_file_atomically(out, [](std::FILE* f) { std::fputs("polyvol\n", f); });
    EXPECT_EQ(read_all(out), "polyvol\n");
    EXPECT_EQ(files_in(d), std::vector<std::string>{"out.txt"});
    // Over an existing file: replaced whole.
    write_file_atomically(out, [](std::FILE* f) { std::fputs("2", f); });
    EXPECT_EQ(read_all(out), "2");
    EXPECT_EQ(files_in(d), std::vector<std::string>{"out.txt"});
    fs::remove_all(d);
}

TEST(MutantsAtomicFile, AFailedFillLeavesTheOldFileAndNoTemporary) {
    const fs::path d = scratch_dir("fail");
    const std::string out = (d / "out.txt").string();
    write_file_atomically(out, [](std::FILE* f) { std::fputs("old", f); });
    // fill throws half-way.
    EXPECT_THROW(write_file_atomically(out,
                                       [](std::FILE* f) {
                                           std::fputs("half", f);
                                           throw Error("stop", "fill");
                                       }),
                 Error);
    EXPECT_EQ(read_all(out), "old");
    EXPECT_EQ(files_in(d), std::vector<std::string>{"out.txt"});
    // A stream in error: reading from a write-only stream sets its error indicator.
    const std::string msg = error_of([&] {
        write_file_atomically(out, [](std::FILE* f) {
            std::fputs("bad", f);
            (void)std::fgetc(f);
        });
    });
    EXPECT_NE(msg.find("write error"), std::string::npos) << msg;
    EXPECT_NE(msg.find(out), std::string::npos) << msg;
    EXPECT_EQ(read_all(out), "old");
    EXPECT_EQ(files_in(d), std::vector<std::string>{"out.txt"});
    fs::remove_all(d);
}

TEST(MutantsAtomicFile, ARenameOntoADirectoryFailsAndCleansUp) {
    const fs::path d = scratch_dir("rename");
    fs::create_directories(d / "taken" / "inner");  // a non-empty directory where the file should go
    const std::string out = (d / "taken").string();
    const std::string msg = error_of([&] { write_file_atomically(out, [](std::FILE* f) { std::fputs("x", f); }); });
    EXPECT_NE(msg.find("cannot rename the written file into place"), std::string::npos) << msg;
    EXPECT_EQ(files_in(d), std::vector<std::string>{"taken"});
    // A directory that does not exist: nothing can be opened.
    const std::string none = (d / "missing" / "out.txt").string();
    EXPECT_NE(error_of([&] { write_file_atomically(none, [](std::FILE*) {}); }).find("cannot write"), std::string::npos);
    fs::remove_all(d);
}

TEST(MutantsAtomicFile, OutputChecksNameTheOptionAndTheReason) {
    const fs::path d = scratch_dir("check");
    // A file in an existing writable directory, or one in the working directory: fine.
    EXPECT_NO_THROW(check_output_file((d / "x.vtu").string(), "--out"));
    EXPECT_NO_THROW(check_output_file("x_not_written.vtu", "--out"));
    const std::string dir_msg = error_of([&] { check_output_file(d.string(), "--out"); });
    EXPECT_NE(dir_msg.find("--out: is a directory, not a file"), std::string::npos) << dir_msg;
    const std::string missing_msg = error_of([&] { check_output_file((d / "no" / "x.vtu").string(), "--csv"); });
    EXPECT_NE(missing_msg.find("--csv: cannot write here: directory '" + (d / "no").string() + "' does not exist"),
              std::string::npos)
        << missing_msg;

    // Directories: an existing one, or one whose nearest existing ancestor is a directory.
    EXPECT_NO_THROW(check_output_directory(d.string(), "--images"));
    EXPECT_NO_THROW(check_output_directory((d / "a" / "b").string(), "--images"));
    EXPECT_FALSE(fs::exists(d / "a"));  // checked, not made
    std::ofstream(d / "file") << "x";
    const std::string file_msg = error_of([&] { check_output_directory((d / "file").string(), "--images"); });
    EXPECT_NE(file_msg.find("--images: not a writable directory"), std::string::npos) << file_msg;
    const std::string under_file = error_of([&] { check_output_directory((d / "file" / "sub").string(), "--images"); });
    EXPECT_NE(under_file.find("cannot create the directory: '" + (d / "file").string() + "' is not a writable directory"),
              std::string::npos)
        << under_file;
    fs::remove_all(d);
}

// --- scene.cpp ---------------------------------------------------------------------------

TEST(MutantsScene, SurfacesAreKeptAndGridNamesMadeUnique) {
    Scene s;
    Surface a;
    a.name = "wall";
    a.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    a.triangles = {{0, 1, 2}};
    Surface& added = s.add_surface(a);
    ASSERT_EQ(s.surfaces().size(), 1u);
    EXPECT_EQ(&added, &s.surfaces()[0]);
    EXPECT_EQ(s.surfaces()[0].name, "wall");
    EXPECT_DOUBLE_EQ(s.surfaces()[0].area(), 0.5);
    CellArrays one;
    one.add(CellType::tetrahedron, {0, 1, 2, 3});
    const std::vector<glm::dvec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    s.add(Grid("g", p, one));
    s.add(Grid("g", p, one));
    s.add(Grid("g", p, one));
    ASSERT_EQ(s.size(), 3u);
    EXPECT_EQ(s.grids()[0].name, "g");
    EXPECT_EQ(s.grids()[1].name, "g~2");
    EXPECT_EQ(s.grids()[2].name, "g~3");
}

// --- cell_volume.cpp ---------------------------------------------------------------------

TEST(MutantsCellVolume, InvertedMeansBelowMinusToleranceTimesTheDiagonalCubed) {
    // The tetrahedron (0,0,0) (2,0,0) (0,2,0) (0,0,-h) is inverted: volume -2h/3. For
    // h = 0.03 that is -0.02; its bounding box diagonal d = sqrt(8.0009), d^3 = 22.6311.
    // With tolerance 0.01 the bound is -0.226: -0.02 is above it, so the cell counts as flat,
    // not inverted; with tolerance 1e-3 the bound is -0.0226, and still not inverted; with
    // 1e-4, -0.00226: inverted.
    CellArrays one;
    one.add(CellType::tetrahedron, {0, 1, 2, 3});
    const Grid g("t", {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, -0.03}}, one);
    EXPECT_NEAR(cell_volume(g, CellHandle(0)), -0.02, 1e-15);
    EXPECT_FALSE(is_inverted(g, CellHandle(0), 0.01));
    EXPECT_FALSE(is_inverted(g, CellHandle(0), 1e-3));
    EXPECT_TRUE(is_inverted(g, CellHandle(0), 1e-4));
    EXPECT_TRUE(is_inverted(g, CellHandle(0)));
    const CellVolumeCheck flat = check_cell_volumes(g, 0.01);
    EXPECT_EQ(flat.flat, 1u);
    EXPECT_EQ(flat.inverted, 0u);
    const CellVolumeCheck inv = check_cell_volumes(g, 1e-4);
    EXPECT_EQ(inv.inverted, 1u);
    EXPECT_EQ(inv.first_inverted, 0u);
}

// --- grid.cpp ----------------------------------------------------------------------------

TEST(MutantsGrid, TwoPointsAWayIsTheThinnestBlock) {
    // 3 x 3 x 2 points: 2 x 2 x 1 = 4 hexahedra; 2 x 2 x 1 points is no 3D block.
    std::vector<glm::dvec3> p;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 3; ++i) p.emplace_back(i, j, k);
    const Grid g = make_curvilinear_grid("thin", {3, 3, 2}, p);
    EXPECT_EQ(g.topology.n_cells(), 4u);
    EXPECT_EQ(g.topology.n_faces(), 20u);  // 4 x 6 = 24 cell faces, 4 of them shared
    const std::vector<glm::dvec3> q(p.begin(), p.begin() + 4);
    const std::string msg = error_of([&] { make_curvilinear_grid("flat", {2, 2, 1}, q); });
    EXPECT_NE(msg.find("curvilinear block 'flat' of 2 x 2 x 1 points: a 3D block needs at least 2 points in each direction"),
              std::string::npos)
        << msg;
}

// --- topology.cpp ------------------------------------------------------------------------

TEST(MutantsTopology, RowsOfOneLengthKeepNoOffsets) {
    // Two tetrahedra sharing a face: every cell has 4 half-faces and every face 3 vertices,
    // so neither array stores offsets. A hexahedron beside a tetrahedron: both do.
    CellArrays tets;
    tets.add(CellType::tetrahedron, {0, 1, 2, 3});
    tets.add(CellType::tetrahedron, {1, 0, 2, 4});
    const Topology t = Topology::from_cells(5, tets);
    EXPECT_EQ(t.n_faces(), 7u);
    EXPECT_TRUE(t.cell_halfface_array().is_uniform());
    EXPECT_TRUE(t.face_vertex_array().is_uniform());
    CellArrays mixed;
    mixed.add(CellType::hexahedron, {0, 1, 2, 3, 4, 5, 6, 7});
    mixed.add(CellType::tetrahedron, {8, 9, 10, 11});
    const Topology m = Topology::from_cells(12, mixed);
    EXPECT_EQ(m.n_faces(), 10u);
    EXPECT_FALSE(m.cell_halfface_array().is_uniform());
    EXPECT_FALSE(m.face_vertex_array().is_uniform());
    EXPECT_EQ(m.cell_halffaces(CellHandle(0)).size(), 6u);
    EXPECT_EQ(m.cell_halffaces(CellHandle(1)).size(), 4u);
}

TEST(MutantsTopology, BytesAreTheSumOfItsArraysAndTheNeighbourListIsWhole) {
    // The two tetrahedra of a shared face: 5 vertices, neighbours 4 + 4 + 4 + 3 + 3 = 18
    // (0, 1, 2 touch every other vertex; 3 and 4 touch 0, 1, 2).
    CellArrays tets;
    tets.add(CellType::tetrahedron, {0, 1, 2, 3});
    tets.add(CellType::tetrahedron, {1, 0, 2, 4});
    Topology t = Topology::from_cells(5, tets);
    t.build_vertex_neighbours();
    EXPECT_EQ(t.neighbour_offsets().back(), 18u);
    EXPECT_EQ(t.neighbour_indices().size(), 18u);
    EXPECT_EQ(t.bytes(), t.cells().bytes() + t.cell_halfface_array().bytes() + t.face_vertex_array().bytes() +
                             t.halfface_cells().capacity() * sizeof(Index) + t.vertex_exterior().capacity() +
                             t.neighbour_offsets().capacity() * sizeof(Index) +
                             t.neighbour_indices().capacity() * sizeof(Index));
    EXPECT_GE(t.bytes(), 2 * 4 * sizeof(Index) + 7 * 3 * sizeof(Index) + 18 * sizeof(Index));
}

}  // namespace
