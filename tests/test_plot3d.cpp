// SPDX-License-Identifier: MIT
// PLOT3D reader and writer: fixtures written byte by byte here (not by the library), in
// every layout; the bundled blunt fin and multi-grid data; every kind of bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "polyvol/convert/plot3d.hpp"

using namespace polyvol;

namespace {

const std::string data_dir = POLYVOL_DATA_DIR;
const std::string bluntfin_xyz = data_dir + "/bluntfinxyz.bin";
const std::string bluntfin_q = data_dir + "/bluntfinq.bin";
const std::string multi_xyz = data_dir + "/multi-bin.xyz";
const std::string multi_q = data_dir + "/multi-bin.q";

using Bytes = std::vector<std::uint8_t>;

// ---- a small writer of our own, independent of the library's -------------------------

struct Dims {
    int ni, nj, nk;
    int n() const { return ni * nj * nk; }
};

/// The fixture's analytic fields at point p of block b (exact in float32).
struct Point {
    int i, j, k;
};
Point ijk(const Dims& d, int p) { return {p % d.ni, p / d.ni % d.nj, p / d.ni / d.nj}; }
double coord(int b, const Dims& d, int p, int axis) {
    const Point q = ijk(d, p);
    if (axis == 0) return 0.5 * q.i + 0.125 * q.j + 10.0 * b;
    if (axis == 1) return 0.25 * q.j - 2.0 + 0.0625 * q.k;
    return 2.0 * q.k + 0.5 * q.i;
}
double density(int b, const Dims& d, int p) {
    const Point q = ijk(d, p);
    return 1.0 + 0.5 * q.i + 0.25 * q.j + 0.125 * q.k + b;
}
double momentum(int, const Dims& d, int p, int axis) {
    const Point q = ijk(d, p);
    return axis == 0 ? q.i + 0.5 : axis == 1 ? -q.j : 0.25 * q.k;
}
double energy(int b, const Dims& d, int p) {
    const Point q = ijk(d, p);
    return 20.0 + q.i + q.j + q.k + b;
}
double function_value(int b, int var, int p) { return var == 0 ? 0.5 * p + b : -1.0 * p - var; }
std::int32_t iblank_value(int b, int p) { return b == 0 && p == 0 ? 0 : (p == 1 ? 2 : 1); }
const double q_header[4] = {2.5, 0.25, 1.0e6, 3.5};

/// Appends values in a layout: endianness, records, float or double, or ASCII text.
class Fixture {
public:
    explicit Fixture(const Plot3dLayout& l) : l_(l) {}

    void begin() {
        start_ = out.size();
        if (markers()) out.resize(out.size() + std::size_t(l_.record_marker_bytes));
    }
    void end() {
        if (l_.ascii) {
            text("\n");
            return;
        }
        if (!markers()) return;
        const std::size_t m = std::size_t(l_.record_marker_bytes);
        const std::uint64_t size = out.size() - start_ - m;
        const Bytes marker = encode(size, int(m));
        std::copy(marker.begin(), marker.end(), out.begin() + std::ptrdiff_t(start_));
        out.insert(out.end(), marker.begin(), marker.end());
    }
    void i32(std::int32_t v) {
        if (l_.ascii) return text(std::to_string(v) + " ");
        const Bytes b = encode(std::uint64_t(std::uint32_t(v)), 4);
        out.insert(out.end(), b.begin(), b.end());
    }
    void real(double v) {
        if (l_.ascii) {
            char buf[64];
            std::snprintf(buf, sizeof buf, "%.17g ", v);
            return text(buf);
        }
        if (l_.real_bytes == 4) {
            const Bytes b = encode(std::bit_cast<std::uint32_t>(static_cast<float>(v)), 4);
            out.insert(out.end(), b.begin(), b.end());
        } else {
            const Bytes b = encode(std::bit_cast<std::uint64_t>(v), 8);
            out.insert(out.end(), b.begin(), b.end());
        }
    }
    void text(const std::string& s) { out.insert(out.end(), s.begin(), s.end()); }

    Bytes out;

private:
    bool markers() const { return !l_.ascii && l_.record_marker_bytes != 0; }
    /// The low `n` bytes of v, most significant first for big-endian.
    Bytes encode(std::uint64_t v, int n) const {
        Bytes b(static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i) {
            const auto byte = std::uint8_t(v >> (8 * i));
            b[std::size_t(l_.endian == Endian::little ? i : n - 1 - i)] = byte;
        }
        return b;
    }

    Plot3dLayout l_;
    std::size_t start_ = 0;
};

void header(Fixture& f, const Plot3dLayout& l, const std::vector<Dims>& blocks, int nvar = 0) {
    if (l.multi_grid) {
        f.begin();
        f.i32(std::int32_t(blocks.size()));
        f.end();
    }
    f.begin();
    for (const Dims& d : blocks) {
        f.i32(d.ni);
        f.i32(d.nj);
        f.i32(d.nk);
        if (nvar) f.i32(nvar);
    }
    f.end();
}

Bytes grid_file(const Plot3dLayout& l, const std::vector<Dims>& blocks) {
    Fixture f(l);
    header(f, l, blocks);
    for (int b = 0; b < int(blocks.size()); ++b) {
        const Dims& d = blocks[std::size_t(b)];
        f.begin();
        for (int axis = 0; axis < 3; ++axis)
            for (int p = 0; p < d.n(); ++p) f.real(coord(b, d, p, axis));
        if (l.iblank)
            for (int p = 0; p < d.n(); ++p) f.i32(iblank_value(b, p));
        f.end();
    }
    return f.out;
}

Bytes q_file(const Plot3dLayout& l, const std::vector<Dims>& blocks) {
    Fixture f(l);
    header(f, l, blocks);
    for (int b = 0; b < int(blocks.size()); ++b) {
        const Dims& d = blocks[std::size_t(b)];
        f.begin();
        f.real(q_header[0] + b);
        f.real(q_header[1]);
        f.real(q_header[2]);
        f.real(q_header[3] + b);
        f.end();
        f.begin();
        for (int p = 0; p < d.n(); ++p) f.real(density(b, d, p));
        for (int axis = 0; axis < 3; ++axis)
            for (int p = 0; p < d.n(); ++p) f.real(momentum(b, d, p, axis));
        for (int p = 0; p < d.n(); ++p) f.real(energy(b, d, p));
        f.end();
    }
    return f.out;
}

Bytes function_file(const Plot3dLayout& l, const std::vector<Dims>& blocks, int nvar) {
    Fixture f(l);
    header(f, l, blocks, nvar);
    for (int b = 0; b < int(blocks.size()); ++b) {
        f.begin();
        for (int v = 0; v < nvar; ++v)
            for (int p = 0; p < blocks[std::size_t(b)].n(); ++p) f.real(function_value(b, v, p));
        f.end();
    }
    return f.out;
}

std::string temp_path(const std::string& name) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string test = std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : test)
        if (c == '/') c = '_';
    const auto dir = std::filesystem::temp_directory_path() / "polyvol_test_plot3d";
    std::filesystem::create_directories(dir);
    return (dir / (test + "_" + name)).string();
}

