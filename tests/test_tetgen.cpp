// SPDX-License-Identifier: MIT
// TetGen through the polyvol-tetgen helper: switch strings, the wire format, Delaunay and
// surface meshes with exact answers, and every failure as a polyvol::Error.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include <glm/geometric.hpp>

#include "error_of.hpp"
#include "polyvol/convert/surface_io.hpp"
#include "polyvol/convert/tetgen.hpp"

using namespace polyvol;
namespace wire = polyvol::tetgen_wire;

namespace {

TetgenOptions with_helper(TetgenOptions o = {}) {
    o.helper = POLYVOL_TETGEN_HELPER;
    return o;
}

double tet_volume(const Grid& g, Index c) {
    const auto v = g.topology.cell_vertices(CellHandle(c));
    const auto& p = g.positions;
    return glm::dot(glm::cross(p[v[1]] - p[v[0]], p[v[2]] - p[v[0]]), p[v[3]] - p[v[0]]) / 6.0;
}

double total_volume(const Grid& g, double* min_volume = nullptr) {
    double sum = 0.0, low = 1e300;
    for (Index c = 0; c < g.topology.n_cells(); ++c) {
        const double v = tet_volume(g, c);
        sum += v;
        low = std::min(low, v);
    }
    if (min_volume) *min_volume = low;
    return sum;
}

std::vector<glm::dvec3> cube_corners() {
    return {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
}

/// The unit cube's surface, 12 triangles counter-clockwise seen from outside.
Surface cube_surface() {
    Surface s;
    s.positions = cube_corners();
    const Index quads[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};
    for (const auto& q : quads) {
        s.triangles.push_back({q[0], q[1], q[2]});
        s.triangles.push_back({q[0], q[2], q[3]});
    }
    return s;
}

/// A script standing in for the helper, to reach the failure paths TetGen rarely takes.
std::string fake_helper(const std::string& name, const std::string& body) {
    const auto path = std::filesystem::temp_directory_path() / ("polyvol-fake-" + name + "-" + std::to_string(::getpid()));
    std::ofstream(path) << "#!/bin/sh\n" << body << "\n";
    std::filesystem::permissions(path, std::filesystem::perms::owner_all);
    return path.string();
}


}  // namespace

// ---- the switch string ----

TEST(TetgenSwitches, DefaultsAreZeroBasedAndQuiet) {
    EXPECT_EQ(tetgen_switches({}, false), "zQ");
    EXPECT_EQ(tetgen_switches({}, true), "pzQ");
}

TEST(TetgenSwitches, QualityVolumeAndAngle) {
    TetgenOptions o;
    o.max_radius_edge = 1.5;
    EXPECT_EQ(tetgen_switches(o, true), "pzQq1.5");
    o.max_radius_edge = 1.414;
    o.min_dihedral_degrees = 18;
    o.max_volume = 0.01;
    o.quiet = false;
    EXPECT_EQ(tetgen_switches(o, true), "pzq1.414/18a0.01");
    TetgenOptions v;
    v.max_volume = 1e-5;  // TetGen reads no exponents: fixed notation
    EXPECT_EQ(tetgen_switches(v, true), "pzQa0.00001");
    v.max_volume = 2500;
    v.time_limit_seconds = 3;  // not a switch
    v.quiet = false;
    EXPECT_EQ(tetgen_switches(v, true), "pza2500");
    TetgenOptions t;
    t.time_limit_seconds = 3;
    EXPECT_EQ(tetgen_switches(t, false), "zQ");
}

TEST(TetgenSwitches, PointSetsTakeNoQualityOrVolumeBound) {
    // TetGen 1.5 refines only inside a closed surface: with -q or -a a bare point set loses
    // every tetrahedron as exterior, or TetGen aborts. Refused up front (delaunay_tetrahedralize
    // refines in a second run over the convex hull instead).
    TetgenOptions o;
    o.max_radius_edge = 1.5;
    EXPECT_THROW(tetgen_switches(o, false), Error);
    o = {};
    o.max_volume = 0.1;
    EXPECT_THROW(tetgen_switches(o, false), Error);
}

TEST(TetgenSwitches, BadValuesAreErrors) {
    TetgenOptions o;
    o.max_radius_edge = 0.9;
    EXPECT_THROW(tetgen_switches(o, true), Error);
    o = {};
    o.min_dihedral_degrees = 10;  // without a radius-edge bound
    EXPECT_THROW(tetgen_switches(o, true), Error);
    o = {};
    o.max_volume = -1;
    EXPECT_THROW(tetgen_switches(o, true), Error);
    o = {};
    o.max_volume = std::nan("");
    EXPECT_THROW(tetgen_switches(o, true), Error);
    o = {};
    o.time_limit_seconds = -2;
    EXPECT_THROW(tetgen_switches(o, false), Error);
}

// ---- the wire format ----

TEST(TetgenWire, RoundTripsExactly) {
    wire::Message m;
    m.switches = "pzQq1.5";
    m.points = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0.1, 0.2, 1e-300};
    m.n_attributes = 2;
    m.attributes = {1, 2, 3, 4, 5, 6, 7, -8.5};
    m.corners = 3;
    m.cells = {0, 1, 2, 0, 2, 3};
    const auto bytes = wire::encode(m);
    EXPECT_EQ(bytes.size(), 16u + 7 + 8 + 4 + 8 * 12 + 8 * 8 + 4 + 8 + 4 * 6);
    const wire::Message back = wire::decode(bytes);
    EXPECT_EQ(back.switches, m.switches);
    EXPECT_EQ(back.points, m.points);
    EXPECT_EQ(back.attributes, m.attributes);
    EXPECT_EQ(back.cells, m.cells);
    EXPECT_EQ(back.n_cells(), 2u);
}

