// SPDX-License-Identifier: MIT
// Every pair of volume formats (and encodings), on a mesh of each cell type and a mixed
// one, with vertex and cell data: write A, read, write B, read; counts, connectivity, cell
// types and values equal the original exactly (every writer prints or stores doubles so
// that they read back bit for bit). Orientation is checked geometrically after each step.
#include <gtest/gtest.h>

#include <functional>

#include "polyvol/convert/scene_io.hpp"
#include "test_format_util.hpp"

namespace {

using namespace polyvol;

struct Format {
    const char* label;
    const char* extension;
    FileFormat format;
    WriteOptions options;
    bool tetrahedra_only = false;
    bool ints_as_doubles = false;  ///< Gmsh views are doubles
};

std::vector<Format> formats() {
    auto opt = [](Encoding e, bool appended = true, int header = 8, int gmsh = 41) {
        WriteOptions o;
        o.encoding = e;
        o.vtk_appended = appended;
        o.vtk_header_bytes = header;
        o.gmsh_version = gmsh;
        return o;
    };
    return {
        {"vtk-ascii", ".vtk", FileFormat::vtk_legacy, opt(Encoding::ascii)},
        {"vtk-binary", ".vtk", FileFormat::vtk_legacy, opt(Encoding::binary)},
        {"vtu-ascii", ".vtu", FileFormat::vtu, opt(Encoding::ascii)},
        {"vtu-appended-raw", ".vtu", FileFormat::vtu, opt(Encoding::binary, true, 8)},
        {"vtu-inline-zlib-uint32", ".vtu", FileFormat::vtu, opt(Encoding::compressed, false, 4)},
        {"vtm-zlib", ".vtm", FileFormat::vtm, opt(Encoding::compressed)},
        {"msh22-ascii", ".msh", FileFormat::gmsh, opt(Encoding::ascii, true, 8, 22), false, true},
        {"msh22-binary", ".msh", FileFormat::gmsh, opt(Encoding::binary, true, 8, 22), false, true},
        {"msh41-ascii", ".msh", FileFormat::gmsh, opt(Encoding::ascii, true, 8, 41), false, true},
        {"msh41-binary", ".msh", FileFormat::gmsh, opt(Encoding::binary, true, 8, 41), false, true},
        {"medit-ascii", ".mesh", FileFormat::medit, opt(Encoding::ascii)},
        {"cgns", ".cgns", FileFormat::cgns, opt(Encoding::binary)},
        {"tetgen", ".node", FileFormat::tetgen, opt(Encoding::ascii), true},
    };
}

Grid through(const Grid& g, const Format& f, const std::string& stem) {
    const std::string path = test::temp_path("pair_" + stem + f.extension);
    write_grid(g, path, f.format, f.options);
    const std::string spec[1] = {path};
    Scene s = load_scene(spec);
    EXPECT_EQ(s.size(), 1u);
    return std::move(s.grids()[0]);
}

TEST(FormatRoundTrip, EveryPairEveryCellType) {
    const auto fs = formats();
    std::vector<std::optional<CellType>> meshes{CellType::tetrahedron, CellType::hexahedron, CellType::wedge,
                                                CellType::pyramid, std::nullopt};
    int conversions = 0;
    for (const auto& only : meshes) {
        const Grid original = test::every_cell_type_grid(true, only);
        const bool tets = only == CellType::tetrahedron;
        for (const Format& a : fs)
            for (const Format& b : fs) {
                if ((a.tetrahedra_only || b.tetrahedra_only) && !tets) continue;
                SCOPED_TRACE(std::string(original.name) + ": " + a.label + " -> " + b.label);
                const Grid ga = through(original, a, "a");
                test::expect_positive_volumes(ga);
                const Grid gb = through(ga, b, "b");
                test::expect_positive_volumes(gb);
                test::expect_same_grid(original, gb, 0.0, a.ints_as_doubles || b.ints_as_doubles);
                ++conversions;
            }
    }
    // 4 non-tetrahedral meshes x 12 x 12 pairs + the tetrahedron x 13 x 13.
    EXPECT_EQ(conversions, 4 * 144 + 169);
}

}  // namespace

namespace {

// Every prefix of a valid file (and a few corrupted bytes) either reads or raises
// polyvol::Error naming the file; nothing else may happen (run it under ASan to see reads
// out of bounds).
TEST(FormatRoundTrip, TruncatedAndCorruptFilesFailCleanly) {
    const Grid g = test::every_cell_type_grid(true, std::nullopt);
    for (const Format& f : formats()) {
        if (f.tetrahedra_only || f.format == FileFormat::vtm) continue;
        const std::string path = test::temp_path(std::string("whole_") + f.label + f.extension);
        write_grid(g, path, f.format, f.options);
        const auto bytes = read_file_bytes(path);
        const std::string cut = test::temp_path(std::string("cut_") + f.label + f.extension);
        const std::size_t step = std::max<std::size_t>(1, bytes.size() / 150);
        int errors = 0;
        for (std::size_t n = 0; n < bytes.size(); n += step) {
            for (int corrupt = 0; corrupt < 2; ++corrupt) {
                std::vector<std::uint8_t> b(bytes.begin(), bytes.begin() + long(corrupt ? bytes.size() : n));
                if (corrupt) b[n] ^= 0x5a;
                test::write_file(std::string("cut_") + f.label + f.extension, b);
                const std::string spec[1] = {cut};
                try {
                    load_scene(spec);
                } catch (const Error& e) {
                    // The file at fault: the cut file itself or its sibling (.ele, .sol, ...).
                    const std::string stem = cut.substr(0, cut.size() - std::string(f.extension).size());
                    EXPECT_EQ(e.file().substr(0, stem.size()), stem) << f.label << " at " << n << ": " << e.what();
                    ++errors;
                }
            }
        }
        EXPECT_GT(errors, 0) << f.label;
    }
}

}  // namespace