std::string save(const std::string& name, const Bytes& bytes) {
    const std::string path = temp_path(name);
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    return path;
}

Bytes load(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return Bytes(std::istreambuf_iterator<char>(in), {});
}

/// Runs f, which must throw polyvol::Error; returns it.
template <class F>
Error expect_error(F&& f) {
    try {
        f();
    } catch (const Error& e) {
        return e;
    }
    ADD_FAILURE() << "no polyvol::Error thrown";
    return Error("none");
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

Plot3dLayout layout(Endian e, int markers, bool multi, int real, bool iblank, bool ascii = false) {
    Plot3dLayout l;
    l.endian = e;
    l.record_marker_bytes = markers;
    l.multi_grid = multi;
    l.real_bytes = real;
    l.iblank = iblank;
    l.ascii = ascii;
    return l;
}

const std::vector<Dims> one_block{{3, 4, 5}};
const std::vector<Dims> two_blocks{{3, 4, 5}, {2, 3, 2}};

/// Checks grids read from the fixture files against the analytic fields, exactly.
void expect_fixture(const std::vector<Grid>& grids, const std::vector<Dims>& blocks, const std::string& stem,
                    bool iblank, bool q, int nvar) {
    ASSERT_EQ(grids.size(), blocks.size());
    for (int b = 0; b < int(blocks.size()); ++b) {
        const Grid& g = grids[std::size_t(b)];
        const Dims& d = blocks[std::size_t(b)];
        SCOPED_TRACE("block " + std::to_string(b + 1));
        EXPECT_EQ(g.name, blocks.size() == 1 ? stem : stem + "/" + std::to_string(b + 1));
        EXPECT_EQ(g.kind, GridKind::curvilinear);
        EXPECT_EQ(g.dims, (std::array<Index, 3>{Index(d.ni), Index(d.nj), Index(d.nk)}));
        ASSERT_EQ(g.n_vertices(), Index(d.n()));
        const Index hexes = Index((d.ni - 1) * (d.nj - 1) * (d.nk - 1));
        // Point 0 of block 1 is blanked: the one hexahedron at that corner goes.
        EXPECT_EQ(g.topology.n_cells(), iblank && b == 0 ? hexes - 1 : hexes);
        int wrong = 0;
        for (int p = 0; p < d.n(); ++p)
            for (int a = 0; a < 3; ++a) wrong += g.positions[std::size_t(p)][a] != coord(b, d, p, a);
        EXPECT_EQ(wrong, 0) << "coordinates differ";
        if (iblank) {
            const auto& ib = g.vertex_properties.get<std::int32_t>("iblank");
            for (int p = 0; p < d.n(); ++p) wrong += ib[std::size_t(p)] != iblank_value(b, p);
            EXPECT_EQ(wrong, 0) << "IBLANK differs";
        } else {
            EXPECT_FALSE(g.vertex_properties.contains("iblank"));
        }
        if (q) {
            EXPECT_EQ(g.attributes.at("mach"), q_header[0] + b);
            EXPECT_EQ(g.attributes.at("alpha"), q_header[1]);
            EXPECT_EQ(g.attributes.at("reynolds"), q_header[2]);
            EXPECT_EQ(g.attributes.at("time"), q_header[3] + b);
            const auto& rho = g.vertex_properties.get<double>("density");
            const auto& m = g.vertex_properties.get<glm::dvec3>("momentum");
            const auto& e = g.vertex_properties.get<double>("energy");
            const auto& v = g.vertex_properties.get<glm::dvec3>("velocity");
            for (int p = 0; p < d.n(); ++p) {
                const std::size_t s = std::size_t(p);
                wrong += rho[s] != density(b, d, p) || e[s] != energy(b, d, p);
                for (int a = 0; a < 3; ++a)
                    wrong +=
                        m[s][a] != momentum(b, d, p, a) || v[s][a] != momentum(b, d, p, a) / density(b, d, p);
            }
            EXPECT_EQ(wrong, 0) << "Q values differ";
        } else {
            EXPECT_FALSE(g.vertex_properties.contains("density"));
            EXPECT_TRUE(g.attributes.empty());
        }
        for (int var = 0; var < nvar; ++var) {
            std::string name = "f";
            name += std::to_string(var);  // not "f" + s: GCC 12 warns falsely (-Wrestrict)
            const auto& f = g.vertex_properties.get<double>(name);
            for (int p = 0; p < d.n(); ++p) wrong += f[std::size_t(p)] != function_value(b, var, p);
        }
        EXPECT_EQ(wrong, 0) << "function values differ";
    }
}

// ---- every layout, read back ------------------------------------------------------------

struct LayoutCase {
    std::string name;
    Plot3dLayout layout;
};

class Plot3dLayouts : public ::testing::TestWithParam<LayoutCase> {};

TEST_P(Plot3dLayouts, ReadsFixtureExactlyAndDetectsTheLayout) {
    const Plot3dLayout& l = GetParam().layout;
    const auto& blocks = l.multi_grid ? two_blocks : one_block;
    const std::string xyz = save("grid.xyz", grid_file(l, blocks));
    const std::string q = save("grid.q", q_file(l, blocks));
    const std::string f = save("grid.f", function_file(l, blocks, 2));
    const std::string functions[] = {f};
    const Plot3dData data = read_plot3d_data(xyz, q, functions);
    const std::string stem = std::filesystem::path(xyz).stem().string();
    expect_fixture(data.grids, blocks, stem, l.iblank, true, 2);

    ASSERT_EQ(data.files.size(), 3u);
    for (const auto& report : data.files) {
        Plot3dLayout expected = l;
        if (report.kind != Plot3dFileKind::grid) expected.iblank = false;
        if (l.ascii) expected = layout(Endian::big, 0, l.multi_grid, 8, expected.iblank, true);
        EXPECT_EQ(report.layout, expected) << report.path << ": " << report.note;
        EXPECT_EQ(report.trailing, 0u);
    }
    EXPECT_EQ(data.files[0].note, describe(l.ascii ? data.files[0].layout : l));

    // The grid alone, and forcing every aspect gives the same.
    expect_fixture(read_plot3d(xyz, "", {}), blocks, stem, l.iblank, false, 0);
    Plot3dOptions forced;
    forced.ascii = l.ascii;
    forced.multi_grid = l.multi_grid;
    forced.iblank = l.iblank;
    if (!l.ascii) {
        forced.endian = l.endian;
        forced.fortran_records = l.record_marker_bytes != 0;
        if (l.record_marker_bytes) forced.record_marker_bytes = l.record_marker_bytes;
        forced.real_bytes = l.real_bytes;
    }
    expect_fixture(read_plot3d(xyz, "", {}, forced), blocks, stem, l.iblank, false, 0);
}

TEST_P(Plot3dLayouts, WriterRoundTrips) {
    const Plot3dLayout& l = GetParam().layout;
    const auto& blocks = l.multi_grid ? two_blocks : one_block;
    const Bytes xyz_bytes = grid_file(l, blocks), q_bytes = q_file(l, blocks),
                f_bytes = function_file(l, blocks, 2);
    const std::string f = save("in.f", f_bytes);
    const std::string functions[] = {f};
    const auto grids = read_plot3d(save("in.xyz", xyz_bytes), save("in.q", q_bytes), functions);

    const std::string out_xyz = temp_path("out.xyz"), out_q = temp_path("out.q"), out_f = temp_path("out.f");
    const std::string fields[] = {"f0", "f1"};
    write_plot3d(out_xyz, out_q, grids, l);
    write_plot3d_function(out_f, grids, fields, l);
    if (!l.ascii) {
        // Binary: the library writes exactly what our own writer wrote.
        EXPECT_EQ(load(out_xyz), xyz_bytes);
        EXPECT_EQ(load(out_q), q_bytes);
        EXPECT_EQ(load(out_f), f_bytes);
    }
    const std::string out_functions[] = {out_f};
    const auto again = read_plot3d(out_xyz, out_q, out_functions);
    const std::string stem = std::filesystem::path(out_xyz).stem().string();
    expect_fixture(again, blocks, stem, l.iblank, true, 2);

    // Re-writing what was read back is byte-identical.
    const std::string re_xyz = temp_path("re.xyz"), re_q = temp_path("re.q"), re_f = temp_path("re.f");
    write_plot3d(re_xyz, re_q, again, l);
    write_plot3d_function(re_f, again, fields, l);
    EXPECT_EQ(load(re_xyz), load(out_xyz));
    EXPECT_EQ(load(re_q), load(out_q));
    EXPECT_EQ(load(re_f), load(out_f));
}

INSTANTIATE_TEST_SUITE_P(
    AllLayouts, Plot3dLayouts,
    ::testing::Values(LayoutCase{"BigWholeFloat", layout(Endian::big, 0, false, 4, false)},
                      LayoutCase{"LittleWholeFloat", layout(Endian::little, 0, false, 4, false)},
                      LayoutCase{"BigWholeDoubleIblank", layout(Endian::big, 0, false, 8, true)},
                      LayoutCase{"LittleWholeDoubleMulti", layout(Endian::little, 0, true, 8, false)},
                      LayoutCase{"BigWholeFloatMultiIblank", layout(Endian::big, 0, true, 4, true)},
                      LayoutCase{"LittleRecordsFloat", layout(Endian::little, 4, false, 4, false)},
                      LayoutCase{"BigRecordsFloatIblank", layout(Endian::big, 4, false, 4, true)},
                      LayoutCase{"BigRecordsDoubleMultiIblank", layout(Endian::big, 4, true, 8, true)},
                      LayoutCase{"LittleRecordsFloatMulti", layout(Endian::little, 4, true, 4, false)},
                      LayoutCase{"LittleRecords64DoubleMulti", layout(Endian::little, 8, true, 8, false)},
                      LayoutCase{"BigRecords64FloatIblank", layout(Endian::big, 8, false, 4, true)},
                      LayoutCase{"Ascii", layout(Endian::big, 0, false, 8, false, true)},
                      LayoutCase{"AsciiMultiIblank", layout(Endian::big, 0, true, 8, true, true)}),
    [](const ::testing::TestParamInfo<LayoutCase>& param) { return param.param.name; });

// ---- variants of the layouts ------------------------------------------------------------

TEST(Plot3dRead, RecordsSplitPerArrayReadTheSame) {
    // Some writers give x, y and z a record each; the payload is the same stream.
    const Plot3dLayout l = layout(Endian::little, 4, false, 8, false);
    Fixture f(l);
    header(f, l, one_block);
    for (int axis = 0; axis < 3; ++axis) {
        f.begin();
        for (int p = 0; p < one_block[0].n(); ++p) f.real(coord(0, one_block[0], p, axis));
        f.end();
    }
    const std::string path = save("split.xyz", f.out);
    const std::string stem = std::filesystem::path(path).stem().string();
    expect_fixture(read_plot3d(path, "", {}), one_block, stem, false, false, 0);
}

TEST(Plot3dRead, AsciiWithFortranExponentsAndCommas) {
    const std::string text =
        "2, 2, 2\n"
        " 0.0D+00 1.0D+00 0.0d0 1.0E+00 0.0 1 0 +1\n"
        " 0 0 2.5D-01 2.5D-01 0 0 0.25 0.25\n"
        " 0 0 0 0 -1.5 -1.5 -1.5 -1.5\n";
    const auto grids = read_plot3d(save("fortran.xyz", Bytes(text.begin(), text.end())), "", {});
    ASSERT_EQ(grids.size(), 1u);
    EXPECT_EQ(grids[0].positions[1], glm::dvec3(1.0, 0.0, 0.0));
    EXPECT_EQ(grids[0].positions[2], glm::dvec3(0.0, 0.25, 0.0));
    EXPECT_EQ(grids[0].positions[7], glm::dvec3(1.0, 0.25, -1.5));
    EXPECT_EQ(grids[0].topology.n_cells(), 1u);
}

TEST(Plot3dRead, GridNamesFollowTheFileStem) {
    const Plot3dLayout l = layout(Endian::big, 0, true, 4, false);
    const std::string wing = save("wing.p3d.xyz", grid_file(l, two_blocks));
    ASSERT_TRUE(wing.ends_with("_wing.p3d.xyz"));
    const std::string stem = wing.substr(wing.rfind('/') + 1, wing.size() - wing.rfind('/') - 1 - 4);
    const auto grids = read_plot3d(wing, "", {});
    ASSERT_EQ(grids.size(), 2u);
    EXPECT_EQ(grids[0].name, stem + "/1");
    EXPECT_EQ(grids[1].name, stem + "/2");
    // A multi-grid file with one block is named like a single grid.
    const std::string tail = save("tail.xyz", grid_file(l, one_block));
    const auto one = read_plot3d(tail, "", {});
    ASSERT_EQ(one.size(), 1u);
    EXPECT_EQ(one[0].name, tail.substr(tail.rfind('/') + 1, tail.size() - tail.rfind('/') - 1 - 4));
}

TEST(Plot3dRead, FunctionNamesFromOptionsAndNumberedAcrossFiles) {
    const Plot3dLayout l = layout(Endian::little, 0, false, 4, false);
    const std::string xyz = save("g.xyz", grid_file(l, one_block));
    const std::string f1 = save("a.f", function_file(l, one_block, 2));
    const std::string f2 = save("b.f", function_file(l, one_block, 1));
    const std::string both[] = {f1, f2};
    const auto grids = read_plot3d(xyz, "", both);
    ASSERT_EQ(grids.size(), 1u);
    const auto& vp = grids[0].vertex_properties;
    EXPECT_EQ(vp.get<double>("f0")[5], function_value(0, 0, 5));
    EXPECT_EQ(vp.get<double>("f1")[5], function_value(0, 1, 5));
    EXPECT_EQ(vp.get<double>("f2")[5], function_value(0, 0, 5));  // b.f's first variable

    Plot3dOptions named;
    named.function_names = {"temperature", "entropy", "vorticity"};
    const auto with_names = read_plot3d(xyz, "", both, named);
    EXPECT_EQ(with_names[0].vertex_properties.get<double>("entropy")[7], function_value(0, 1, 7));
    EXPECT_EQ(with_names[0].vertex_properties.get<double>("vorticity")[7], function_value(0, 0, 7));
    EXPECT_FALSE(with_names[0].vertex_properties.contains("f0"));

    named.function_names = {"temperature"};
    const Error e = expect_error([&] { read_plot3d(xyz, "", both, named); });
    EXPECT_EQ(e.file(), f1);
    EXPECT_TRUE(contains(e.message(), "function names")) << e.what();
}

// ---- IBLANK ------------------------------------------------------------------------------

Grid read_blanked(const Dims& d, const std::vector<int>& blanked) {
    const Plot3dLayout l = layout(Endian::big, 4, false, 4, true);
    Fixture f(l);
    header(f, l, {d});
    f.begin();
    for (int axis = 0; axis < 3; ++axis)
        for (int p = 0; p < d.n(); ++p) f.real(coord(0, d, p, axis));
    for (int p = 0; p < d.n(); ++p)
        f.i32(std::find(blanked.begin(), blanked.end(), p) != blanked.end() ? 0 : 1);
    f.end();
    auto grids = read_plot3d(save("blank.xyz", f.out), "", {});
    return std::move(grids.at(0));
}

TEST(Plot3dIblank, BlankedPointsDropTheirHexahedra) {
    const Dims d{4, 3, 3};  // 3 x 2 x 2 = 12 hexahedra
    EXPECT_EQ(read_blanked(d, {}).topology.n_cells(), 12u);
    EXPECT_EQ(read_blanked(d, {0}).topology.n_cells(), 11u);                   // a corner: 1 hex
    EXPECT_EQ(read_blanked(d, {1 + 4 * (1 + 3 * 1)}).topology.n_cells(), 4u);  // (1,1,1): 8 hexes
    EXPECT_EQ(read_blanked(d, {0, 3}).topology.n_cells(), 10u);                // two corners
    const Grid g = read_blanked(d, {0});
    EXPECT_EQ(g.vertex_properties.get<std::int32_t>("iblank")[0], 0);
    EXPECT_EQ(g.n_vertices(), 36u);
}

// ---- Q files and derived fields ----------------------------------------------------------

TEST(Plot3dQ, DerivedFieldsAndTheirUndefinedPoints) {
    const Dims d{2, 2, 2};
    const Plot3dLayout l = layout(Endian::little, 0, false, 8, false);
    Fixture f(l);
    header(f, l, {d});
    for (int axis = 0; axis < 3; ++axis)
        for (int p = 0; p < 8; ++p) f.real(coord(0, d, p, axis));
    Fixture q(l);
    header(q, l, {d});
    for (double v : q_header) q.real(v);
    // point 0: ordinary; 1: zero density; 2: negative density; 3: negative pressure;
    // 4: zero pressure (no speed of sound); 5..7: at rest.
    const double rho[8] = {2, 0, -1, 1, 1, 1, 1, 1};
    const double mx[8] = {2, 1, 1, 2, 1, 0, 0, 0}, my[8] = {4, 0, 0, 0, 0, 0, 0, 0},
                 mz[8] = {4, 0, 0, 0, 0, 0, 0, 0};
    const double e[8] = {19, 1, 1, 1, 0.5, 2.5, 2.5, 2.5};
    for (double v : rho) q.real(v);
    for (double v : mx) q.real(v);
    for (double v : my) q.real(v);
    for (double v : mz) q.real(v);
    for (double v : e) q.real(v);
    const std::string xyz = save("d.xyz", f.out), qp = save("d.q", q.out);
    const auto grids = read_plot3d(xyz, qp, {});
    const auto& vp = grids.at(0).vertex_properties;
    const auto& v = vp.get<glm::dvec3>("velocity");
    const auto& speed = vp.get<double>("velocity_magnitude");
    const auto& p = vp.get<double>("pressure");
    const auto& mach = vp.get<double>("mach");
    // Point 0: v = (1, 2, 2), |v| = 3, p = 0.4 (19 - 0.5 * 36 / 2) = 4, c^2 = 1.4 * 4 / 2.
    EXPECT_EQ(v[0], glm::dvec3(1, 2, 2));
    EXPECT_DOUBLE_EQ(speed[0], 3.0);
    EXPECT_DOUBLE_EQ(p[0], 4.0);
    EXPECT_DOUBLE_EQ(mach[0], 3.0 / std::sqrt(2.8));
    // Zero density: every derived value is undefined.
    EXPECT_TRUE(std::isnan(v[1].x) && std::isnan(speed[1]) && std::isnan(p[1]) && std::isnan(mach[1]));
    // Negative density: computed as it comes; the speed of sound is not real.
    EXPECT_EQ(v[2], glm::dvec3(-1, 0, 0));
    EXPECT_DOUBLE_EQ(p[2], 0.4 * (1 + 0.5));
    EXPECT_TRUE(std::isnan(mach[2]));
    // Negative pressure: kept; Mach undefined.
    EXPECT_DOUBLE_EQ(p[3], 0.4 * (1 - 2));
    EXPECT_TRUE(std::isnan(mach[3]));
    // Zero pressure: Mach undefined (not infinite).
    EXPECT_DOUBLE_EQ(p[4], 0.0);
    EXPECT_TRUE(std::isnan(mach[4]));
    // At rest: Mach 0.
    EXPECT_DOUBLE_EQ(p[5], 1.0);
    EXPECT_EQ(mach[5], 0.0);
    EXPECT_EQ(vp.get<double>("density")[2], -1.0);

    Plot3dOptions options;
    options.gamma = 1.3;
    const auto g13 = read_plot3d(xyz, qp, {}, options);
    EXPECT_DOUBLE_EQ(g13[0].vertex_properties.get<double>("pressure")[0], 0.3 * 10.0);
    EXPECT_DOUBLE_EQ(g13[0].vertex_properties.get<double>("mach")[0], 3.0 / std::sqrt(1.3 * 3.0 / 2.0));
}

// ---- the bundled data ----------------------------------------------------------------------

TEST(Plot3dBundled, BluntFin) {
    const Plot3dData data = read_plot3d_data(bluntfin_xyz, bluntfin_q, {});
    ASSERT_EQ(data.grids.size(), 1u);
    Grid g = data.grids[0];
    EXPECT_EQ(g.name, "bluntfinxyz");
    EXPECT_EQ(g.dims, (std::array<Index, 3>{40, 32, 32}));
    EXPECT_EQ(g.n_vertices(), 40960u);
    EXPECT_EQ(g.topology.n_cells(), 37479u);
    EXPECT_EQ(g.topology.n_faces(), 115816u);
    const auto rho = value_range(g.vertex_properties.get<double>("density"));
    ASSERT_TRUE(rho);
    EXPECT_NEAR(rho->min, 0.1926, 1e-4);
    EXPECT_NEAR(rho->max, 4.9775, 1e-4);
    EXPECT_NEAR(g.attributes.at("mach"), 2.95, 1e-6);
    EXPECT_EQ(g.attributes.at("alpha"), 0.0);
    EXPECT_NEAR(g.attributes.at("reynolds"), 2.1e6, 1e-6);
    EXPECT_NEAR(g.attributes.at("time"), 1.3911, 1e-6);
    EXPECT_TRUE(g.vertex_properties.contains("pressure"));
    EXPECT_TRUE(g.vertex_properties.contains("mach"));

    g.topology.build_vertex_neighbours();
    int interior = 0, with_26 = 0;
    for (Index k = 1; k + 1 < 32; ++k)
        for (Index j = 1; j + 1 < 32; ++j)
            for (Index i = 1; i + 1 < 40; ++i) {
                ++interior;
                with_26 += g.topology.vertex_neighbours(VertexHandle(g.vertex_at(i, j, k))).size() == 26;
            }
    EXPECT_EQ(interior, 38 * 30 * 30);
    EXPECT_EQ(with_26, 34200);

    ASSERT_EQ(data.files.size(), 2u);
    EXPECT_EQ(data.files[0].layout, layout(Endian::big, 0, false, 4, false));
    EXPECT_EQ(data.files[0].trailing, 0u);
    EXPECT_EQ(data.files[1].layout, layout(Endian::big, 0, false, 4, false));
    EXPECT_EQ(data.files[1].trailing, 484u);  // padding, tolerated and reported
    EXPECT_TRUE(contains(data.files[1].note, "484 trailing zero bytes")) << data.files[1].note;
}

TEST(Plot3dBundled, BluntFinWithEveryAspectForced) {
    Plot3dOptions o;
    o.endian = Endian::big;
    o.fortran_records = false;
    o.multi_grid = false;
    o.real_bytes = 4;
    o.iblank = false;
    o.ascii = false;
    EXPECT_EQ(read_plot3d(bluntfin_xyz, bluntfin_q, {}, o).at(0).n_vertices(), 40960u);
    o.endian = Endian::little;  // wrong: dims read as absurd numbers
    const Error e = expect_error([&] { read_plot3d(bluntfin_xyz, bluntfin_q, {}, o); });
    EXPECT_EQ(e.file(), bluntfin_xyz);
    EXPECT_EQ(e.where(), Error::Where::byte);
    EXPECT_EQ(e.position(), 0u);
    EXPECT_TRUE(contains(e.message(), "bad PLOT3D header")) << e.what();
}

TEST(Plot3dBundled, MultiGridOverlap) {
    const Plot3dData data = read_plot3d_data(multi_xyz, multi_q, {});
    ASSERT_EQ(data.grids.size(), 2u);
    EXPECT_EQ(data.files[0].layout, layout(Endian::little, 4, true, 8, false));
    const Grid& a = data.grids[0];
    const Grid& b = data.grids[1];
    EXPECT_EQ(a.name, "multi-bin/1");
    EXPECT_EQ(b.name, "multi-bin/2");
    for (const Grid* g : {&a, &b}) {
        EXPECT_EQ(g->dims, (std::array<Index, 3>{8, 12, 12}));
        EXPECT_EQ(g->n_vertices(), 8u * 12 * 12);
        EXPECT_EQ(g->topology.n_cells(), 7u * 11 * 11);
        EXPECT_TRUE(g->vertex_properties.contains("density"));
        EXPECT_NEAR(g->attributes.at("mach"), 2.95, 1e-6);
    }
    const Bounds ba = a.bounds(), bb = b.bounds();
    EXPECT_TRUE(ba.overlaps(bb));
    EXPECT_NEAR(std::max(ba.min.x, bb.min.x), -1.0, 0.01);
    EXPECT_NEAR(std::min(ba.max.x, bb.max.x), 0.44, 0.01);
}

// ---- bad input ----------------------------------------------------------------------------

Bytes bluntfin_bytes() { return load(bluntfin_xyz); }

void put_be32(Bytes& b, std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b[at + std::size_t(i)] = std::uint8_t(v >> (24 - 8 * i));
}
void put_le32(Bytes& b, std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) b[at + std::size_t(i)] = std::uint8_t(v >> (8 * i));
}

