// SPDX-License-Identifier: MIT
// OpenFOAM cases: hand-written fixtures in tests/data (foam_mix: a pyramid, a tetrahedron and
// a prism; foam_split: two hexahedra whose shared face is two triangles, so both are
// polyhedra), cases written by bench/make_foam_case.py (numpy, not polyvol: a 2x2x2 hex block
// in ASCII and in binary with 64-bit labels; a 4x4x4 block with polyhedra), a binary case
// built byte by byte here (big-endian, 32-bit scalars), and bad input with its position.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "polyvol/convert/openfoam.hpp"
#include "polyvol/convert/scene_io.hpp"
#include "polyvol/mesh/cell_volume.hpp"
#include "test_format_util.hpp"

namespace {

using namespace polyvol;
using test::Bytes;
using test::expect_error_at;
namespace fs = std::filesystem;

std::string data(const std::string& name) { return std::string(POLYVOL_TEST_DATA_DIR) + "/" + name; }

std::vector<Index> vertices_of(const MeshData& m, std::size_t c) {
    const auto v = m.cells.vertices[c];
    return {v.begin(), v.end()};
}

/// A copy of a fixture case in a fresh temporary directory, to break.
std::string copy_case(const std::string& fixture, const std::string& name) {
    const fs::path dir = fs::path(test::temp_path("openfoam")) / name;
    fs::remove_all(dir);
    fs::create_directories(dir.parent_path());
    fs::copy(data(fixture), dir, fs::copy_options::recursive);
    return dir.string();
}

std::string slurp(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

void replace_in(const std::string& path, const std::string& from, const std::string& to) {
    std::string s = slurp(path);
    const std::size_t at = s.find(from);
    ASSERT_NE(at, std::string::npos) << from << " not in " << path;
    s.replace(at, from.size(), to);
    std::ofstream(path, std::ios::binary) << s;
}

/// The line (1-based) of the first occurrence of `text` in a file.
std::uint64_t line_of(const std::string& path, const std::string& text) {
    const std::string s = slurp(path);
    const std::size_t at = s.find(text);
    EXPECT_NE(at, std::string::npos) << text;
    return 1 + std::size_t(std::count(s.begin(), s.begin() + std::ptrdiff_t(at), '\n'));
}

double cell_centre_p(const glm::dvec3& c) { return 1.0 + 0.5 * std::sin(2.0 * c.x) * std::cos(1.5 * c.y) + 0.25 * c.z; }

TEST(OpenFoam, FindsTheCaseFromItsDirectoryControlDictOrMarker) {
    const std::string dir = data("foam_hex");
    EXPECT_EQ(openfoam_case_directory(dir), dir);
    EXPECT_EQ(openfoam_case_directory(dir + "/system/controlDict"), dir);
    EXPECT_EQ(openfoam_case_directory(dir + "/foam_hex.foam"), dir);
    EXPECT_EQ(openfoam_case_directory(dir + "/constant"), std::nullopt);
    EXPECT_EQ(format_from_extension(dir), FileFormat::openfoam);
    EXPECT_EQ(format_from_extension(dir + "/foam_hex.foam"), FileFormat::openfoam);
    EXPECT_EQ(format_from_extension(dir + "/system/controlDict"), FileFormat::openfoam);
    EXPECT_EQ(format_from_name("openfoam"), FileFormat::openfoam);
    EXPECT_TRUE(takes_time(FileFormat::openfoam));
    EXPECT_EQ(openfoam_times(dir), (std::vector<std::string>{"0", "0.5"}));
}

TEST(OpenFoam, HexBlockLatestTimeFieldsZonesAndNotes) {
    const MeshData m = read_openfoam_data(data("foam_hex"));
    EXPECT_EQ(m.name, "foam_hex");
    ASSERT_EQ(m.positions.size(), 27u);
    ASSERT_EQ(m.cells.size(), 8u);
    for (std::size_t c = 0; c < 8; ++c) EXPECT_EQ(m.cells.type[c], CellType::hexahedron) << c;
    EXPECT_EQ(m.positions[13], glm::dvec3(1, 1, 1));
    // Cell 0's first face is 4(1 4 13 10) (x = 1, out of it): it is the hexahedron's base
    // (0, 3, 2, 1), the far corners follow.
    EXPECT_EQ(vertices_of(m, 0), (std::vector<Index>{1, 10, 13, 4, 0, 9, 12, 3}));
    const CellVolumeCheck v = check_cell_volumes(m.positions, m.cells);
    EXPECT_EQ(v.positive, 8u);
    EXPECT_DOUBLE_EQ(v.total, 8.0);

    EXPECT_EQ(m.attributes.at("time"), 0.5);
    EXPECT_EQ(m.attributes.at("openfoam:boundary_patches"), 6.0);
    EXPECT_EQ(m.attributes.at("openfoam:fields_not_read"), 1.0);  // phi, a surfaceScalarField
    const auto* p = m.cell_properties.find<double>("p");
    const auto* u = m.cell_properties.find<glm::dvec3>("U");
    ASSERT_TRUE(p && u);
    // Cell c's centre is ((i + 0.5), (j + 0.5), (k + 0.5)) with c = i + 2 (j + 2 k).
    EXPECT_EQ((*p)[0], 1.432847476532115);
    EXPECT_EQ((*p)[7], 1.3306760666491857);
    for (std::size_t c = 0; c < 8; ++c) {
        const glm::dvec3 x(double(c % 2) + 0.5, double(c / 2 % 2) + 0.5, double(c / 4) + 0.5);
        EXPECT_NEAR((*p)[c], cell_centre_p(x), 1e-15) << c;
        EXPECT_EQ((*u)[c], glm::dvec3(x.x + 0.5 * x.y, -x.z, 0.125 * x.x * x.y)) << c;
    }
    const auto* zone = m.cell_properties.find<std::int32_t>("cellZone");
    ASSERT_TRUE(zone);
    EXPECT_EQ(*zone, (std::vector<std::int32_t>{0, -1, 0, -1, 0, -1, 0, 1}));
    EXPECT_EQ(m.attributes.at("cellZone:left"), 0.0);
    EXPECT_EQ(m.attributes.at("cellZone:corner"), 1.0);
}

TEST(OpenFoam, ChosenTimeByNameOrValueUniformFields) {
    for (const std::string t : {"0", "0.0", "0e0"}) {
        const MeshData m = read_openfoam_data(data("foam_hex/system/controlDict"), t);
        EXPECT_EQ(m.attributes.at("time"), 0.0) << t;
        EXPECT_EQ(*m.cell_properties.find<double>("p"), std::vector<double>(8, 0.0)) << t;
        EXPECT_EQ(*m.cell_properties.find<glm::dvec3>("U"), std::vector<glm::dvec3>(8, glm::dvec3(1, 0, 0))) << t;
        EXPECT_EQ(m.attributes.at("openfoam:fields_not_read"), 0.0);
    }
    EXPECT_EQ(read_openfoam_data(data("foam_hex"), "0.50").attributes.at("time"), 0.5);
    EXPECT_EQ(read_openfoam_data(data("foam_hex"), "latest").attributes.at("time"), 0.5);
}

TEST(OpenFoam, MissingTimeListsTheCaseTimes) {
    try {
        read_openfoam_data(data("foam_hex"), "2");
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(e.file(), data("foam_hex"));
        EXPECT_EQ(e.message(), "--time 2: no such time directory; the case has 0, 0.5");
    }
}

TEST(OpenFoam, BinaryCaseWith64BitLabelsReadsAsTheAsciiOne) {
    const MeshData a = read_openfoam_data(data("foam_hex"));
    const MeshData b = read_openfoam_data(data("foam_hex_binary/foam_hex_binary.foam"));
    EXPECT_EQ(a.positions, b.positions);
    ASSERT_EQ(a.cells.size(), b.cells.size());
    for (std::size_t c = 0; c < a.cells.size(); ++c) {
        EXPECT_EQ(a.cells.type[c], b.cells.type[c]);
        EXPECT_EQ(vertices_of(a, c), vertices_of(b, c));
    }
    EXPECT_EQ(*a.cell_properties.find<double>("p"), *b.cell_properties.find<double>("p"));
    EXPECT_EQ(*a.cell_properties.find<glm::dvec3>("U"), *b.cell_properties.find<glm::dvec3>("U"));
    EXPECT_EQ(b.attributes.at("time"), 0.5);
}

TEST(OpenFoam, PyramidTetrahedronPrismInVtkOrder) {
    const MeshData m = read_openfoam_data(data("foam_mix"));
    ASSERT_EQ(m.cells.size(), 3u);
    EXPECT_EQ(m.cells.type[0], CellType::pyramid);
    EXPECT_EQ(m.cells.type[1], CellType::tetrahedron);
    EXPECT_EQ(m.cells.type[2], CellType::wedge);
    EXPECT_EQ(vertices_of(m, 0), (std::vector<Index>{0, 1, 2, 3, 4}));
    EXPECT_EQ(vertices_of(m, 1), (std::vector<Index>{1, 5, 2, 4}));
    EXPECT_EQ(vertices_of(m, 2), (std::vector<Index>{0, 6, 1, 3, 7, 2}));
    const Grid g = to_grid(MeshData(m), "foam_mix");
    EXPECT_EQ(g.topology.n_faces(), 12);
    EXPECT_EQ(g.topology.n_boundary_faces(), 10);
    EXPECT_NEAR(cell_volume(g, CellHandle(0)), 1.0 / 3.0, 1e-15);
    EXPECT_NEAR(cell_volume(g, CellHandle(1)), 0.65 / 6.0, 1e-15);
    EXPECT_NEAR(cell_volume(g, CellHandle(2)), 0.4, 1e-15);
    test::expect_positive_volumes(g);
    EXPECT_EQ(*m.cell_properties.find<double>("T"), (std::vector<double>{1.5, 2.5, 3.5}));
    EXPECT_EQ(m.attributes.at("time"), 0.0);
    EXPECT_EQ(m.attributes.at("openfoam:boundary_patches"), 1.0);
    EXPECT_FALSE(m.cell_properties.contains("cellZone"));
}

TEST(OpenFoam, TextInEveryValidSpacingReadsAsThePlainForm) {
    // Faces and labels in their plain form go through a fast scanner; any other valid text
    // (line breaks and comments inside a face, tabs, CR LF, '+' signs, a space before '(')
    // through the general parser. Both give the same mesh, and a fault after such text is
    // still named at its line.
    const MeshData plain = read_openfoam_data(data("foam_mix"));
    const std::string dir = copy_case("foam_mix", "mix_spacing");
    const std::string faces = dir + "/constant/polyMesh/faces";
    const std::string owner = dir + "/constant/polyMesh/owner";
    replace_in(faces, "3(1 2 4)", "3\n(\n1 /* c */ 2\t4\n)");
    replace_in(faces, "4(0 3 2 1)", "4 (0  3 +2 1)\r");
    replace_in(faces, "3(0 1 4)", "3(0 1 4) // the third");
    const std::string o = slurp(owner);
    std::string crlf;
    for (char c : o) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
    std::ofstream(owner, std::ios::binary) << crlf;
    const MeshData odd = read_openfoam_data(dir);
    ASSERT_EQ(odd.cells.size(), plain.cells.size());
    for (std::size_t c = 0; c < plain.cells.size(); ++c) {
        EXPECT_EQ(odd.cells.type[c], plain.cells.type[c]) << c;
        EXPECT_EQ(vertices_of(odd, c), vertices_of(plain, c)) << c;
    }
    // Line numbers stay right past the odd faces: a point out of range further down.
    replace_in(faces, "4(1 6 7 2)", "4(1 6 7 9)");
    expect_error_at([&] { read_openfoam_data(dir); }, faces, Error::Where::line, line_of(faces, "4(1 6 7 9)"),
                    "face 10 uses point 9 of only 8");
}

TEST(OpenFoam, HexahedraWithASplitFaceArePolyhedra) {
    const MeshData m = read_openfoam_data(data("foam_split"));
    ASSERT_EQ(m.cells.size(), 2u);
    EXPECT_EQ(m.cells.type[0], CellType::polyhedron);
    EXPECT_EQ(m.cells.type[1], CellType::polyhedron);
    EXPECT_EQ(m.cells.polyhedron_face_count, (std::vector<Index>{7, 7}));
    // Cell 0: its two triangles (owner side, as listed), then its five quads.
    EXPECT_EQ(vertices_of(m, 0), (std::vector<Index>{1, 4, 10, 7, 0, 6, 9, 3}));
    const auto f0 = m.cells.polyhedron_faces[0];
    EXPECT_EQ(std::vector<Index>(f0.begin(), f0.end()), (std::vector<Index>{1, 4, 10}));
    // Cell 1 (the neighbour) sees the triangles reversed: 1 10 4 and 1 7 10.
    const auto f7 = m.cells.polyhedron_faces[7 + 5];
    EXPECT_EQ(std::vector<Index>(f7.begin(), f7.end()), (std::vector<Index>{1, 10, 4}));
    const Grid g = to_grid(MeshData(m), "foam_split");
    EXPECT_EQ(g.topology.n_faces(), 12);
    EXPECT_EQ(g.topology.n_boundary_faces(), 10);
    const CellVolumeCheck v = check_cell_volumes(g);
    EXPECT_EQ(v.positive, 2u);
    EXPECT_NEAR(v.total, 2.0, 1e-14);
    EXPECT_EQ(*m.cell_properties.find<double>("rho"), (std::vector<double>{0.25, 0.75}));
    EXPECT_EQ(*m.cell_properties.find<glm::dvec3>("U"), std::vector<glm::dvec3>(2, glm::dvec3(0, 0, -2)));
    EXPECT_EQ(m.attributes.at("time"), 1.0);
    EXPECT_FALSE(m.attributes.contains("openfoam:boundary_patches"));  // no boundary file
}

TEST(OpenFoam, PolyhedralBlockMixesHexahedraAndPolyhedra) {
    const MeshData m = read_openfoam_data(data("foam_poly_block"));
    ASSERT_EQ(m.cells.size(), 64u);
    std::size_t hexes = 0;
    for (std::size_t c = 0; c < 64; ++c) {
        // The internal x = 2 faces are split: the cells with i = 1 and i = 2 are polyhedra of
        // 7 faces (5 quads and the 2 triangles of their split face).
        const bool poly = c % 4 == 1 || c % 4 == 2;
        EXPECT_EQ(m.cells.type[c], poly ? CellType::polyhedron : CellType::hexahedron) << c;
        hexes += m.cells.type[c] == CellType::hexahedron;
    }
    EXPECT_EQ(hexes, 32u);
    EXPECT_EQ(m.cells.polyhedron_face_count, std::vector<Index>(32, 7));
    const CellVolumeCheck v = check_cell_volumes(m.positions, m.cells);
    EXPECT_EQ(v.positive, 64u);
    EXPECT_NEAR(v.total, 64.0, 1e-12);
}

/// foam_split as a binary case built here: big-endian, 32-bit labels and scalars.
std::string binary_split_case(const std::string& name, std::size_t cut_points_at = 0) {
    const std::string dir = copy_case("foam_split", name);
    auto header = [](const std::string& cls, const std::string& obj) {
        return "FoamFile\n{\n    version 2.0;\n    format binary;\n    arch \"MSB;label=32;scalar=32\";\n    class " + cls +
               ";\n    object " + obj + ";\n}\n";
    };
    Bytes pts;
    pts.endian = Endian::big;
    pts.text(header("vectorField", "points") + "12\n(");
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 3; ++i) pts.put(float(i)).put(float(j)).put(float(k));
    pts.text(")\n");
    if (cut_points_at) pts.b.resize(cut_points_at);
    std::ofstream(dir + "/constant/polyMesh/points", std::ios::binary)
        .write(reinterpret_cast<const char*>(pts.b.data()), std::streamsize(pts.b.size()));
    Bytes faces;
    faces.endian = Endian::big;
    const std::vector<std::vector<std::int32_t>> fl = {{1, 4, 10},     {1, 10, 7},    {0, 6, 9, 3},  {0, 1, 7, 6},
                                                       {3, 9, 10, 4},  {0, 3, 4, 1},  {6, 7, 10, 9}, {2, 5, 11, 8},
                                                       {1, 2, 8, 7},   {4, 10, 11, 5}, {1, 4, 5, 2},  {7, 8, 11, 10}};
    faces.text(header("faceCompactList", "faces") + "13(");
    std::int32_t off = 0;
    faces.put(off);
    for (const auto& f : fl) faces.put(off += std::int32_t(f.size()));
    faces.text(")\n" + std::to_string(off) + "(");
    for (const auto& f : fl)
        for (std::int32_t v : f) faces.put(v);
    faces.text(")\n");
    std::ofstream(dir + "/constant/polyMesh/faces", std::ios::binary)
        .write(reinterpret_cast<const char*>(faces.b.data()), std::streamsize(faces.b.size()));
    Bytes rho;
    rho.endian = Endian::big;
    rho.text(header("volScalarField", "rho") + "dimensions [1 -3 0 0 0 0 0];\ninternalField nonuniform List<scalar> 2(");
    rho.put(0.25f).put(0.75f).text(");\nboundaryField\n{\n}\n");
    std::ofstream(dir + "/1/rho", std::ios::binary).write(reinterpret_cast<const char*>(rho.b.data()), std::streamsize(rho.b.size()));
    return dir;
}

/// An ASCII case written here: points, faces (each a list of points), owner, neighbour.
std::string write_ascii_case(const std::string& name, const std::vector<glm::dvec3>& points,
                             const std::vector<std::vector<Index>>& faces, const std::vector<Index>& owner,
                             const std::vector<Index>& neighbour) {
    const fs::path dir = fs::path(test::temp_path("openfoam")) / name;
    fs::remove_all(dir);
    fs::create_directories(dir / "constant" / "polyMesh");
    fs::create_directories(dir / "system");
    std::ofstream(dir / "system" / "controlDict") << "FoamFile\n{\n    version 2.0;\n    format ascii;\n    class dictionary;\n"
                                                       "    object controlDict;\n}\n";
    const auto file = [&](const std::string& obj, const std::string& cls) {
        auto out = std::make_unique<std::ofstream>(dir / "constant" / "polyMesh" / obj);
        *out << "FoamFile\n{\n    version 2.0;\n    format ascii;\n    class " << cls << ";\n    object " << obj << ";\n}\n";
        return out;
    };
    {
        auto o = file("points", "vectorField");
        *o << points.size() << "\n(\n";
        for (const auto& p : points) *o << "(" << p.x << " " << p.y << " " << p.z << ")\n";
        *o << ")\n";
    }
    {
        auto o = file("faces", "faceList");
        *o << faces.size() << "\n(\n";
        for (const auto& face : faces) {
            *o << face.size() << "(";
            for (std::size_t i = 0; i < face.size(); ++i) *o << (i ? " " : "") << face[i];
            *o << ")\n";
        }
        *o << ")\n";
    }
    for (const auto& [obj, list] : {std::pair{"owner", &owner}, std::pair{"neighbour", &neighbour}}) {
        auto o = file(obj, "labelList");
        *o << list->size() << "\n(\n";
        for (Index v : *list) *o << v << "\n";
        *o << ")\n";
    }
    return dir.string();
}

TEST(OpenFoam, ADegenerateCellGetsTheVerticesItHas) {
    // Cell 1: four triangles, two flat back-to-back pairs (closed: each edge met once each
    // way), with 6 vertices where 4 triangles promise a tetrahedron's 4. It is a polyhedron of
    // its 6 vertices, and the tetrahedron before it keeps its own.
    std::vector<glm::dvec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int k = 0; k < 2; ++k)
        for (const glm::dvec3 q : {glm::dvec3(2, 0, 0), glm::dvec3(3, 0, 0), glm::dvec3(2, 1, 0)}) p.push_back(q + glm::dvec3(0, 0, k));
    const std::string dir = write_ascii_case("degenerate", p,
                                             {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3},   // the tetrahedron, outward
                                              {4, 5, 6}, {4, 6, 5}, {7, 8, 9}, {7, 9, 8}},
                                             {0, 0, 0, 0, 1, 1, 1, 1}, {});
    const MeshData m = read_openfoam_data(dir);
    ASSERT_EQ(m.cells.size(), 2u);
    EXPECT_EQ(m.cells.type[0], CellType::tetrahedron);
    EXPECT_EQ(m.cells.type[1], CellType::polyhedron);
    EXPECT_EQ(check_cell_volumes(m.positions, m.cells).positive, 1u);  // the tetrahedron
    EXPECT_EQ(vertices_of(m, 1), (std::vector<Index>{4, 5, 6, 7, 8, 9}));
    EXPECT_EQ(m.cells.polyhedron_face_count, std::vector<Index>{4});
    EXPECT_EQ(m.cells.polyhedron_faces.size(), 4u);
}

