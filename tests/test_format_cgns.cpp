// SPDX-License-Identifier: MIT
// CGNS: files made by the CGNS tools (plot3d_to_cgns on the blunt fin, tetgen_to_cgns on a
// hand-written TetGen cube), files written here through the CGNS library itself (MIXED,
// NGON_n/NFACE_n, bad counts and indices), polyvol's own output read back and passed through
// cgnscheck, and truncated files.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numeric>

#include <cgnslib.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "polyvol/convert/cgns.hpp"
#include "polyvol/convert/plot3d.hpp"
#include "polyvol/convert/scene_io.hpp"
#include "polyvol/convert/tetgen_files.hpp"
#include "test_format_util.hpp"

namespace {

using namespace polyvol;

bool have_tool(const std::string& name) { return std::system(("command -v " + name + " >/dev/null 2>&1").c_str()) == 0; }

/// Runs a command; its exit code, and its output in `out`.
int run(const std::string& cmd, std::string* out = nullptr) {
    const std::string log = test::temp_path("cgns_tool.log");
    const int status = std::system((cmd + " >" + log + " 2>&1").c_str());
    if (out) {
        std::ifstream f(log);
        *out = std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
    }
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string tests_data(const std::string& name) { return std::string(POLYVOL_TESTS_DATA_DIR) + "/" + name; }

std::pair<double, double> range(const std::vector<double>& v) {
    const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
    return {*lo, *hi};
}

Scene load(const std::string& path) {
    const std::string spec[1] = {path};
    return load_scene(spec);
}

/// cgnscheck's verdict on a file: exit code 0 and no ERROR line.
void expect_cgnscheck_passes(const std::string& path) {
    if (!have_tool("cgnscheck")) GTEST_SKIP() << "cgnscheck (Debian cgns-convert) not installed";
    std::string out;
    EXPECT_EQ(run("cgnscheck " + path, &out), 0) << out;
    EXPECT_EQ(out.find("ERROR"), std::string::npos) << out;
}

TEST(FormatCgns, BluntFinThroughPlot3dToCgnsMatchesThePlot3dOriginal) {
    if (!have_tool("plot3d_to_cgns")) GTEST_SKIP() << "plot3d_to_cgns (Debian cgns-convert) not installed";
    const std::string xyz = std::string(POLYVOL_DATA_DIR) + "/bluntfinxyz.bin";
    const std::string q = std::string(POLYVOL_DATA_DIR) + "/bluntfinq.bin";
    const std::string cgns = test::temp_path("bluntfin.cgns");
    std::filesystem::remove(cgns);
    // Single block, whole format, big-endian IEEE, 32-bit reals: the bundled files' layout.
    ASSERT_EQ(run("plot3d_to_cgns -s -Mieee " + xyz + " " + q + " " + cgns), 0);
    const Scene p3d = load(xyz + "+" + q);
    const Scene s = load(cgns);
    ASSERT_EQ(p3d.size(), 1u);
    ASSERT_EQ(s.size(), 1u);
    const Grid& a = p3d.grids()[0];
    const Grid& b = s.grids()[0];
    EXPECT_EQ(b.name, "Zone1");
    EXPECT_EQ(b.kind, GridKind::curvilinear);
    EXPECT_EQ(b.dims, (std::array<Index, 3>{40, 32, 32}));
    EXPECT_EQ(b.n_vertices(), 40960u);
    EXPECT_EQ(b.topology.n_cells(), 39 * 31 * 31);
    EXPECT_EQ(b.topology.n_cells(), a.topology.n_cells());
    EXPECT_EQ(b.topology.n_faces(), a.topology.n_faces());
    EXPECT_EQ(b.positions, a.positions);
    const auto da = range(a.vertex_properties.get<double>("density"));
    const auto db = range(b.vertex_properties.get<double>("density"));
    EXPECT_EQ(da, db);
    EXPECT_EQ(a.vertex_properties.get<double>("density"), b.vertex_properties.get<double>("density"));
    EXPECT_EQ(a.vertex_properties.get<double>("energy"), b.vertex_properties.get<double>("energy"));
    EXPECT_EQ(a.vertex_properties.get<glm::dvec3>("momentum"), b.vertex_properties.get<glm::dvec3>("momentum"));
    // The PLOT3D reader's figures for the blunt fin's density (float32 values, exactly).
    EXPECT_FLOAT_EQ(static_cast<float>(db.first), static_cast<float>(da.first));
    EXPECT_GT(db.second, db.first);
    expect_cgnscheck_passes(cgns);
}

TEST(FormatCgns, TetgenToCgnsReadsWithTheTetgenFilesCounts) {
    if (!have_tool("tetgen_to_cgns")) GTEST_SKIP() << "tetgen_to_cgns (Debian cgns-convert) not installed";
    const std::string dir = test::temp_path("tetgen_cube");
    std::filesystem::create_directories(dir);
    for (const char* ext : {".node", ".ele", ".face"})
        std::filesystem::copy_file(tests_data(std::string("cube") + ext), dir + "/cube" + ext,
                                   std::filesystem::copy_options::overwrite_existing);
    const std::string cgns = dir + "/cube.cgns";
    std::filesystem::remove(cgns);
    ASSERT_EQ(run("cd " + dir + " && tetgen_to_cgns cube cube.cgns"), 0);
    const Grid tet = read_tetgen(dir + "/cube.node");
    const std::string spec[1] = {cgns};
    const std::vector<MeshData> m = load_meshes(spec);
    ASSERT_EQ(m.size(), 1u);
    EXPECT_EQ(m[0].positions.size(), 8u);
    EXPECT_EQ(m[0].cells.size(), 6u);
    EXPECT_EQ(m[0].positions, tet.positions);
    for (std::size_t c = 0; c < 6; ++c) {
        EXPECT_EQ(m[0].cells.type[c], CellType::tetrahedron);
        const auto a = tet.topology.cell_vertices(CellHandle(static_cast<Index>(c)));
        const auto b = m[0].cells.vertices[c];
        EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin(), b.end())) << "cell " << c;
    }
    // The 12 boundary triangles (six "Tri Group" sections) are counted, not read as cells.
    EXPECT_EQ(m[0].attributes.at("cgns:skipped_boundary_elements"), 12.0);
    const Grid g = to_grid(m[0], cgns);
    test::expect_positive_volumes(g);
    EXPECT_EQ(g.topology.n_boundary_faces(), 12);
}