TEST(Plot3dErrors, MissingAndEmptyFiles) {
    const std::string missing = temp_path("does-not-exist.xyz");
    const Error e1 = expect_error([&] { read_plot3d(missing, "", {}); });
    EXPECT_EQ(e1.file(), missing);
    EXPECT_TRUE(contains(e1.message(), "cannot open")) << e1.what();

    const std::string empty = save("empty.xyz", {});
    const Error e2 = expect_error([&] { read_plot3d(empty, "", {}); });
    EXPECT_EQ(e2.file(), empty);
    EXPECT_EQ(e2.where(), Error::Where::byte);
    EXPECT_EQ(e2.position(), 0u);
    EXPECT_TRUE(contains(e2.message(), "empty")) << e2.what();

    const std::string empty_q = save("empty.q", {});
    const Error e3 = expect_error([&] { read_plot3d(bluntfin_xyz, empty_q, {}); });
    EXPECT_EQ(e3.file(), empty_q);
}

TEST(Plot3dErrors, TruncatedWholeFiles) {
    const Bytes full = bluntfin_bytes();
    for (std::size_t cut : {std::size_t(2), std::size_t(6), std::size_t(12), std::size_t(1000),
                            std::size_t(12 + 40960 * 4), full.size() - 1}) {
        SCOPED_TRACE("cut at " + std::to_string(cut));
        const std::string path = save("cut.xyz", Bytes(full.begin(), full.begin() + std::ptrdiff_t(cut)));
        const Error e = expect_error([&] { read_plot3d(path, "", {}); });
        EXPECT_EQ(e.file(), path);
        EXPECT_EQ(e.where(), Error::Where::byte);
        EXPECT_EQ(e.position(), cut);
        EXPECT_TRUE(contains(e.message(), "file ends early")) << e.what();
        if (cut >= 12) {
            EXPECT_TRUE(contains(e.message(), "40 x 32 x 32")) << e.what();
        }
    }
    // The Q file one byte short of its data (no padding left).
    const Bytes q = load(bluntfin_q);
    const std::size_t q_data = 12 + 16 + 5 * 40960 * 4;
    const std::string path = save("cut.q", Bytes(q.begin(), q.begin() + std::ptrdiff_t(q_data - 1)));
    const Error e = expect_error([&] { read_plot3d(bluntfin_xyz, path, {}); });
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.position(), q_data - 1);
    EXPECT_TRUE(contains(e.message(), "file ends early")) << e.what();
    // ... with 100 bytes of zero padding it reads; with non-zero bytes there it does not.
    Bytes padded_bytes(q.begin(), q.begin() + std::ptrdiff_t(q_data + 100));
    const std::string padded = save("padded.q", padded_bytes);
    EXPECT_EQ(read_plot3d_data(bluntfin_xyz, padded, {}).files[1].trailing, 100u);
    padded_bytes.back() = 1;
    const std::string dirty = save("dirty.q", padded_bytes);
    const Error e2 = expect_error([&] { read_plot3d(bluntfin_xyz, dirty, {}); });
    EXPECT_EQ(e2.file(), dirty);
    EXPECT_EQ(e2.position(), q_data);
    EXPECT_TRUE(contains(e2.message(), "100 more follow")) << e2.what();
}