TEST(OpenFoam, BlockOfSeveralChunksWithPolyhedraInEach) {
    // 40 x 30 x 30 = 36,000 hexahedra: the cells are shaped in chunks of 32,768 on every core.
    // The x faces between i = 5 and 6 where j = k are split in two triangles, so those cells
    // are polyhedra of 7 faces, in both chunks; the rest stay hexahedra.
    const int nx = 40, ny = 30, nz = 30;
    const auto point = [&](int i, int j, int k) { return static_cast<Index>(i + (nx + 1) * (j + (ny + 1) * k)); };
    const auto cell = [&](int i, int j, int k) { return static_cast<Index>(i + nx * (j + ny * k)); };
    std::vector<glm::dvec3> p;
    for (int k = 0; k <= nz; ++k)
        for (int j = 0; j <= ny; ++j)
            for (int i = 0; i <= nx; ++i) p.emplace_back(i, j, k);
    std::vector<std::vector<Index>> faces;
    std::vector<Index> owner, neighbour;
    const auto add = [&](std::vector<Index> f, Index o, Index n) {
        faces.push_back(std::move(f));
        owner.push_back(o);
        if (n != invalid_index) neighbour.push_back(n);
    };
    // Internal faces first (each with its neighbour), then the boundary.
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const Index c = cell(i, j, k);
                if (i + 1 < nx) {
                    const Index a = point(i + 1, j, k), b = point(i + 1, j + 1, k), q = point(i + 1, j + 1, k + 1),
                                d = point(i + 1, j, k + 1);
                    if (i == 5 && j == k) add({a, b, q}, c, cell(i + 1, j, k)), add({a, q, d}, c, cell(i + 1, j, k));
                    else add({a, b, q, d}, c, cell(i + 1, j, k));
                }
                if (j + 1 < ny)
                    add({point(i, j + 1, k), point(i, j + 1, k + 1), point(i + 1, j + 1, k + 1), point(i + 1, j + 1, k)}, c,
                        cell(i, j + 1, k));
                if (k + 1 < nz)
                    add({point(i, j, k + 1), point(i + 1, j, k + 1), point(i + 1, j + 1, k + 1), point(i, j + 1, k + 1)}, c,
                        cell(i, j, k + 1));
            }
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j) {
            add({point(0, j, k), point(0, j, k + 1), point(0, j + 1, k + 1), point(0, j + 1, k)}, cell(0, j, k), invalid_index);
            add({point(nx, j, k), point(nx, j + 1, k), point(nx, j + 1, k + 1), point(nx, j, k + 1)}, cell(nx - 1, j, k),
                invalid_index);
        }
    for (int k = 0; k < nz; ++k)
        for (int i = 0; i < nx; ++i) {
            add({point(i, 0, k), point(i + 1, 0, k), point(i + 1, 0, k + 1), point(i, 0, k + 1)}, cell(i, 0, k), invalid_index);
            add({point(i, ny, k), point(i, ny, k + 1), point(i + 1, ny, k + 1), point(i + 1, ny, k)}, cell(i, ny - 1, k),
                invalid_index);
        }
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            add({point(i, j, 0), point(i, j + 1, 0), point(i + 1, j + 1, 0), point(i + 1, j, 0)}, cell(i, j, 0), invalid_index);
            add({point(i, j, nz), point(i + 1, j, nz), point(i + 1, j + 1, nz), point(i, j + 1, nz)}, cell(i, j, nz - 1),
                invalid_index);
        }
    const MeshData m = read_openfoam_data(write_ascii_case("chunks", p, faces, owner, neighbour));
    ASSERT_EQ(m.cells.size(), std::size_t(nx * ny * nz));
    std::size_t polyhedra = 0;
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const bool poly = (i == 5 || i == 6) && j == k;
                ASSERT_EQ(m.cells.type[cell(i, j, k)], poly ? CellType::polyhedron : CellType::hexahedron) << i << " " << j << " " << k;
                polyhedra += poly;
            }
    EXPECT_EQ(polyhedra, 60u);
    EXPECT_EQ(m.cells.polyhedron_face_count, std::vector<Index>(60, 7));
    EXPECT_EQ(m.cells.polyhedron_faces.size(), 60u * 7u);
    const CellVolumeCheck v = check_cell_volumes(m.positions, m.cells);
    EXPECT_EQ(v.positive, std::size_t(nx * ny * nz));
    EXPECT_NEAR(v.total, double(nx * ny * nz), 1e-6);
}