/// Writes a file through the CGNS library directly (not polyvol's writer).
struct RawCgns {
    int fn = -1, B = 0, Z = 0;
    RawCgns(const std::string& path, cgsize_t n_vertices, cgsize_t n_cells, const std::vector<double>& x,
            const std::vector<double>& y, const std::vector<double>& z) {
        EXPECT_EQ(cg_open(path.c_str(), CG_MODE_WRITE, &fn), CG_OK) << cg_get_error();
        EXPECT_EQ(cg_base_write(fn, "Base", 3, 3, &B), CG_OK);
        const cgsize_t size[3] = {n_vertices, n_cells, 0};
        EXPECT_EQ(cg_zone_write(fn, B, "Block", size, CGNS_ENUMV(Unstructured), &Z), CG_OK);
        int C = 0;
        EXPECT_EQ(cg_coord_write(fn, B, Z, CGNS_ENUMV(RealDouble), "CoordinateX", x.data(), &C), CG_OK);
        EXPECT_EQ(cg_coord_write(fn, B, Z, CGNS_ENUMV(RealDouble), "CoordinateY", y.data(), &C), CG_OK);
        EXPECT_EQ(cg_coord_write(fn, B, Z, CGNS_ENUMV(RealDouble), "CoordinateZ", z.data(), &C), CG_OK);
    }
    ~RawCgns() { cg_close(fn); }
};

// A unit cube's corners and a point above it: the cube as one hexahedron, the pyramid on it.
const std::vector<double> cx{0, 1, 1, 0, 0, 1, 1, 0, 0.5}, cy{0, 0, 1, 1, 0, 0, 1, 1, 0.5}, cz{0, 0, 0, 0, 1, 1, 1, 1, 2};