TEST(Plot3dErrors, TruncatedRecordFiles) {
    const Bytes full = load(multi_xyz);
    // Records: [4 | 2 | 4] [24 | dims | 24] at 12, block 1 at 44, block 2 at 44 + 8 + 27648.
    const std::size_t block2 = 44 + 8 + 27648;
    ASSERT_EQ(full.size(), block2 + 8 + 27648);
    struct Cut {
        std::size_t at, position;
    };
    for (Cut c : {Cut{30000, block2}, Cut{full.size() - 2, block2}, Cut{full.size() - 4, block2},
                  Cut{1000, 44}, Cut{40, 12}}) {
        SCOPED_TRACE("cut at " + std::to_string(c.at));
        const std::string path = save("cut.xyz", Bytes(full.begin(), full.begin() + std::ptrdiff_t(c.at)));
        const Error e = expect_error([&] { read_plot3d(path, "", {}); });
        EXPECT_EQ(e.file(), path);
        EXPECT_EQ(e.where(), Error::Where::byte);
        EXPECT_EQ(e.position(), c.position);
        EXPECT_TRUE(contains(e.message(), "Fortran record")) << e.what();
    }
    // Cut after a whole record: the markers chain, the data is missing.
    const std::string path = save("cut44.xyz", Bytes(full.begin(), full.begin() + 44));
    const Error e = expect_error([&] { read_plot3d(path, "", {}); });
    EXPECT_EQ(e.file(), path);
    EXPECT_TRUE(contains(e.message(), "file ends early")) << e.what();
}