TEST(OpenFoam, BinaryBigEndianFloatCaseBuiltByteByByte) {
    const MeshData a = read_openfoam_data(data("foam_split"));
    const MeshData b = read_openfoam_data(binary_split_case("split_binary"));
    EXPECT_EQ(a.positions, b.positions);
    ASSERT_EQ(b.cells.size(), 2u);
    for (std::size_t c = 0; c < 2; ++c) EXPECT_EQ(vertices_of(a, c), vertices_of(b, c));
    EXPECT_EQ(a.cells.polyhedron_faces.values(), b.cells.polyhedron_faces.values());
    EXPECT_EQ(*b.cell_properties.find<double>("rho"), (std::vector<double>{0.25, 0.75}));
}

TEST(OpenFoam, TruncatedBinaryPointsNameTheByte) {
    // Header, "12\n(" and 5 of the 36 floats: the array ends at byte header + 4 + 20.
    const std::string full = binary_split_case("split_binary_full");
    const std::string header_and_count = slurp(full + "/constant/polyMesh/points").substr(0, slurp(full + "/constant/polyMesh/points").find("12\n(") + 4);
    const std::string dir = binary_split_case("split_binary_cut", header_and_count.size() + 20);
    expect_error_at([&] { read_openfoam_data(dir); }, dir + "/constant/polyMesh/points", Error::Where::byte,
                    header_and_count.size(), "file ends early");
}

