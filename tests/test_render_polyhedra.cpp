// SPDX-License-Identifier: MIT
// Polyhedral cells through decimation and rendering, on an OpenFOAM case (tests/data/
// foam_poly_block, written by bench/make_foam_case.py: a 4x4x4 block of unit hexahedra whose
// internal faces at x = 2 are cut into two triangles, so the 32 cells beside that plane are
// polyhedra of 7 faces and the other 32 stay hexahedra). The fast renderer draws it as the
// reference ray marcher draws its tetrahedralisation (split_to_tetrahedra: a vertex inside
// each polyhedron), to the single-grid tolerance of test_render_reference.cpp (RMS < 1e-5);
// a linear vertex field makes both interpolations the same function. The decimation mask is
// checked vertex by vertex and face by face against the rule computed here from the cells.
#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "polyvol/convert/scene_io.hpp"
#include "polyvol/convert/tetrahedralize.hpp"
#include "polyvol/decimate.hpp"
#include "polyvol/mesh/cell_volume.hpp"
#include "polyvol/render.hpp"
#include "render_reference.hpp"

using namespace polyvol;
using namespace polyvol::test;

namespace {

const std::string poly_case = std::string(POLYVOL_TEST_DATA_DIR) + "/foam_poly_block";

/// The case as one grid with vertex field "density" = f(position).
Scene poly_scene(double (*f)(const glm::dvec3&)) {
    const std::string spec = poly_case;
    Scene loaded = load_scene(std::span<const std::string>(&spec, 1));
    Grid g = std::move(loaded.grids()[0]);
    std::vector<double> d(g.positions.size());
    for (std::size_t v = 0; v < d.size(); ++v) d[v] = f(g.positions[v]);
    g.vertex_properties.add("density", std::move(d));
    Scene s;
    s.add(std::move(g));
    return s;
}

double linear_field(const glm::dvec3& p) { return 0.1 + 0.08 * p.x + 0.06 * p.y + 0.05 * p.z; }
/// 0.2 for x < 1.5, 0.8 beyond: with one boundary at 0.5, the vertices at x = 0, 1 are in
/// bucket 0 and those at x = 2, 3, 4 in bucket 1.
double step_field(const glm::dvec3& p) { return p.x < 1.5 ? 0.2 : 0.8; }

TransferFunction test_tf() {
    return TransferFunction("density", {{0.1, {0.1, 0.2, 0.9}}, {0.4, {0.2, 0.9, 0.4}}, {0.7, {1.0, 0.8, 0.1}}},
                            {{0.1, 0.0}, {0.3, 0.4}, {0.45, 0.1}, {0.7, 0.9}});
}

RenderOptions exact_options() {
    RenderOptions o;
    o.termination_opacity = 1.0;  // the reference never stops early
    return o;
}

TEST(RenderPolyhedra, TheCaseHasPolyhedraAndItsTetrahedralisationTheSameVolume) {
    const Scene s = poly_scene(linear_field);
    const Grid& g = s.grids()[0];
    const auto counts = g.topology.cell_type_counts();
    EXPECT_EQ(counts[int(CellType::polyhedron)], 32u);
    EXPECT_EQ(counts[int(CellType::hexahedron)], 32u);
    const Grid tets = split_to_tetrahedra(g, HexSplit::six);
    EXPECT_EQ(tets.positions.size(), 125u + 32u);  // a vertex inside each polyhedron
    // Each polyhedron: 5 quads (2 triangles each) and 2 triangles, coned: 12 tetrahedra; each
    // hexahedron 5 or 6 by the smallest-vertex rule.
    const auto tet_counts = tets.topology.cell_type_counts();
    EXPECT_EQ(tet_counts[int(CellType::tetrahedron)], tets.topology.n_cells());
    std::size_t from_hexes = 0;
    for (Index c = 0; c < g.topology.n_cells(); ++c)
        if (g.topology.cell_type(CellHandle(c)) == CellType::hexahedron) {
            const auto v = g.topology.cell_vertices(CellHandle(c));
            from_hexes += tetrahedra_by_smallest_vertex([&] {
                              CellArrays one;
                              one.add(CellType::hexahedron, v);
                              return one;
                          }())
                              .size();
        }
    EXPECT_EQ(std::size_t(tets.topology.n_cells()), 32 * 12 + from_hexes);
    const CellVolumeCheck pv = check_cell_volumes(g);
    const CellVolumeCheck tv = check_cell_volumes(tets);
    EXPECT_EQ(pv.positive, 64u);
    EXPECT_EQ(tv.positive, std::size_t(tets.topology.n_cells()));
    EXPECT_EQ(tv.flat + tv.inverted, 0u);
    EXPECT_NEAR(pv.total, 64.0, 1e-12);
    EXPECT_NEAR(tv.total, 64.0, 1e-12);
    // The centre vertex carries the mean of its polyhedron's vertex values (linear: exact).
    const auto& d = tets.vertex_properties.get<double>("density");
    for (std::size_t v = 125; v < tets.positions.size(); ++v)
        EXPECT_NEAR(d[v], linear_field(tets.positions[v]), 1e-15);
    // Conforming: the tetrahedra's boundary is the block's (6 sides of 16 quads, 2 triangles each).
    EXPECT_EQ(tets.topology.n_boundary_faces(), 6 * 16 * 2);
}

TEST(RenderPolyhedra, RendersLikeItsTetrahedralisation) {
    const Scene s = poly_scene(linear_field);
    const Grid tets = split_to_tetrahedra(s.grids()[0], HexSplit::six);
    Scene ts;
    ts.add(Grid(tets));
    Renderer poly(s, {});
    Renderer tet(ts, {});
    ReferenceScene ref;
    ref.grids.push_back({&ts.grids()[0], ts.grids()[0].vertex_properties.get<double>("density"), 0});
    const auto tf = test_tf();
    for (auto [az, el] : {std::pair{30.0, 20.0}, std::pair{-65.0, 50.0}, std::pair{150.0, -35.0}}) {
        const Camera cam = orbit_camera(s.grids()[0].bounds(), az, el, 1.1, 48, 48, Projection::orthographic);
        Image fast, fast_tets;
        const FrameStats st = poly.render(cam, tf, exact_options(), fast);
        EXPECT_GT(st.fragments, 0u);
        tet.render(cam, tf, exact_options(), fast_tets);
        const Image slow = reference_render(ref, cam, tf);
        const double rms = rms_difference(fast, slow);
        const double rms_tets = rms_difference(fast, fast_tets);
        std::printf("[ rms      ] polyhedra vs reference az %g: %.2e; vs fast tetrahedra %.2e\n", az, rms, rms_tets);
        EXPECT_LT(rms, 1e-5) << "az " << az;
        EXPECT_LT(rms_tets, 1e-5) << "az " << az;

        const XrayRamp ramp{0.15, 0.6};
        XrayImage xf, xs;
        poly.render_xray(cam, ramp, exact_options(), xf);
        xs = reference_xray(ref, cam, ramp);
        const XrayImage both[2] = {xf, xs};
        const double norm = xray_normalisation(both);
        EXPECT_GT(norm, 0.05);
        EXPECT_LT(rms_difference(xf, xs, norm), 1e-5) << "x-ray az " << az;
    }
}

TEST(RenderPolyhedra, DecimatesByTheRuleFaceByFace) {
    Scene s = poly_scene(step_field);
    prepare_neighbours(s);
    const Grid& g = s.grids()[0];
    const std::vector<double> boundaries{0.5};
    const Mask m = decimate(g, "density", boundaries);
    // The rule from the cells: a vertex stays when it is on a boundary face or shares a cell
    // (a polyhedron's vertices are all its faces') with a vertex of another bucket.
    const auto& d = g.vertex_properties.get<double>("density");
    const Topology& t = g.topology;
    std::vector<std::uint8_t> keep(g.positions.size(), 0);
    for (Index f = 0; f < t.n_faces(); ++f)
        if (t.is_boundary(FaceHandle(f)))
            for (Index v : t.face_vertices(FaceHandle(f))) keep[v] = 1;
    for (Index c = 0; c < t.n_cells(); ++c) {
        const auto cv = t.cell_vertices(CellHandle(c));
        std::set<bool> buckets;
        for (Index v : cv) buckets.insert(d[v] >= 0.5);
        if (buckets.size() > 1)
            for (Index v : cv) keep[v] = 1;
    }
    std::size_t gone = 0;
    for (Index v = 0; v < g.positions.size(); ++v) {
        EXPECT_EQ(m.vertex_active[v], keep[v]) << "vertex " << v << " at " << g.positions[v].x << ", "
                                               << g.positions[v].y << ", " << g.positions[v].z;
        gone += !keep[v];
    }
    // The inside vertices at x = 3 (y, z in 1..3): corners of polyhedra (i = 2) and hexahedra (i = 3).
    EXPECT_EQ(gone, 9u);
    std::size_t faces_gone = 0;
    for (Index f = 0; f < t.n_faces(); ++f) {
        bool all = true;
        for (Index v : t.face_vertices(FaceHandle(f))) all = all && keep[v];
        EXPECT_EQ(m.face_active[f], all ? 1 : 0) << "face " << f;
        faces_gone += !all;
    }
    EXPECT_EQ(m.faces_kept, std::size_t(t.n_faces()) - faces_gone);
    EXPECT_GT(faces_gone, 0u);

    // The decimated polyhedral grid still renders (fewer faces drawn, some image).
    Renderer r(s, {});
    r.set_face_active(0, m.face_active);
    Image img;
    const Camera cam = orbit_camera(g.bounds(), 30, 20, 1.1, 32, 32, Projection::orthographic);
    const FrameStats st = r.render(cam, TransferFunction("density", {{0.0, {1, 1, 1}}, {1.0, {1, 0, 0}}},
                                                         {{0.0, 0.5}, {1.0, 0.5}}),
                                   {}, img);
    EXPECT_GT(st.fragments, 0u);
}

}  // namespace