TEST(Plot3dErrors, RecordMarkersThatDisagree) {
    Bytes b = load(multi_xyz);
    put_le32(b, 44 + 4 + 27648, 27640);  // block 1's trailing marker
    const std::string path = save("bad-marker.xyz", b);
    const Error e = expect_error([&] { read_plot3d(path, "", {}); });
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.position(), 44u);
    EXPECT_TRUE(contains(e.message(), "markers disagree")) << e.what();
    EXPECT_TRUE(contains(e.message(), "27640")) << e.what();

    Bytes neg = load(multi_xyz);
    put_le32(neg, 12, 0xffffffe8u);  // -24 for the dims record
    const std::string path2 = save("negative-marker.xyz", neg);
    Plot3dOptions records;
    records.fortran_records = true;
    const Error e2 = expect_error([&] { read_plot3d(path2, "", {}, records); });
    EXPECT_EQ(e2.file(), path2);
    EXPECT_EQ(e2.position(), 12u);
}

TEST(Plot3dErrors, DimensionsThatDisagreeWithTheSize) {
    Bytes b = bluntfin_bytes();
    put_be32(b, 8, 31);  // nk 32 -> 31: a whole k-plane too much data
    const std::string path = save("nk31.xyz", b);
    const Error e = expect_error([&] { read_plot3d(path, "", {}); });
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.position(), 12u + 40 * 32 * 31 * 12);
    EXPECT_TRUE(contains(e.message(), "disagree")) << e.what();

    put_be32(b, 8, 33);  // too little data
    const std::string path2 = save("nk33.xyz", b);
    const Error e2 = expect_error([&] { read_plot3d(path2, "", {}); });
    EXPECT_EQ(e2.position(), b.size());
    EXPECT_TRUE(contains(e2.message(), "40 x 32 x 33")) << e2.what();
}