TEST(FormatCgns, MixedSectionWithBoundaryFacesAndCellCentredFields) {
    const std::string path = test::temp_path("raw_mixed.cgns");
    {
        RawCgns f(path, 9, 2, cx, cy, cz);
        // hexahedron, the pyramid on its top face, and the top's outer half as a TRI_3.
        const std::vector<cgsize_t> conn{CGNS_ENUMV(HEXA_8), 1, 2, 3, 4, 5, 6, 7, 8, CGNS_ENUMV(PYRA_5), 5, 6, 7, 8, 9,
                                         CGNS_ENUMV(TRI_3),  1, 2, 3};
        const std::vector<cgsize_t> offsets{0, 9, 15, 19};
        int S = 0;
        ASSERT_EQ(cg_poly_section_write(f.fn, f.B, f.Z, "Mixed", CGNS_ENUMV(MIXED), 1, 3, 0, conn.data(), offsets.data(), &S),
                  CG_OK);
        int sol = 0, F = 0;
        ASSERT_EQ(cg_sol_write(f.fn, f.B, f.Z, "Cells", CGNS_ENUMV(CellCenter), &sol), CG_OK);
        const double p[2] = {0.25, -7.5};
        ASSERT_EQ(cg_field_write(f.fn, f.B, f.Z, sol, CGNS_ENUMV(RealDouble), "Pressure", p, &F), CG_OK);
        ASSERT_EQ(cg_sol_write(f.fn, f.B, f.Z, "Nodes", CGNS_ENUMV(Vertex), &sol), CG_OK);
        const double t[9] = {1, 2, 3, 4, 5, 6, 7, 8, 9};
        ASSERT_EQ(cg_field_write(f.fn, f.B, f.Z, sol, CGNS_ENUMV(RealDouble), "Temperature", t, &F), CG_OK);
    }
    const Scene s = load(path);
    ASSERT_EQ(s.size(), 1u);
    const Grid& g = s.grids()[0];
    EXPECT_EQ(g.name, "Block");
    ASSERT_EQ(g.topology.n_cells(), 2);
    EXPECT_EQ(g.topology.cell_type(CellHandle(0)), CellType::hexahedron);
    EXPECT_EQ(g.topology.cell_type(CellHandle(1)), CellType::pyramid);
    test::expect_positive_volumes(g);
    EXPECT_EQ(g.cell_properties.get<double>("pressure"), (std::vector<double>{0.25, -7.5}));
    EXPECT_EQ(g.vertex_properties.get<double>("Temperature"), (std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9}));
    EXPECT_EQ(g.attributes.at("cgns:skipped_boundary_elements"), 1.0);
}

TEST(FormatCgns, EveryVolumeElementTypeReadsByItsCornersWithTheLibrarysNodeCount) {
    // One element of each volume type, its node count from the library (cg_npe), not from
    // polyvol: the cell is read by its corners, the first 4, 5, 6 or 8 nodes.
    const std::vector<std::pair<CGNS_ENUMT(ElementType_t), CellType>> types = {
        {CGNS_ENUMV(TETRA_4), CellType::tetrahedron},  {CGNS_ENUMV(TETRA_10), CellType::tetrahedron},
        {CGNS_ENUMV(TETRA_16), CellType::tetrahedron}, {CGNS_ENUMV(TETRA_20), CellType::tetrahedron},
        {CGNS_ENUMV(PYRA_5), CellType::pyramid},       {CGNS_ENUMV(PYRA_13), CellType::pyramid},
        {CGNS_ENUMV(PYRA_14), CellType::pyramid},      {CGNS_ENUMV(PYRA_21), CellType::pyramid},
        {CGNS_ENUMV(PYRA_29), CellType::pyramid},      {CGNS_ENUMV(PYRA_30), CellType::pyramid},
        {CGNS_ENUMV(PENTA_6), CellType::wedge},        {CGNS_ENUMV(PENTA_15), CellType::wedge},
        {CGNS_ENUMV(PENTA_18), CellType::wedge},       {CGNS_ENUMV(PENTA_24), CellType::wedge},
        {CGNS_ENUMV(PENTA_38), CellType::wedge},       {CGNS_ENUMV(PENTA_40), CellType::wedge},
        {CGNS_ENUMV(HEXA_8), CellType::hexahedron},    {CGNS_ENUMV(HEXA_20), CellType::hexahedron},
        {CGNS_ENUMV(HEXA_27), CellType::hexahedron},   {CGNS_ENUMV(HEXA_32), CellType::hexahedron},
        {CGNS_ENUMV(HEXA_56), CellType::hexahedron},   {CGNS_ENUMV(HEXA_64), CellType::hexahedron}};
    for (const auto& [type, cell_type] : types) {
        int npe = 0;
        ASSERT_EQ(cg_npe(type, &npe), CG_OK);
        const std::string name = cg_ElementTypeName(type);
        const std::string path = test::temp_path("one_" + name + ".cgns");
        {
            const auto n = static_cast<std::size_t>(npe);
            std::vector<double> x(n), y(n), z(n);
            for (int i = 0; i < npe; ++i) x[std::size_t(i)] = i, y[std::size_t(i)] = i * i, z[std::size_t(i)] = 1.0 / (1 + i);
            RawCgns f(path, npe, 1, x, y, z);
            std::vector<cgsize_t> conn(static_cast<std::size_t>(npe));
            for (int i = 0; i < npe; ++i) conn[std::size_t(i)] = i + 1;
            int S = 0;
            ASSERT_EQ(cg_section_write(f.fn, f.B, f.Z, "Cells", type, 1, 1, 0, conn.data(), &S), CG_OK) << name;
        }
        const Scene sc = load(path);
        ASSERT_EQ(sc.size(), 1u) << name;
        const Grid& g = sc.grids()[0];
        ASSERT_EQ(g.topology.n_cells(), 1) << name;
        EXPECT_EQ(g.topology.cell_type(CellHandle(0)), cell_type) << name;
        std::vector<Index> corners;
        for (const Index v : g.topology.cell_vertices(CellHandle(0))) corners.push_back(v);
        std::sort(corners.begin(), corners.end());
        std::vector<Index> first(corners.size());
        std::iota(first.begin(), first.end(), Index(0));
        EXPECT_EQ(corners, first) << name;
        EXPECT_EQ(corners.size(), std::size_t(descriptor(cell_type).n_vertices)) << name;
    }
}

