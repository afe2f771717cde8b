// SPDX-License-Identifier: MIT
// Overlapping grids in one pass: the combination rules on cases with known answers, the
// multi-grid PLOT3D sample, and cell data (averaged to vertices or constant per cell).
#include <algorithm>
#include <cmath>

#include <glm/common.hpp>
#include <gtest/gtest.h>

#include "polyvol/convert/scene_io.hpp"
#include "polyvol/convert/tetrahedralize.hpp"
#include "polyvol/render.hpp"
#include "render_reference.hpp"

using namespace polyvol;

namespace {

double wavy(const glm::dvec3& p) { return 0.5 + 0.4 * std::sin(3 * p.x + 1) * std::cos(2 * p.y - p.z); }

Grid jittered_block() { return split_to_tetrahedra(test::make_block({5, 4, 4}, {0, 0, 0}, {1, 1, 1}, 0.3, wavy)); }

const TransferFunction tf("density", {{0.1, {0.1, 0.2, 0.9}}, {0.5, {0.2, 0.9, 0.3}}, {0.9, {0.9, 0.2, 0.1}}},
                          {{0.1, 0.3}, {0.4, 2.5}, {0.6, 0.0}, {0.9, 1.5}});

RenderOptions exact() {
    RenderOptions o;
    o.termination_opacity = 1.0;
    return o;
}

}  // namespace

TEST(RenderOverlap, TwoCopiesOfOneGrid) {
    // The same grid twice: "average" and "priority" show it once; "sum" doubles the medium,
    // which is one grid with twice the extinction and the same colours.
    Scene one, two;
    one.add(jittered_block());
    two.add(jittered_block());
    two.add(jittered_block());
    Renderer r1(one, {}), r2(two, {});
    const Camera cam = orbit_camera(one.grids()[0].bounds(), 30, 25, 1.1, 40, 40);
    Image single, doubled_single;
    r1.render(cam, tf, exact(), single);
    std::vector<OpacityPoint> op2;
    for (auto p : tf.opacity_points()) op2.push_back({p.value, 2 * p.extinction});
    r1.render(cam, TransferFunction("density", tf.color_points(), op2), exact(), doubled_single);
    for (OverlapRule rule : {OverlapRule::average, OverlapRule::priority, OverlapRule::sum}) {
        RenderOptions o = exact();
        o.overlap = rule;
        Image im;
        r2.render(cam, tf, o, im);
        EXPECT_LT(rms_difference(im, rule == OverlapRule::sum ? doubled_single : single), 1e-5) << int(rule);
    }
}

TEST(RenderOverlap, PriorityPicksTheGridAndChecksItsList) {
    Scene s;
    s.add(test::make_block({3, 3, 3}, {0, 0, 0}, {1, 1, 1}, 0.0, [](const glm::dvec3&) { return 0.2; }));
    s.add(test::make_block({3, 3, 3}, {0, 0, 0}, {1, 1, 1}, 0.0, [](const glm::dvec3&) { return 0.8; }));
    Renderer r(s, {});
    const TransferFunction grey("density", {{0.0, {0, 0, 0}}, {1.0, {1, 1, 1}}}, {{0.0, 1.0}});
    Camera cam;
    cam.eye = {0.5, 0.5, 5};
    cam.centre = {0.5, 0.5, 0};
    cam.width = cam.height = 8;
    cam.ortho_height = 0.5;  // every pixel inside
    RenderOptions o = exact();
    o.overlap = OverlapRule::priority;
    Image im;
    r.render(cam, grey, o, im);  // default: the earlier grid wins
    const double a = 1 - std::exp(-1.0);
    EXPECT_NEAR(im.pixel(4, 4)[0], 0.2 * a, 1e-6);
    o.priority = {1, 5};
    r.render(cam, grey, o, im);
    EXPECT_NEAR(im.pixel(4, 4)[0], 0.8 * a, 1e-6);
    o.overlap = OverlapRule::average;
    r.render(cam, grey, o, im);
    EXPECT_NEAR(im.pixel(4, 4)[0], 0.5 * a, 1e-6);
    o.priority = {1};
    EXPECT_THROW(r.render(cam, grey, o, im), Error);
}