TEST(Plot3dErrors, ZeroNegativeAndAbsurdDimensions) {
    struct Case {
        std::uint32_t ni;
        const char* says;
    };
    for (Case c :
         {Case{0, "0 x 32 x 32: each must be positive"},
          Case{std::uint32_t(-40), "-40 x 32 x 32: each must be positive"}, Case{0x7fffffff, "more than"}}) {
        Bytes b = bluntfin_bytes();
        put_be32(b, 0, c.ni);
        const std::string path = save("dims.xyz", b);
        const Error e = expect_error([&] { read_plot3d(path, "", {}); });
        EXPECT_EQ(e.file(), path);
        EXPECT_EQ(e.where(), Error::Where::byte);
        EXPECT_EQ(e.position(), 0u);
        EXPECT_TRUE(contains(e.message(), c.says)) << e.what();
    }
    // A flat block (nk = 1) is not a volume.
    const Plot3dLayout l = layout(Endian::big, 0, false, 4, false);
    const std::string flat = save("flat.xyz", grid_file(l, {{4, 3, 1}}));
    const Error e = expect_error([&] { read_plot3d(flat, "", {}); });
    EXPECT_EQ(e.file(), flat);
    EXPECT_TRUE(contains(e.message(), "at least 2 points")) << e.what();
}