TEST(TetgenWire, MalformedMessagesNameTheByte) {
    wire::Message m;
    m.points = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    m.corners = 3;
    m.cells = {0, 1, 2};
    auto bytes = wire::encode(m);
    auto truncated = bytes;
    truncated.resize(truncated.size() - 2);
    EXPECT_THROW(wire::decode(truncated), wire::FormatError);
    auto bad_index = bytes;
    bad_index[bad_index.size() - 4] = 7;  // the last index, 2 -> 7 of 3 points
    try {
        wire::decode(bad_index);
        FAIL() << "no error";
    } catch (const wire::FormatError& e) {
        EXPECT_EQ(e.offset(), bytes.size() - 4);
    }
    auto bad_magic = bytes;
    bad_magic[0] = 'X';
    EXPECT_THROW(wire::decode(bad_magic), wire::FormatError);
    bytes.push_back(0);
    EXPECT_THROW(wire::decode(bytes), wire::FormatError);
}

TEST(TetgenWire, HelperExitCodesAreDistinct) {
    const std::string helper = POLYVOL_TETGEN_HELPER;
    const auto run = [&](const std::string& args) {
        const int status = std::system((helper + " " + args + " 2>/dev/null").c_str());
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    };
    EXPECT_EQ(run("/dev/null /dev/null"), wire::exit_code::bad_request);
    EXPECT_EQ(run("/nonexistent/request /dev/null"), wire::exit_code::io);
    EXPECT_EQ(run("a b c"), wire::exit_code::usage);
    EXPECT_NE(wire::exit_code_meaning(103).find("intersects itself"), std::string::npos);
}