TEST(FormatCgns, NgonNfacePolyhedraFromTheLibrary) {
    const std::string path = test::temp_path("raw_poly.cgns");
    // Two unit cubes side by side (x 0..1 and 1..2) as polyhedra sharing the face x = 1.
    const std::vector<double> x{0, 1, 2, 0, 1, 2, 0, 1, 2, 0, 1, 2}, y{0, 0, 0, 1, 1, 1, 0, 0, 0, 1, 1, 1},
        z{0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1};
    {
        RawCgns f(path, 12, 2, x, y, z);
        // 11 faces (1-based vertices), each with its normal along +x, +y or +z.
        const std::vector<std::vector<cgsize_t>> faces{
            {1, 4, 10, 7},  {2, 5, 11, 8},  {3, 6, 12, 9},                  // x = 0, 1, 2
            {1, 7, 8, 2},   {2, 8, 9, 3},   {4, 10, 11, 5}, {5, 11, 12, 6},  // y = 0 (two), y = 1 (two)
            {1, 2, 5, 4},   {2, 3, 6, 5},   {7, 8, 11, 10}, {8, 9, 12, 11},  // z = 0 (two), z = 1 (two)
        };
        std::vector<cgsize_t> conn, off{0};
        for (const auto& fv : faces) conn.insert(conn.end(), fv.begin(), fv.end()), off.push_back(static_cast<cgsize_t>(conn.size()));
        int S = 0;
        ASSERT_EQ(cg_poly_section_write(f.fn, f.B, f.Z, "Faces", CGNS_ENUMV(NGON_n), 1, 11, 0, conn.data(), off.data(), &S), CG_OK);
        // Face normals: +x +y +z each; a face whose normal points into the cell is negated.
        const std::vector<cgsize_t> cells{-1, 2, -4, 6, -8, 10, -2, 3, -5, 7, -9, 11};
        const std::vector<cgsize_t> coff{0, 6, 12};
        ASSERT_EQ(cg_poly_section_write(f.fn, f.B, f.Z, "Cells", CGNS_ENUMV(NFACE_n), 12, 13, 0, cells.data(), coff.data(), &S), CG_OK);
    }
    const Scene s = load(path);  // builds the faces: a shared face used twice the same way would fail
    const Grid& g = s.grids()[0];
    ASSERT_EQ(g.topology.n_cells(), 2);
    EXPECT_EQ(g.topology.cell_type(CellHandle(0)), CellType::polyhedron);
    EXPECT_EQ(g.topology.cell_type(CellHandle(1)), CellType::polyhedron);
    EXPECT_EQ(g.topology.n_faces(), 11);
    EXPECT_EQ(g.topology.n_boundary_faces(), 10);
    std::vector<Index> v1(g.topology.cell_vertices(CellHandle(1)).begin(), g.topology.cell_vertices(CellHandle(1)).end());
    std::sort(v1.begin(), v1.end());
    EXPECT_EQ(v1, (std::vector<Index>{1, 2, 4, 5, 7, 8, 10, 11}));
}

TEST(FormatCgns, BadCountsAndIndicesNameTheZoneAndSection) {
    const std::string range_path = test::temp_path("raw_bad_index.cgns");
    {
        RawCgns f(range_path, 9, 1, cx, cy, cz);
        const std::vector<cgsize_t> conn{1, 2, 3, 99};
        int S = 0;
        ASSERT_EQ(cg_section_write(f.fn, f.B, f.Z, "Tets", CGNS_ENUMV(TETRA_4), 1, 1, 0, conn.data(), &S), CG_OK);
    }
    test::expect_error_at([&] { load(range_path); }, range_path, Error::Where::none, 0,
                          "zone 'Block' section 'Tets': element 1: vertex 99 is out of range 1..9");
    const std::string count_path = test::temp_path("raw_bad_count.cgns");
    {
        RawCgns f(count_path, 9, 5, cx, cy, cz);  // declares 5 cells, holds 1
        const std::vector<cgsize_t> conn{1, 2, 3, 5};
        int S = 0;
        ASSERT_EQ(cg_section_write(f.fn, f.B, f.Z, "Tets", CGNS_ENUMV(TETRA_4), 1, 1, 0, conn.data(), &S), CG_OK);
    }
    test::expect_error_at([&] { load(count_path); }, count_path, Error::Where::none, 0,
                          "zone 'Block': the zone declares 5 cells, its sections hold 1 volume elements");
}