TEST(OpenFoam, TruncatedAsciiFileNamesTheLastLine) {
    const std::string dir = copy_case("foam_mix", "mix_truncated");
    const std::string points = dir + "/constant/polyMesh/points";
    std::string s = slurp(points);
    s.resize(s.find("(0.5 0 -0.8)"));
    std::ofstream(points, std::ios::binary) << s;
    expect_error_at([&] { read_openfoam_data(dir); }, points, Error::Where::line, line_of(points, "(1.5 0.5 0.3)") + 1,
                    "file ends early");
}

TEST(OpenFoam, FaceCountThatDoesNotMatchItsList) {
    const std::string dir = copy_case("foam_mix", "mix_11_faces");
    const std::string faces = dir + "/constant/polyMesh/faces";
    replace_in(faces, "4(0 3 7 6)\n", "");
    expect_error_at([&] { read_openfoam_data(dir); }, faces, Error::Where::line, line_of(faces, "4(1 6 7 2)") + 1,
                    "the list says 12 faces but holds 11");
}

TEST(OpenFoam, ACountBeyondTheFileIsAnErrorNotAnAllocation) {
    // A count of a million million entries in a file of a few hundred bytes: named at its
    // line before anything is allocated for it (it used to end as "out of memory").
    {
        const std::string dir = copy_case("foam_mix", "mix_huge_face_count");
        const std::string faces = dir + "/constant/polyMesh/faces";
        replace_in(faces, "\n12\n(", "\n1000000000000\n(");
        expect_error_at([&] { read_openfoam_data(dir); }, faces, Error::Where::line, line_of(faces, "1000000000000") + 1,
                        "the face count says 1000000000000 entries, but only 117 bytes follow");
    }
    {
        const std::string dir = copy_case("foam_hex_binary", "hex_binary_huge_points");
        const std::string points = dir + "/constant/polyMesh/points";
        const std::string text = slurp(points);
        const std::size_t at = text.find("\n\n27(");  // the count, then the raw points
        ASSERT_NE(at, std::string::npos);
        std::string broken = text;
        broken.replace(at + 2, 2, "99999999999");
        std::ofstream(points, std::ios::binary) << broken;
        EXPECT_THROW(read_openfoam_data(dir), Error);
        try {
            read_openfoam_data(dir);
        } catch (const Error& e) {
            EXPECT_EQ(e.file(), points);
            EXPECT_NE(std::string(e.what()).find("the point count says 99999999999 entries, but only"), std::string::npos)
                << e.what();
        }
    }
}