TEST(Plot3dErrors, NonFiniteCoordinates) {
    const Plot3dLayout l = layout(Endian::big, 0, true, 4, false);
    for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
        Bytes b = grid_file(l, two_blocks);
        // Block 2's y array, point 7: after the count, 2 dims, block 1, block 2's x.
        const std::size_t at = 4 + 24 + 60 * 12 + 12 * 4 + 7 * 4;
        const auto v = std::bit_cast<std::uint32_t>(static_cast<float>(bad));
        put_be32(b, at, v);
        const std::string path = save("nan.xyz", b);
        const Error e = expect_error([&] { read_plot3d(path, "", {}); });
        EXPECT_EQ(e.file(), path);
        EXPECT_EQ(e.position(), at);
        EXPECT_TRUE(contains(e.message(), "block 2 point 7")) << e.what();
        EXPECT_TRUE(
            contains(e.message(), std::isnan(bad) ? "y coordinate is NaN" : "y coordinate is infinite"))
            << e.what();
    }
    // ASCII: the line of the value.
    const std::string text = "2 2 2\n0 1 0 1 0 1 0 1\n0 0 1 1 0 0 1 1\n0 0 0 0 1 nan 1 1\n";
    const std::string path = save("nan.txt", Bytes(text.begin(), text.end()));
    const Error e = expect_error([&] { read_plot3d(path, "", {}); });
    EXPECT_EQ(e.where(), Error::Where::line);
    EXPECT_EQ(e.position(), 4u);
    EXPECT_TRUE(contains(e.message(), "block 1 point 5")) << e.what();
}

TEST(Plot3dErrors, AsciiBadTokenNamesTheLine) {
    const std::string text = "2 2 2\n0 1 0 1 0 1 0 1\n0 0 1 1 0 0 1.5x 1\n0 0 0 0 1 1 1 1\n";
    const std::string path = save("bad.txt", Bytes(text.begin(), text.end()));
    const Error e = expect_error([&] { read_plot3d(path, "", {}); });
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.where(), Error::Where::line);
    EXPECT_EQ(e.position(), 3u);
    EXPECT_TRUE(contains(e.message(), "'1.5x'")) << e.what();

    const std::string short_text = "2 2 2\n0 1 0 1 0 1 0 1\n0 0 1 1\n";
    const std::string path2 = save("short.txt", Bytes(short_text.begin(), short_text.end()));
    const Error e2 = expect_error([&] { read_plot3d(path2, "", {}); });
    EXPECT_EQ(e2.where(), Error::Where::line);
    EXPECT_TRUE(contains(e2.message(), "file ends early")) << e2.what();
}

TEST(Plot3dErrors, QDimensionsDifferFromTheGrid) {
    const Plot3dLayout l = layout(Endian::big, 0, true, 4, false);
    const std::string xyz = save("g.xyz", grid_file(l, two_blocks));
    const std::string q = save("q.q", q_file(l, {{3, 4, 5}, {2, 3, 3}}));
    const Error e = expect_error([&] { read_plot3d(xyz, q, {}); });
    EXPECT_EQ(e.file(), q);
    EXPECT_EQ(e.position(), 4u + 12);
    EXPECT_TRUE(contains(e.message(), "block 2 is 2 x 3 x 3 points, but the grid's is 2 x 3 x 2"))
        << e.what();

    const std::string q1 = save("q1.q", q_file(l, {{3, 4, 5}}));
    const Error e1 = expect_error([&] { read_plot3d(xyz, q1, {}); });
    EXPECT_EQ(e1.file(), q1);
    EXPECT_TRUE(contains(e1.message(), "1 blocks, the grid file")) << e1.what();

    const std::string f = save("f.f", function_file(l, {{3, 4, 5}, {2, 2, 2}}, 1));
    const std::string fs[] = {f};
    const Error ef = expect_error([&] { read_plot3d(xyz, "", fs); });
    EXPECT_EQ(ef.file(), f);
    EXPECT_EQ(ef.position(), 4u + 16);
}

TEST(Plot3dErrors, TwoDimensionalFilesAreRejected) {
    Fixture f(layout(Endian::big, 0, false, 4, false));
    f.i32(3);
    f.i32(4);
    for (int axis = 0; axis < 2; ++axis)
        for (int p = 0; p < 12; ++p) f.real(1.0 + p + axis);
    const std::string path = save("flat2d.xyz", f.out);
    const Error e = expect_error([&] { read_plot3d(path, "", {}); });
    EXPECT_EQ(e.file(), path);
    EXPECT_TRUE(contains(e.message(), "2D PLOT3D is not supported")) << e.what();
}