TEST(FormatCgns, AZoneSizeItsArraysDoNotHoldIsAnErrorNotAnAllocation) {
    // Two thousand million vertices declared (48 GB of positions), no coordinates stored: the
    // reader looks at what the file holds before it allocates what the header says. (Coordinate
    // arrays shorter than the zone libcgns refuses itself, at cg_open.)
    const std::string path = test::temp_path("raw_huge_zone.cgns");
    {
        int fn = -1, B = 0, Z = 0;
        ASSERT_EQ(cg_open(path.c_str(), CG_MODE_WRITE, &fn), CG_OK) << cg_get_error();
        ASSERT_EQ(cg_base_write(fn, "Base", 3, 3, &B), CG_OK);
        const cgsize_t size[3] = {2000000000, 1, 0};
        ASSERT_EQ(cg_zone_write(fn, B, "Huge", size, CGNS_ENUMV(Unstructured), &Z), CG_OK);
        cg_close(fn);
    }
    try {
        load(path);
        ADD_FAILURE() << "read";
    } catch (const Error& e) {
        EXPECT_EQ(e.file(), path);
        EXPECT_NE(e.message().find("zone 'Huge' GridCoordinates: missing: the zone declares 2000000000 vertices and "
                                   "stores no coordinates"),
                  std::string::npos)
            << e.message();
    }
}

TEST(FormatCgns, OversetIblankFromAZoneSubRegion) {
    const std::string path = test::temp_path("raw_subregion.cgns");
    {
        int fn = -1, B = 0, Z = 0, C = 0, S = 0;
        ASSERT_EQ(cg_open(path.c_str(), CG_MODE_WRITE, &fn), CG_OK);
        ASSERT_EQ(cg_base_write(fn, "Base", 3, 3, &B), CG_OK);
        const cgsize_t size[9] = {4, 3, 3, 3, 2, 2, 0, 0, 0};
        ASSERT_EQ(cg_zone_write(fn, B, "Block", size, CGNS_ENUMV(Structured), &Z), CG_OK);
        std::vector<double> x, y, z;
        for (int k = 0; k < 3; ++k)
            for (int j = 0; j < 3; ++j)
                for (int i = 0; i < 4; ++i) x.push_back(i), y.push_back(j), z.push_back(k);
        ASSERT_EQ(cg_coord_write(fn, B, Z, CGNS_ENUMV(RealDouble), "CoordinateX", x.data(), &C), CG_OK);
        ASSERT_EQ(cg_coord_write(fn, B, Z, CGNS_ENUMV(RealDouble), "CoordinateY", y.data(), &C), CG_OK);
        ASSERT_EQ(cg_coord_write(fn, B, Z, CGNS_ENUMV(RealDouble), "CoordinateZ", z.data(), &C), CG_OK);
        // Points (1,1,1) blanked, (4,3,3) a fringe point (-1, kept).
        const cgsize_t pts[6] = {1, 1, 1, 4, 3, 3};
        ASSERT_EQ(cg_subreg_ptset_write(fn, B, Z, "Overset", 3, CGNS_ENUMV(Vertex), CGNS_ENUMV(PointList), 2, pts, &S), CG_OK);
        ASSERT_EQ(cg_goto(fn, B, "Zone_t", Z, "ZoneSubRegion_t", S, "end"), CG_OK);
        const int ib[2] = {0, -1};
        const cgsize_t n = 2;
        ASSERT_EQ(cg_array_write("Iblank", CGNS_ENUMV(Integer), 1, &n, ib), CG_OK);
        cg_close(fn);
    }
    const Grid g = load(path).grids()[0];
    EXPECT_EQ(g.kind, GridKind::curvilinear);
    EXPECT_EQ(g.topology.n_cells(), 11);  // 12 less the one around point (1,1,1)
    const auto& ib = g.vertex_properties.get<std::int32_t>("iblank");
    EXPECT_EQ(ib[0], 0);
    EXPECT_EQ(ib[35], -1);
    EXPECT_EQ(std::count(ib.begin(), ib.end(), 1), 34);
}