TEST(OpenFoam, OwnerAndNeighbourOutOfRange) {
    {
        const std::string dir = copy_case("foam_split", "split_owner_range");
        const std::string owner = dir + "/constant/polyMesh/owner";
        replace_in(owner, "12(0 0 0 0 0 0 0 1 1 1 1 1)", "12(0 0 0 0 0 0 0 1 1 2 1 1)");
        expect_error_at([&] { read_openfoam_data(dir); }, owner, Error::Where::line, line_of(owner, "12(0"),
                        "owner value 2 is out of range (nCells 2)");
    }
    {
        const std::string dir = copy_case("foam_mix", "mix_neighbour_range");
        const std::string nb = dir + "/constant/polyMesh/neighbour";
        replace_in(nb, "(\n1\n2\n)", "(\n1\n-4\n)");
        expect_error_at([&] { read_openfoam_data(dir); }, nb, Error::Where::line, line_of(nb, "-4"),
                        "neighbour value -4 is out of range");
    }
    {
        const std::string dir = copy_case("foam_mix", "mix_face_point_range");
        const std::string faces = dir + "/constant/polyMesh/faces";
        replace_in(faces, "3(2 4 5)", "3(2 4 8)");
        expect_error_at([&] { read_openfoam_data(dir); }, faces, Error::Where::line, line_of(faces, "3(2 4 8)"),
                        "face 6 uses point 8 of only 8");
    }
    {
        const std::string dir = copy_case("foam_mix", "mix_face_repeats");
        const std::string faces = dir + "/constant/polyMesh/faces";
        replace_in(faces, "4(1 6 7 2)", "4(1 6 1 2)");
        expect_error_at([&] { read_openfoam_data(dir); }, faces, Error::Where::line, line_of(faces, "4(1 6 1 2)"),
                        "face 10 lists point 1 twice");
    }
    {
        // The owner file has one entry fewer than there are faces.
        const std::string dir = copy_case("foam_mix", "mix_owner_count");
        const std::string owner = dir + "/constant/polyMesh/owner";
        replace_in(owner, "12\n(\n0\n", "11\n(\n");
        expect_error_at([&] { read_openfoam_data(dir); }, owner, Error::Where::line, 1,
                        "owner has 11 entries for the 12 faces");
    }
}