TEST(TetgenWire, HelperReadsStdinAndWritesStdout) {
    wire::Message m;
    m.switches = "z";  // not quiet
    for (const auto& p : cube_corners()) m.points.insert(m.points.end(), {p.x, p.y, p.z});
    const auto dir = std::filesystem::temp_directory_path();
    const auto req = dir / ("polyvol-wire-req-" + std::to_string(::getpid()));
    const auto resp = dir / ("polyvol-wire-resp-" + std::to_string(::getpid()));
    const auto bytes = wire::encode(m);
    std::ofstream(req, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    // Without -Q TetGen prints its progress: it must go to stderr, not into the response.
    const std::string cmd = std::string(POLYVOL_TETGEN_HELPER) + " < " + req.string() + " > " + resp.string() + " 2>/dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    std::ifstream in(resp, std::ios::binary);
    const std::vector<std::uint8_t> out((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const wire::Message r = wire::decode(out);
    EXPECT_EQ(r.kind, wire::Kind::response);
    EXPECT_EQ(r.n_points(), 8u);
    EXPECT_GE(r.n_cells(), 5u);
    std::filesystem::remove(req);
    std::filesystem::remove(resp);
}

// ---- step 3 alone ----

TEST(TetgenResponse, TurnsTetrahedraPositiveAndNamesValues) {
    wire::Message r;
    r.kind = wire::Kind::response;
    r.points = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    r.n_attributes = 1;
    r.attributes = {10, 11, 12, 13};
    r.corners = 4;
    r.cells = {0, 2, 1, 3};  // negative in VTK's convention
    const std::vector<std::string> names = {"t"};
    const Grid g = grid_from_tetgen_response(r, "one", names);
    EXPECT_NEAR(tet_volume(g, 0), 1.0 / 6.0, 1e-15);
    EXPECT_EQ(g.vertex_properties.get<double>("t"), (std::vector<double>{10, 11, 12, 13}));
    EXPECT_THROW(grid_from_tetgen_response(r, "one", {}), Error);
}

// ---- Delaunay ----

TEST(TetgenDelaunay, CubeCornersAndCentreCarryTheirValues) {
    auto points = cube_corners();
    points.push_back({0.5, 0.5, 0.5});
    std::vector<double> f, g;
    for (const auto& p : points) f.push_back(p.x + 2 * p.y + 3 * p.z), g.push_back(1.0 / (1.0 + p.x + p.y * 7 + p.z * 13));
    const std::vector<PointScalars> values = {{"f", f}, {"g", g}};
    const Grid mesh = delaunay_tetrahedralize(points, values, with_helper(), "cube");
    EXPECT_EQ(mesh.name, "cube");
    ASSERT_EQ(mesh.n_vertices(), 9u);
    EXPECT_EQ(mesh.positions, points);
    EXPECT_EQ(mesh.vertex_properties.get<double>("f"), f);  // exactly
    EXPECT_EQ(mesh.vertex_properties.get<double>("g"), g);
    double low = 0;
    EXPECT_NEAR(total_volume(mesh, &low), 1.0, 1e-14);
    EXPECT_GT(low, 0.0);
    // Every face of the cube is two triangles on the boundary: 12 boundary faces.
    EXPECT_EQ(mesh.topology.n_boundary_faces(), 12u);
    EXPECT_NEAR(boundary_surface(mesh).area(), 6.0, 1e-14);
    // The centre is inside: it is used by tetrahedra (12 of them, one per boundary triangle).
    EXPECT_EQ(mesh.topology.n_cells(), 12u);
}

TEST(TetgenDelaunay, QualityRefinesInsideTheConvexHull) {
    auto points = cube_corners();
    points.push_back({0.5, 0.5, 0.5});
    std::vector<double> f;
    for (const auto& p : points) f.push_back(p.x + 2 * p.y + 3 * p.z);
    const std::vector<PointScalars> values = {{"f", f}};
    TetgenOptions o = with_helper();
    o.max_radius_edge = 1.5;
    o.max_volume = 0.01;
    const Grid mesh = delaunay_tetrahedralize(points, values, o);
    ASSERT_GT(mesh.n_vertices(), 9u);
    double low = 0, high = 0;
    EXPECT_NEAR(total_volume(mesh, &low), 1.0, 1e-12);
    EXPECT_GT(low, 0.0);
    for (Index c = 0; c < mesh.topology.n_cells(); ++c) high = std::max(high, tet_volume(mesh, c));
    EXPECT_LE(high, 0.01 + 1e-15);
    EXPECT_NEAR(boundary_surface(mesh).area(), 6.0, 1e-12);
    const auto& g = mesh.vertex_properties.get<double>("f");
    for (Index i = 0; i < 9; ++i) {  // the input points first, exactly
        EXPECT_EQ(mesh.positions[i], points[i]);
        EXPECT_EQ(g[i], f[i]);
    }
    for (Index i = 9; i < mesh.n_vertices(); ++i) {  // added points: f is linear, so exact up to rounding
        const auto& p = mesh.positions[i];
        EXPECT_NEAR(g[i], p.x + 2 * p.y + 3 * p.z, 1e-12) << i;
    }
}

TEST(TetgenDelaunay, EitherBoundAloneRefines) {
    // A volume bound without a radius-edge bound still refines (and a radius-edge bound
    // alone: a point near a face makes flat tetrahedra that it must split).
    auto points = cube_corners();
    points.push_back({0.5, 0.5, 0.5});
    TetgenOptions volume = with_helper();
    volume.max_volume = 0.02;
    const Grid by_volume = delaunay_tetrahedralize(points, {}, volume);
    EXPECT_GT(by_volume.n_vertices(), 9u);
    double high = 0;
    for (Index c = 0; c < by_volume.topology.n_cells(); ++c) high = std::max(high, tet_volume(by_volume, c));
    EXPECT_LE(high, 0.02 + 1e-15);
    EXPECT_NEAR(total_volume(by_volume), 1.0, 1e-12);
    points.back() = {0.5, 0.5, 0.02};
    const Grid plain = delaunay_tetrahedralize(points, {}, with_helper());
    EXPECT_EQ(plain.n_vertices(), 9u);
    TetgenOptions shape = with_helper();
    shape.max_radius_edge = 1.5;
    const Grid by_shape = delaunay_tetrahedralize(points, {}, shape);
    EXPECT_GT(by_shape.n_vertices(), 9u);
    EXPECT_NEAR(total_volume(by_shape), 1.0, 1e-12);
}

TEST(TetgenDelaunay, CoplanarPointsAreAnError) {
    std::vector<glm::dvec3> flat, tilted;
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j) {
            flat.push_back({double(i), double(j), 2.0});
            tilted.push_back({double(i), double(j), double(i + j)});  // the plane z = x + y
        }
    // A flat bounding box is caught before TetGen (whose 1.5 fails an assertion on it).
    std::string e = error_of([&] { delaunay_tetrahedralize(flat, {}, with_helper()); });
    EXPECT_NE(e.find("all 25 points are coplanar (z = 2"), std::string::npos) << e;
    // Any other plane reaches TetGen, and its failure comes back as an error.
    e = error_of([&] { delaunay_tetrahedralize(tilted, {}, with_helper()); });
    EXPECT_NE(e.find("TetGen"), std::string::npos) << e;
}

TEST(TetgenDelaunay, RepeatedPointsAreAnErrorNamingThem) {
    auto points = cube_corners();
    points.push_back({1, 1, 0});  // = point 2
    const std::string e = error_of([&] { delaunay_tetrahedralize(points, {}, with_helper()); });
    EXPECT_NE(e.find("points 2 and 8 are equal"), std::string::npos) << e;
}

TEST(TetgenDelaunay, WrongValueCountAndTooFewPoints) {
    auto points = cube_corners();
    const std::vector<double> three = {1, 2, 3};
    const std::vector<PointScalars> values = {{"v", three}};
    EXPECT_THROW(delaunay_tetrahedralize(points, values, with_helper()), Error);
    points.resize(3);
    EXPECT_THROW(delaunay_tetrahedralize(points, {}, with_helper()), Error);
}

TEST(TetgenDelaunay, TimeLimitStopsTheHelper) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<glm::dvec3> points(200000);
    for (auto& p : points) p = {u(rng), u(rng), u(rng)};
    TetgenOptions o = with_helper();
    o.time_limit_seconds = 0.05;  // the helper needs about 3 s for these
    const auto start = std::chrono::steady_clock::now();
    const std::string e = error_of([&] { delaunay_tetrahedralize(points, {}, o); });
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_NE(e.find("time limit of 0.05 s"), std::string::npos) << e;
    EXPECT_LT(seconds, 5.0);
}

// ---- closed surfaces ----

TEST(TetgenSurface, QualityCubeFillsTheCube) {
    TetgenOptions o = with_helper();
    o.max_radius_edge = 1.5;
    o.max_volume = 0.01;
    const Grid mesh = tetrahedralize_surface(cube_surface(), o, "cube");
    EXPECT_GE(mesh.topology.n_cells(), 100u);  // volume bound 0.01 in a unit cube
    double low = 0;
    EXPECT_NEAR(total_volume(mesh, &low), 1.0, 1e-12);
    EXPECT_GT(low, 0.0);
    double high = 0;
    for (Index c = 0; c < mesh.topology.n_cells(); ++c) high = std::max(high, tet_volume(mesh, c));
    EXPECT_LE(high, 0.01 + 1e-15);
    const Surface boundary = boundary_surface(mesh);
    EXPECT_NEAR(boundary.area(), 6.0, 1e-12);
    // Outward: the divergence theorem gives the volume back from the boundary triangles.
    double v = 0;
    for (const auto& t : boundary.triangles)
        v += glm::dot(boundary.positions[t[0]], glm::cross(boundary.positions[t[1]], boundary.positions[t[2]])) / 6.0;
    EXPECT_NEAR(v, 1.0, 1e-12);
    // Every input corner is still a vertex, at the same place.
    for (Index i = 0; i < 8; ++i) EXPECT_EQ(mesh.positions[i], cube_corners()[i]);
}

TEST(TetgenSurface, WithoutQualityTheCubeIsFiveOrSixTetrahedra) {
    const Grid mesh = tetrahedralize_surface(cube_surface(), with_helper());
    EXPECT_EQ(mesh.n_vertices(), 8u);
    EXPECT_GE(mesh.topology.n_cells(), 5u);
    EXPECT_LE(mesh.topology.n_cells(), 6u);
    EXPECT_NEAR(total_volume(mesh), 1.0, 1e-14);
}

TEST(TetgenSurface, SelfIntersectingSurfaceIsAnError) {
    Surface a = cube_surface(), b = cube_surface();
    for (auto& p : b.positions) p += glm::dvec3(0.5, 0.25, 0.125);
    for (auto t : b.triangles) {
        for (auto& v : t) v += 8;
        a.triangles.push_back(t);
    }
    a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
    const std::string e = error_of([&] { tetrahedralize_surface(a, with_helper()); });
    // TetGen 1.5.0 (Debian) crashes here rather than throwing its "self-intersection" code 3.
    EXPECT_TRUE(e.find("TetGen failed") != std::string::npos || e.find("TetGen crashed") != std::string::npos) << e;
}

// ---- the helper, missing or misbehaving ----

TEST(TetgenHelper, MissingHelperIsAClearError) {
    ::setenv("POLYVOL_TETGEN", "/nonexistent", 1);
    const std::string e = error_of([&] { delaunay_tetrahedralize(cube_corners(), {}, {}); });
    ::unsetenv("POLYVOL_TETGEN");
    EXPECT_NE(e.find("POLYVOL_TETGEN names no executable file: /nonexistent"), std::string::npos) << e;
    TetgenOptions o;
    o.helper = "/nonexistent/polyvol-tetgen";
    EXPECT_NE(error_of([&] { delaunay_tetrahedralize(cube_corners(), {}, o); }).find("not an executable"),
              std::string::npos);
}

TEST(TetgenHelper, EnvironmentNamesTheHelper) {
    ::setenv("POLYVOL_TETGEN", POLYVOL_TETGEN_HELPER, 1);
    EXPECT_EQ(find_tetgen_helper({}), POLYVOL_TETGEN_HELPER);
    const Grid mesh = delaunay_tetrahedralize(cube_corners(), {}, {});
    ::unsetenv("POLYVOL_TETGEN");
    EXPECT_NEAR(total_volume(mesh), 1.0, 1e-14);
}

TEST(TetgenHelper, CrashesAndBadResponsesAreErrors) {
    TetgenOptions o;
    o.helper = fake_helper("segv", "echo about to crash >&2; kill -SEGV $$");
    std::string e = error_of([&] { delaunay_tetrahedralize(cube_corners(), {}, o); });
    EXPECT_NE(e.find("killed by signal 11"), std::string::npos) << e;
    EXPECT_NE(e.find("about to crash"), std::string::npos) << e;
    std::filesystem::remove(o.helper);

    o.helper = fake_helper("silent", "exit 0");
    e = error_of([&] { delaunay_tetrahedralize(cube_corners(), {}, o); });
    EXPECT_NE(e.find("wrote no response"), std::string::npos) << e;
    std::filesystem::remove(o.helper);

    o.helper = fake_helper("garbage", "echo garbage > \"$2\"");
    e = error_of([&] { delaunay_tetrahedralize(cube_corners(), {}, o); });
    EXPECT_NE(e.find("malformed response"), std::string::npos) << e;
    std::filesystem::remove(o.helper);

    o.helper = fake_helper("exit110", "exit 110");
    e = error_of([&] { delaunay_tetrahedralize(cube_corners(), {}, o); });
    EXPECT_NE(e.find("TetGen stopped with error 10: input error"), std::string::npos) << e;
    std::filesystem::remove(o.helper);

    o.helper = fake_helper("hang", "exec sleep 30");
    o.time_limit_seconds = 0.2;
    e = error_of([&] { delaunay_tetrahedralize(cube_corners(), {}, o); });
    EXPECT_NE(e.find("time limit of 0.2 s"), std::string::npos) << e;
    std::filesystem::remove(o.helper);
}