/// Two curvilinear blocks, the second with IBLANK zeros, with vertex and cell fields.
Scene blocks_scene() {
    Scene scene;
    for (int b = 0; b < 2; ++b) {
        const std::array<Index, 3> dims{4, 3, 3};
        std::vector<glm::dvec3> p;
        for (Index k = 0; k < 3; ++k)
            for (Index j = 0; j < 3; ++j)
                for (Index i = 0; i < 4; ++i) p.push_back({i + 0.1 * j + 10.0 * b, j * 1.0 / 3.0, k * 0.7});
        std::vector<std::int32_t> iblank;
        if (b == 1) {
            iblank.assign(p.size(), 1);
            iblank[0] = 0;  // blanks the block's first cell
            iblank[3] = 2;  // overset: another grid's point, kept
        }
        Grid g = make_curvilinear_grid(b == 0 ? "left" : "right", dims, p, iblank);
        std::vector<double> density(p.size());
        for (std::size_t i = 0; i < p.size(); ++i) density[i] = 1.0 / (1.0 + double(i)) + b;
        g.vertex_properties.add("density", density);
        std::vector<double> cellv(g.topology.n_cells());
        for (std::size_t c = 0; c < cellv.size(); ++c) cellv[c] = 0.5 + double(c) / 3.0;
        g.cell_properties.add("vorticity", cellv);
        scene.add(std::move(g));
    }
    return scene;
}

TEST(FormatCgns, StructuredMultiZoneWithIblankRoundTripsAndPassesCgnscheck) {
    const Scene scene = blocks_scene();
    ASSERT_EQ(scene.grids()[1].topology.n_cells(), 11);  // 12 less the blanked one
    const std::string path = test::temp_path("blocks.cgns");
    write_scene(scene, path, FileFormat::cgns);
    const Scene back = load(path);
    ASSERT_EQ(back.size(), 2u);
    for (std::size_t b = 0; b < 2; ++b) {
        const Grid& a = scene.grids()[b];
        const Grid& r = back.grids()[b];
        EXPECT_EQ(r.name, a.name);
        EXPECT_EQ(r.kind, GridKind::curvilinear);
        EXPECT_EQ(r.dims, a.dims);
        test::expect_same_grid(a, r);
    }
    EXPECT_EQ(back.grids()[1].vertex_properties.get<std::int32_t>("iblank")[3], 2);
    expect_cgnscheck_passes(path);
}

TEST(FormatCgns, UnstructuredMixedTypesRoundTripAndPassCgnscheck) {
    const Grid g = test::every_cell_type_grid();
    const std::string path = test::temp_path("mixed.cgns");
    write_grid(g, path, FileFormat::cgns);
    const Scene back = load(path);
    ASSERT_EQ(back.size(), 1u);
    test::expect_same_grid(g, back.grids()[0]);
    test::expect_positive_volumes(back.grids()[0]);
    expect_cgnscheck_passes(path);
    for (CellType t : {CellType::tetrahedron, CellType::hexahedron, CellType::wedge, CellType::pyramid}) {
        const Grid one = test::every_cell_type_grid(true, t);
        const std::string p1 = test::temp_path(std::string("one_") + std::string(cell_type_name(t)) + ".cgns");
        write_grid(one, p1, FileFormat::cgns);
        test::expect_same_grid(one, load(p1).grids()[0]);
        expect_cgnscheck_passes(p1);
    }
}

TEST(FormatCgns, TensorsAsTheirSidsComponentsRoundTrip) {
    // A full tensor is written as NAMEXX, NAMEXY, ... NAMEZZ and a symmetric one as NAMEXX,
    // NAMEYY, NAMEZZ, NAMEXY, NAMEYZ, NAMEXZ (VTK's order), the SIDS way of naming
    // components; they read back as one field of 9 or 6 components.
    Grid g = test::every_cell_type_grid();
    const std::size_t nv = g.n_vertices(), nc = g.topology.n_cells();
    TupleArray full{9, {}}, symmetric{6, {}}, cell_full{9, {}};
    for (std::size_t i = 0; i < nv * 9; ++i) full.values.push_back(0.5 * double(i));
    for (std::size_t i = 0; i < nv * 6; ++i) symmetric.values.push_back(100.0 - double(i));
    for (std::size_t i = 0; i < nc * 9; ++i) cell_full.values.push_back(-double(i));
    g.vertex_properties.add_tuples("stress", full);
    g.vertex_properties.add_tuples("strain", symmetric);
    g.cell_properties.add_tuples("flux", cell_full);
    const std::string path = test::temp_path("tensors.cgns");
    write_grid(g, path, FileFormat::cgns);
    int fn = 0;
    ASSERT_EQ(cg_open(path.c_str(), CG_MODE_READ, &fn), CG_OK);
    std::vector<std::string> names;
    for (int S = 1; S <= 2; ++S) {
        int nfields = 0;
        ASSERT_EQ(cg_nfields(fn, 1, 1, S, &nfields), CG_OK);
        for (int F = 1; F <= nfields; ++F) {
            char name[33] = {};
            CGNS_ENUMT(DataType_t) type;
            ASSERT_EQ(cg_field_info(fn, 1, 1, S, F, &type, name), CG_OK);
            names.emplace_back(name);
        }
    }
    cg_close(fn);
    for (const char* n : {"stressXX", "stressXY", "stressZY", "stressZZ", "strainXX", "strainYY", "strainXZ", "fluxYX"})
        EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
    const Scene back = load(path);
    ASSERT_EQ(back.size(), 1u);
    const Grid& b = back.grids()[0];
    ASSERT_NE(b.vertex_properties.find_tuples("stress"), nullptr);
    EXPECT_EQ(*b.vertex_properties.find_tuples("stress"), full);
    ASSERT_NE(b.vertex_properties.find_tuples("strain"), nullptr);
    EXPECT_EQ(*b.vertex_properties.find_tuples("strain"), symmetric);
    ASSERT_NE(b.cell_properties.find_tuples("flux"), nullptr);
    EXPECT_EQ(*b.cell_properties.find_tuples("flux"), cell_full);
    expect_cgnscheck_passes(path);
}