TEST(OpenFoam, FacesThatDoNotCloseACell) {
    // The tetrahedron loses its face 3(2 4 5) (faces and owner stay in step).
    const std::string dir = copy_case("foam_mix", "mix_open_cell");
    const std::string faces = dir + "/constant/polyMesh/faces";
    const std::string owner = dir + "/constant/polyMesh/owner";
    replace_in(faces, "3(2 4 5)\n", "");
    replace_in(faces, "\n12\n(", "\n11\n(");
    replace_in(owner, "12\n(\n0\n0\n0\n0\n0\n1\n1\n1\n2", "11\n(\n0\n0\n0\n0\n0\n1\n1\n2");
    // Cell 1 (the tetrahedron) now has faces 3(1 2 5), 3(4 1 5) and, reversed, 3(1 2 4): its
    // edge 2-5 in face 5 is met by no other face.
    expect_error_at([&] { read_openfoam_data(dir); }, faces, Error::Where::line, line_of(faces, "3(1 2 5)"),
                    "the faces of cell 1 do not close it");
}

TEST(OpenFoam, BinaryOpenCellNamesTheFaceByte) {
    // In the binary case, face 3 (0 1 7 6) of cell 0 becomes 0 1 6 7 (its labels 12 and 13
    // swapped): the sorted edges of cell 0 first miss 6-0 going back, from face 2 (0 6 9 3),
    // whose labels start at label 6. The labels follow "13(" + 13 offsets + ")\n46(".
    const std::string dir = binary_split_case("split_binary_open");
    const std::string faces = dir + "/constant/polyMesh/faces";
    std::string s = slurp(faces);
    const std::size_t labels = s.find(")\n46(") + 5;
    std::swap_ranges(s.begin() + std::ptrdiff_t(labels + 12 * 4), s.begin() + std::ptrdiff_t(labels + 13 * 4),
                     s.begin() + std::ptrdiff_t(labels + 13 * 4));
    std::ofstream(faces, std::ios::binary) << s;
    expect_error_at([&] { read_openfoam_data(dir); }, faces, Error::Where::byte, labels + 6 * 4,
                    "the faces of cell 0 do not close it: its edge 0-6 (in face 2) is met by no other of its faces the other way");
}