TEST(Plot3dErrors, AmbiguousLayoutsNameTheOptions) {
    // As a single 2 x 2 x 2 grid, or as two grids (2 x 2 x 1 and 1 x 1 x 1) with IBLANK:
    // 27 values either way.
    const std::string text = "2 2 2\n1 1 1 1 5 6 7 8\n0 0 1 1 0 0 1 1\n0 0 0 0 1 1 1 1\n";
    const std::string path = save("ambiguous.txt", Bytes(text.begin(), text.end()));
    const Error e = expect_error([&] { read_plot3d(path, "", {}); });
    EXPECT_EQ(e.file(), path);
    EXPECT_TRUE(contains(e.message(), "several PLOT3D layouts")) << e.what();
    EXPECT_TRUE(contains(e.message(), "Plot3dOptions::multi_grid")) << e.what();
    EXPECT_TRUE(contains(e.message(), "Plot3dOptions::iblank")) << e.what();
    Plot3dOptions single;
    single.multi_grid = false;
    const auto grids = read_plot3d(path, "", {}, single);
    ASSERT_EQ(grids.size(), 1u);
    EXPECT_EQ(grids[0].positions[5], glm::dvec3(6, 0, 1));
}

TEST(Plot3dErrors, BadOptions) {
    Plot3dOptions o;
    o.real_bytes = 2;
    const Error e = expect_error([&] { read_plot3d(bluntfin_xyz, "", {}, o); });
    EXPECT_EQ(e.file(), bluntfin_xyz);
    EXPECT_TRUE(contains(e.message(), "real_bytes")) << e.what();
}

TEST(Plot3dErrors, CorruptedFilesRaiseOnlyPolyvolErrors) {
    // Cut and scribbled-on fixtures: each read either succeeds or raises polyvol::Error
    // naming the file it read (anything else, or a crash, fails).
    std::mt19937 rng(12345);
    int errors = 0, reads = 0;
    for (const Plot3dLayout& l :
         {layout(Endian::big, 0, false, 4, false), layout(Endian::little, 4, true, 8, true),
          layout(Endian::big, 8, true, 4, false), layout(Endian::big, 0, true, 8, true, true)}) {
        const Bytes xyz = grid_file(l, two_blocks), q = q_file(l, two_blocks);
        for (int round = 0; round < 100; ++round) {
            Bytes bx = xyz, bq = q;
            Bytes& b = round % 2 ? bq : bx;
            const int kind = round % 3;
            if (kind == 0) {
                b.resize(std::uniform_int_distribution<std::size_t>(0, b.size() - 1)(rng));
            } else {
                // Headers and markers are where a reader goes wrong: favour the first bytes.
                const std::size_t span = kind == 1 ? std::min<std::size_t>(b.size(), 48) : b.size();
                for (int n = 0; n < 3; ++n)
                    b[std::uniform_int_distribution<std::size_t>(0, span - 1)(rng)] =
                        std::uint8_t(std::uniform_int_distribution<int>(0, 255)(rng));
            }
            const std::string px = save("fuzz.xyz", bx), pq = save("fuzz.q", bq);
            ++reads;
            try {
                read_plot3d(px, pq, {});
            } catch (const Error& e) {
                ++errors;
                EXPECT_TRUE(e.file() == px || e.file() == pq) << e.what();
            }
        }
    }
    EXPECT_GT(errors, reads / 4);  // most damage is noticed
}

// ---- the writer's own checks ---------------------------------------------------------------

TEST(Plot3dWrite, RefusesWhatPlot3dCannotHold) {
    const Plot3dLayout single = layout(Endian::big, 0, false, 4, false);
    const Plot3dLayout multi = layout(Endian::big, 0, true, 4, false);
    const auto two = read_plot3d(save("two.xyz", grid_file(multi, two_blocks)), "", {});
    const std::string out = temp_path("out.xyz"), out_q = temp_path("out.q");
    std::filesystem::remove(out);
    const Error e1 = expect_error([&] { write_plot3d(out, "", two, single); });
    EXPECT_EQ(e1.file(), out);
    EXPECT_TRUE(contains(e1.message(), "multi-grid")) << e1.what();
    EXPECT_FALSE(std::filesystem::exists(out));

    const Error e2 = expect_error([&] { write_plot3d(out, out_q, two, multi); });
    EXPECT_EQ(e2.file(), out_q);
    EXPECT_TRUE(contains(e2.message(), "'density'")) << e2.what();

    Grid tet("tet", {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, [] {
        CellArrays c;
        c.add(CellType::tetrahedron, {0, 1, 2, 3});
        return c;
    }());
    const Error e3 = expect_error([&] { write_plot3d(out, "", std::span<const Grid>(&tet, 1), single); });
    EXPECT_TRUE(contains(e3.message(), "not a curvilinear block")) << e3.what();

    const std::string fields[] = {"nope"};
    const Error e4 = expect_error([&] { write_plot3d_function(temp_path("out.f"), two, fields, multi); });
    EXPECT_TRUE(contains(e4.message(), "'nope'")) << e4.what();
}

TEST(Plot3dWrite, BluntFinRoundTripsInOtherLayouts) {
    const auto grids = read_plot3d(bluntfin_xyz, bluntfin_q, {});
    for (const Plot3dLayout& l :
         {layout(Endian::little, 4, true, 8, true), layout(Endian::big, 8, false, 4, false),
          layout(Endian::little, 0, false, 4, false)}) {
        SCOPED_TRACE(describe(l));
        const std::string xyz = temp_path("bf.xyz"), q = temp_path("bf.q");
        write_plot3d(xyz, q, grids, l);
        const Plot3dData back = read_plot3d_data(xyz, q, {});
        EXPECT_EQ(back.files[0].layout, l);
        ASSERT_EQ(back.grids.size(), 1u);
        EXPECT_EQ(back.grids[0].positions, grids[0].positions);
        EXPECT_EQ(back.grids[0].vertex_properties.get<double>("density"),
                  grids[0].vertex_properties.get<double>("density"));
        EXPECT_EQ(back.grids[0].vertex_properties.get<glm::dvec3>("momentum"),
                  grids[0].vertex_properties.get<glm::dvec3>("momentum"));
        EXPECT_EQ(back.grids[0].attributes, grids[0].attributes);
        EXPECT_EQ(back.grids[0].topology.n_cells(), 37479u);
    }
}

}  // namespace