TEST(FormatCgns, PolyhedraRoundTripAsNgonNfaceAndPassCgnscheck) {
    // A hexahedral polyhedron, a tetrahedron on it, and a second polyhedron sharing a face.
    CellArrays cells;
    cells.add_polyhedron({{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}});
    cells.add(CellType::tetrahedron, {4, 5, 7, 8});
    cells.add_polyhedron({{1, 2, 10, 9}, {5, 11, 12, 6}, {1, 9, 11, 5}, {9, 10, 12, 11}, {10, 2, 6, 12}, {2, 1, 5, 6}});
    const std::vector<glm::dvec3> pts{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1},
                                      {0, 1, 1}, {0, 0, 2}, {2, 0, 0}, {2, 1, 0}, {2, 0, 1}, {2, 1, 1}};
    Grid poly("poly", pts, cells);
    poly.cell_properties.add<double>("q", {1.5, 2.5, 3.5});
    const std::string path = test::temp_path("poly.cgns");
    write_grid(poly, path, FileFormat::cgns);
    const Grid back = load(path).grids()[0];
    ASSERT_EQ(back.topology.n_cells(), 3);
    // The file holds the tetrahedron (its section) first, then the polyhedra.
    EXPECT_EQ(back.topology.cell_type(CellHandle(0)), CellType::tetrahedron);
    EXPECT_EQ(back.topology.cell_type(CellHandle(1)), CellType::polyhedron);
    EXPECT_EQ(back.topology.cell_type(CellHandle(2)), CellType::polyhedron);
    EXPECT_EQ(back.cell_properties.get<double>("q"), (std::vector<double>{2.5, 1.5, 3.5}));
    EXPECT_EQ(back.topology.n_faces(), poly.topology.n_faces());
    EXPECT_EQ(back.topology.n_boundary_faces(), poly.topology.n_boundary_faces());
    // The first polyhedron's faces come back as written, vertex for vertex.
    for (Index k = 0; k < 6; ++k) {
        const auto a = poly.topology.cells().polyhedron_faces[k];
        const auto b = back.topology.cells().polyhedron_faces[k];
        EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin(), b.end())) << "face " << k;
    }
    expect_cgnscheck_passes(path);
}

TEST(FormatCgns, TruncatedFilesFailNamingTheFile) {
    const Grid g = test::every_cell_type_grid();
    const std::string path = test::temp_path("whole.cgns");
    write_grid(g, path, FileFormat::cgns);
    const auto bytes = read_file_bytes(path);
    for (std::size_t n : {std::size_t(0), std::size_t(8), std::size_t(100), bytes.size() / 3, bytes.size() / 2, bytes.size() - 100}) {
        const std::vector<std::uint8_t> b(bytes.begin(), bytes.begin() + static_cast<long>(n));
        const std::string cut = test::write_file("cut.cgns", b);
        try {
            load(cut);
            ADD_FAILURE() << "a file cut at byte " << n << " read";
        } catch (const Error& e) {
            EXPECT_EQ(e.file(), cut) << n << ": " << e.what();
        }
    }
}