TEST(RenderOverlap, MultiGridPlot3dSample) {
    const std::string dir = POLYVOL_DATA_DIR;
    const std::string spec = dir + "/multi-bin.xyz+" + dir + "/multi-bin.q";
    // Bundled data: failing to load it is a failure, not a skip.
    const Scene scene = load_scene(std::span<const std::string>(&spec, 1));
    ASSERT_EQ(scene.size(), 2u);
    Renderer r(scene, {});
    Bounds b = scene.grids()[0].bounds();
    for (const Grid& g : scene.grids()) b.min = glm::min(b.min, g.bounds().min), b.max = glm::max(b.max, g.bounds().max);
    const auto range0 = value_range(scene.grids()[0].vertex_properties.get<double>("density"));
    ASSERT_TRUE(range0);
    const TransferFunction t("density", {{range0->min, {0, 0, 1}}, {range0->max, {1, 0, 0}}},
                             {{range0->min, 0.5}, {range0->max, 2.0}});
    Image im;
    const FrameStats st = r.render(orbit_camera(b, 30, 20, 1, 64, 64), t, {}, im);
    EXPECT_GT(st.fragments, 1000u);
    EXPECT_GT(st.faces_drawn, 0u);
    // Two grids, one pass: the faces of both are counted.
    EXPECT_EQ(st.faces, scene.grids()[0].topology.n_faces() + scene.grids()[1].topology.n_faces());
}

TEST(RenderCellData, AveragedToVerticesOrConstantPerCell) {
    // Two hexahedra side by side along x, cell values 0.2 and 0.8, seen along -z: averaged
    // to vertices the middle column of vertices is 0.5; constant per cell each half is its
    // own colour.
    Grid g = test::make_block({3, 2, 2}, {0, 0, 0}, {2, 1, 1}, 0.0, [](const glm::dvec3&) { return 0.0; });
    g.vertex_properties.remove("density");
    g.cell_properties.add("density", std::vector<double>{0.2, 0.8});
    Scene s;
    s.add(std::move(g));
    const TransferFunction grey("density", {{0.0, {0, 0, 0}}, {1.0, {1, 1, 1}}}, {{0.0, 1.0}});
    Camera cam;
    cam.eye = {1, 0.5, 5};
    cam.centre = {1, 0.5, 0};
    cam.width = 40;
    cam.height = 20;
    cam.ortho_height = 1.0;
    const double a = 1 - std::exp(-1.0);
    {
        Renderer r(s, {});
        EXPECT_EQ(r.field_association(0), "cell, averaged to vertices");
        Image im;
        r.render(cam, grey, exact(), im);
        // At x = 0 the vertices average one cell (0.2); at x = 1 both (0.5).
        EXPECT_NEAR(im.pixel(0, 10)[0], (0.2 + 0.3 * (0.5 / 20)) * a, 1e-5);
        EXPECT_NEAR(im.pixel(19, 10)[0], (0.2 + 0.3 * (19.5 / 20)) * a, 1e-5);
    }
    {
        RenderSetup setup;
        setup.cell_data = CellData::constant_per_cell;
        Renderer r(s, setup);
        EXPECT_EQ(r.field_association(0), "cell, constant per cell");
        Image im;
        r.render(cam, grey, exact(), im);
        EXPECT_NEAR(im.pixel(5, 10)[0], 0.2 * a, 1e-6);
        EXPECT_NEAR(im.pixel(35, 10)[0], 0.8 * a, 1e-6);
    }
}

TEST(RenderSetup, MissingFieldIsAnErrorThatListsTheFields) {
    Scene s;
    s.add(test::make_block({2, 2, 2}, {0, 0, 0}, {1, 1, 1}, 0.0, [](const glm::dvec3&) { return 0.0; }));
    RenderSetup setup;
    setup.field = "pressure";
    try {
        Renderer r(s, setup);
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("density"), std::string::npos) << e.what();
    }
    Renderer r(s, {});
    Image im;
    EXPECT_THROW(r.render(orbit_camera(s.grids()[0].bounds(), 0, 0, 1, 4, 4),
                          TransferFunction("pressure", {{0, {0, 0, 0}}}, {{0, 0}}), {}, im),
                 Error);
    setup.field = "density";
    setup.walls.push_back(std::vector<std::uint8_t>(2, 1));
    EXPECT_THROW(Renderer(s, setup), Error);
    EXPECT_THROW(block_wall_faces(s.grids()[0], "q=1"), Error);
    EXPECT_THROW(block_wall_faces(s.grids()[0], "k=3"), Error);
    const auto top = block_wall_faces(s.grids()[0], "kmax");
    EXPECT_EQ(std::count(top.begin(), top.end(), std::uint8_t{1}), 1);
}

TEST(RenderOverlap, RuleNames) {
    EXPECT_EQ(polyvol::parse_overlap_rule("average"), polyvol::OverlapRule::average);
    EXPECT_EQ(polyvol::parse_overlap_rule("sum"), polyvol::OverlapRule::sum);
    EXPECT_EQ(polyvol::parse_overlap_rule("priority"), polyvol::OverlapRule::priority);
    EXPECT_THROW(polyvol::parse_overlap_rule("max"), polyvol::Error);
}