TEST(OpenFoam, GzippedFilesReadAsThePlainOnes) {
    // gzip (the tool, not polyvol) compresses the faces and the field, as OpenFOAM's
    // writeCompression does: faces.gz and 0/T.gz stand where faces and 0/T were.
    const std::string dir = copy_case("foam_mix", "mix_gz");
    ASSERT_EQ(std::system(("gzip -9 " + dir + "/constant/polyMesh/faces " + dir + "/0/T").c_str()), 0);
    ASSERT_FALSE(fs::exists(dir + "/constant/polyMesh/faces"));
    const MeshData a = read_openfoam_data(data("foam_mix"));
    const MeshData b = read_openfoam_data(dir);
    ASSERT_EQ(b.cells.size(), 3u);
    for (std::size_t c = 0; c < 3; ++c) EXPECT_EQ(vertices_of(a, c), vertices_of(b, c));
    EXPECT_EQ(*b.cell_properties.find<double>("T"), (std::vector<double>{1.5, 2.5, 3.5}));
    // An error in a gzipped file names the .gz file and the line in its text.
    const std::string bad = copy_case("foam_mix", "mix_gz_bad");
    replace_in(bad + "/constant/polyMesh/faces", "3(2 4 5)", "3(2 4 9)");
    const std::uint64_t line = line_of(bad + "/constant/polyMesh/faces", "3(2 4 9)");
    ASSERT_EQ(std::system(("gzip " + bad + "/constant/polyMesh/faces").c_str()), 0);
    expect_error_at([&] { read_openfoam_data(bad); }, bad + "/constant/polyMesh/faces.gz", Error::Where::line, line,
                    "face 6 uses point 9 of only 8");
}

TEST(OpenFoam, BinaryFaceWithARepeatedPointNamesItsByte) {
    // Face 2 (0 6 9 3) becomes 0 6 9 6: its labels start at label 6 of the list.
    const std::string dir = binary_split_case("split_binary_repeat");
    const std::string faces = dir + "/constant/polyMesh/faces";
    std::string s = slurp(faces);
    const std::size_t labels = s.find(")\n46(") + 5;
    std::copy_n(s.begin() + std::ptrdiff_t(labels + 7 * 4), 4, s.begin() + std::ptrdiff_t(labels + 9 * 4));
    std::ofstream(faces, std::ios::binary) << s;
    expect_error_at([&] { read_openfoam_data(dir); }, faces, Error::Where::byte, labels + 6 * 4,
                    "face 2 lists point 6 twice");
}

TEST(OpenFoam, NotACase) {
    const std::string dir = test::temp_path("openfoam_not_a_case");
    fs::create_directories(dir);
    EXPECT_EQ(openfoam_case_directory(dir), std::nullopt);
    EXPECT_EQ(format_from_extension(dir), std::nullopt);
    try {
        read_openfoam_data(dir);
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_EQ(e.file(), dir);
    }
}

}  // namespace