TEST(FormatCgns, FormatNameExtensionAndMagic) {
    EXPECT_EQ(format_from_extension("a/b.CGNS"), FileFormat::cgns);
    EXPECT_EQ(format_from_name("cgns"), FileFormat::cgns);
    EXPECT_EQ(format_name(FileFormat::cgns), "cgns");
    EXPECT_FALSE(takes_time(FileFormat::cgns));
    const std::string bad = test::write_file("not.cgns", std::string("$MeshFormat\n"));
    test::expect_error_at([&] { check_magic(bad, FileFormat::cgns); }, bad, Error::Where::byte, 0,
                          "HDF5 signature or an ADF header expected");
    const std::string ok = test::temp_path("magic.cgns");
    write_grid(test::every_cell_type_grid(), ok, FileFormat::cgns);
    EXPECT_NO_THROW(check_magic(ok, FileFormat::cgns));
    // The older ADF form, converted by the CGNS tools' hdf2adf, reads the same.
    if (!have_tool("hdf2adf")) GTEST_SKIP() << "hdf2adf (Debian cgns-convert) not installed";
    const std::string adf = test::temp_path("magic_adf.cgns");
    std::filesystem::remove(adf);
    ASSERT_EQ(run("hdf2adf " + ok + " " + adf), 0);
    EXPECT_EQ(read_file_bytes(adf)[4], 'A');
    EXPECT_NO_THROW(check_magic(adf, FileFormat::cgns));
    test::expect_same_grid(test::every_cell_type_grid(), load(adf).grids()[0]);
}

}  // namespace

namespace {

using polyvol::testing::run_cli;

TEST(FormatCgnsCli, ConvertCgnsToVtuToGmshToCgnsKeepsEveryCellAndValue) {
    const Grid g = test::every_cell_type_grid();
    const std::string a = test::temp_path("cli_mixed.cgns"), b = test::temp_path("cli_mixed.vtu"),
                      c = test::temp_path("cli_mixed.msh"), d = test::temp_path("cli_mixed_back.cgns");
    write_grid(g, a, FileFormat::cgns);
    ASSERT_EQ(run_cli("convert " + a + " " + b).code, 0);
    ASSERT_EQ(run_cli("convert " + b + " " + c).code, 0);
    const auto r = run_cli("convert " + c + " " + d + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["format"], "cgns");
    EXPECT_EQ(j["grids"][0]["vertices"], 23);
    EXPECT_EQ(j["grids"][0]["cells"], nlohmann::json({{"tet", 1}, {"hex", 1}, {"wedge", 1}, {"pyramid", 1}}));
    EXPECT_EQ(j["grids"][0]["cell_volumes"]["inverted"], 0);
    const Grid back = load(d).grids()[0];
    test::expect_same_grid(g, back, 0.0, true);  // Gmsh views hold the int32 "zone" as doubles
    expect_cgnscheck_passes(d);
}

TEST(FormatCgnsCli, InfoAndRenderReadABlockScene) {
    const std::string path = test::temp_path("cli_blocks.cgns");
    write_scene(blocks_scene(), path, FileFormat::cgns);
    const auto info = run_cli("info " + path + " --json");
    ASSERT_EQ(info.code, 0) << info.err;
    const auto j = nlohmann::json::parse(info.out);
    ASSERT_EQ(j["grids"].size(), 2u);
    EXPECT_EQ(j["grids"][0]["name"], "left");
    EXPECT_EQ(j["grids"][1]["name"], "right");
    EXPECT_EQ(j["grids"][1]["cells"]["hex"], 11);
    const std::string png = test::temp_path("cli_blocks.png");
    std::filesystem::remove(png);
    const auto render = run_cli("render " + path + " --field density --xray 0,2 --size 32x32 --out " + png);
    EXPECT_EQ(render.code, 0) << render.err;
    EXPECT_TRUE(std::filesystem::exists(png));
}

TEST(FormatCgnsCli, BadFilesExitTwoNamingTheFileWithNoOutput) {
    const std::string whole = test::temp_path("cli_whole.cgns");
    write_grid(test::every_cell_type_grid(), whole, FileFormat::cgns);
    const auto bytes = read_file_bytes(whole);
    const std::string cut =
        test::write_file("cli_cut.cgns", std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + long(bytes.size() / 2)));
    const std::string out = test::temp_path("cli_cut.vtu");
    std::filesystem::remove(out);
    auto r = run_cli("convert " + cut + " " + out);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find(cut), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out));
    // A mesh with an out-of-range vertex (written by the library): the zone and section named.
    const std::string bad = test::temp_path("raw_bad_index.cgns");
    if (std::filesystem::exists(bad)) {
        r = run_cli("convert " + bad + " " + out);
        EXPECT_EQ(r.code, 2);
        EXPECT_NE(r.err.find("zone 'Block' section 'Tets'"), std::string::npos) << r.err;
        EXPECT_FALSE(std::filesystem::exists(out));
    }
    // Writing: a failure (here: ASCII asked for) leaves nothing behind.
    const std::string none = test::temp_path("cli_none.cgns");
    std::filesystem::remove(none);
    r = run_cli("convert " + whole + " " + none + " --encoding ascii");
    EXPECT_EQ(r.code, 2);
    EXPECT_FALSE(std::filesystem::exists(none));
}

}  // namespace
