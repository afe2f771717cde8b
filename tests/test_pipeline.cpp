// SPDX-License-Identifier: MIT
// The pipeline library without the command line: scenes from specs, levels computed once and
// switched, neighbour lists built once, renders and errors against the libraries called by
// hand, request checks.
#include <algorithm>
#include <cstring>

#include <gtest/gtest.h>

#include "polyvol/pipeline.hpp"
#include "polyvol/pipeline/report.hpp"

namespace pl = polyvol::pipeline;
using namespace polyvol;

namespace {

const std::string data_dir = POLYVOL_DATA_DIR;
const std::string fin = data_dir + "/bluntfinxyz.bin+" + data_dir + "/bluntfinq.bin";

pl::SceneRequest fin_request(bool tetrahedra = false) {
    pl::SceneRequest r;
    r.specs = {fin};
    r.tetrahedra = tetrahedra;
    return r;
}

pl::LevelRequest counted(const std::string& strategy, int n) {
    pl::LevelRequest r;
    r.strategy = strategy;
    r.buckets = n;
    return r;
}

bool same_masks(const pl::Level& a, const pl::Level& b) {
    if (a.masks.size() != b.masks.size()) return false;
    for (std::size_t g = 0; g < a.masks.size(); ++g)
        if (a.masks[g].face_active != b.masks[g].face_active || a.masks[g].vertex_active != b.masks[g].vertex_active)
            return false;
    return true;
}

XrayImage xray_of(pl::Session& s, int size = 64) {
    pl::RenderRequest r;
    r.xray = XrayRamp{0.2, 2.0};
    r.width = r.height = size;
    pl::RenderResult out = s.render(r);
    return std::move(out.xray.front());
}

}  // namespace

TEST(PipelineScene, LoadsTheBluntFinWithItsCounts) {
    const Scene scene = pl::load_grids(fin_request());
    ASSERT_EQ(scene.size(), 1u);
    EXPECT_EQ(scene.grids()[0].topology.n_vertices(), 40960u);
    EXPECT_EQ(scene.grids()[0].topology.n_faces(), 115816u);
    // 5 tetrahedra a hexahedron of its 37,479.
    const Scene tets = pl::load_grids(fin_request(true));
    EXPECT_EQ(tets.grids()[0].topology.n_cells(), 5u * 37479u);
    EXPECT_EQ(tets.grids()[0].kind, GridKind::unstructured);
}

TEST(PipelineScene, NoGridIsAnError) {
    pl::SceneRequest r;
    EXPECT_THROW(pl::load_grids(r), Error);
}

TEST(PipelineScene, WallsNameTheirSpec) {
    const Scene scene = pl::load_grids(fin_request());
    const auto walls = pl::wall_flags(scene, std::vector<std::string>{"k=1"});
    ASSERT_EQ(walls.size(), 1u);
    // The k = 1 face of a 40 x 32 x 32 block: 39 x 31 quads.
    EXPECT_EQ(std::count(walls[0].begin(), walls[0].end(), 1), 39 * 31);
    try {
        pl::wall_flags(scene, std::vector<std::string>{"3:k=1"});
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "--wall '3:k=1': the scene has 1 grid");
    }
}

TEST(PipelineLevel, ChecksNameTheOption) {
    auto message = [](const pl::LevelRequest& r) {
        try {
            r.check("--strategy", false);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    pl::LevelRequest r;
    r.strategy = "features";
    EXPECT_EQ(message(r), "--strategy features needs --buckets N or --target FRACTION");
    r.buckets = 4;
    EXPECT_EQ(message(r), "");
    r.target = 0.5;
    EXPECT_EQ(message(r), "give --buckets or --target, not both");
    pl::LevelRequest l;
    l.strategy = "local";
    l.linear = 0.01;
    EXPECT_EQ(message(l), "--linear relaxes a bucket strategy; the local method is all plane fits");
    pl::LevelRequest t;
    t.strategy = "tf";
    EXPECT_EQ(message(t), "--strategy tf needs --tf FILE");
    // Without a strategy every level option is refused, each alone.
    const std::string alone = "--buckets, --target, --max-error, --tolerance, --linear, --isolated, --boundaries, "
                              "--use and --keep go with --strategy STRATEGY";
    pl::LevelRequest none;
    EXPECT_EQ(message(none), "");
    none.buckets = 4;
    EXPECT_EQ(message(none), alone);
    none = {};
    none.target = 0.5;
    EXPECT_EQ(message(none), alone);
    none = {};
    none.use = {0};
    EXPECT_EQ(message(none), alone);
    none = {};
    none.max_error = 0.05;
    EXPECT_EQ(message(none), alone);
    none = {};
    none.isolated = true;
    EXPECT_EQ(message(none), alone);
    // Isolated removals are of plane fits: with --linear or the local baseline.
    pl::LevelRequest iso;
    iso.strategy = "features";
    iso.buckets = 4;
    iso.isolated = true;
    EXPECT_EQ(message(iso), "--isolated goes with --linear TOL or --strategy local");
    iso.linear = 0.05;
    EXPECT_EQ(message(iso), "");
    EXPECT_EQ(iso.label(), "features+linear+isolated");
    pl::LevelRequest local_iso;
    local_iso.strategy = "local";
    local_iso.isolated = true;
    EXPECT_EQ(message(local_iso), "");
    pl::LevelRequest auto_iso;
    auto_iso.strategy = "auto";
    auto_iso.target = 0.6;
    auto_iso.isolated = true;
    EXPECT_EQ(message(auto_iso), "--isolated relaxes a paper strategy; --strategy auto weighs linear regions itself");
}

TEST(PipelineLevel, EqualsTheRuleCalledByHand) {
    pl::Session s(pl::load_grids(fin_request()), {});
    const pl::Level level = s.decimate(counted("features", 4));
    // The same boundaries through the decimate library alone.
    Scene scene = pl::load_grids(fin_request());
    const Histogram h = make_histogram(scene, "density");
    const std::vector<double> b = feature_boundaries(h, 4);
    EXPECT_EQ(level.boundaries, b);
    const Mask m = decimate(scene.grids()[0], "density", b);
    EXPECT_EQ(level.masks[0].face_active, m.face_active);
    EXPECT_EQ(level.faces_kept(), m.faces_kept);
    EXPECT_EQ(level.faces(), 115816u);
    ASSERT_TRUE(level.n);
    EXPECT_EQ(*level.n, 4);
    // Relaxed with isolated removals: the bucket rule's and the isolated plane fits' united,
    // also when the isolated masks are reused (a second level at the same tolerance).
    scene.grids()[0].topology.build_vertex_neighbours();
    const Grid& g = scene.grids()[0];
    LocalOptions lo;
    lo.tolerance = 0.05;
    lo.range = h.max - h.min;
    lo.isolated = true;
    const Mask fitted = decimate_local(g.topology, g.positions, s.decimation().values(0), lo);
    lo.tolerance = 0.01;
    const Mask fitted_finer = decimate_local(g.topology, g.positions, s.decimation().values(0), lo);
    for (const auto& [n, tolerance] : {std::pair{4, 0.05}, {6, 0.05}, {4, 0.05}, {4, 0.01}, {6, 0.05}}) {
        pl::LevelRequest iso = counted("features", n);
        iso.linear = tolerance;
        iso.isolated = true;
        const Mask by_hand = remove_either(g.topology, decimate(g, "density", feature_boundaries(h, n)),
                                           tolerance == 0.05 ? fitted : fitted_finer);
        EXPECT_EQ(s.decimate(iso).masks[0].face_active, by_hand.face_active) << n << " " << tolerance;
        EXPECT_LT(s.decimate(iso).faces_kept(), s.decimate(counted("features", n)).faces_kept()) << n;
    }
}

TEST(PipelineLevel, LevelsComputedOnceSwitchBackAndForth) {
    pl::Session s(pl::load_grids(fin_request()), {});
    const pl::Level a = s.decimate(counted("features", 4));
    const pl::Level b = s.decimate(counted("uniform-range", 16));
    ASSERT_FALSE(same_masks(a, b));
    EXPECT_TRUE(same_masks(a, s.decimate(counted("features", 4))));  // recomputing gives the same

    s.show(a);
    const XrayImage first = xray_of(s);
    s.show(b);
    const XrayImage other = xray_of(s);
    s.show(a);
    const XrayImage again = xray_of(s);
    EXPECT_EQ(first.value, again.value);
    EXPECT_NE(first.value, other.value);
    s.show_all();
    const XrayImage full = xray_of(s);
    EXPECT_NE(full.value, first.value);
}

TEST(PipelineLevel, NeighbourListsAreBuiltOnce) {
    // The block's bucket rule needs no list (its 26-neighbourhood is implicit); the linear
    // relaxation and the local baseline need the CSR, built the first time only.
    pl::Session s(pl::load_grids(fin_request()), {});
    EXPECT_EQ(s.decimation().neighbour_builds(), 0u);
    s.decimate(counted("features", 4));
    EXPECT_EQ(s.decimation().neighbour_builds(), 0u);
    pl::LevelRequest linear = counted("features", 4);
    linear.linear = 0.005;
    s.decimate(linear);
    EXPECT_EQ(s.decimation().neighbour_builds(), 1u);
    pl::LevelRequest local;
    local.strategy = "local";
    local.tolerance = 0.02;
    s.decimate(local);
    s.decimate(counted("uniform-histogram", 8));
    EXPECT_EQ(s.decimation().neighbour_builds(), 1u);

    // A tetrahedral grid needs its list for the rule itself: built with the preparation.
    pl::Session t(pl::load_grids(fin_request(true)), {});
    EXPECT_EQ(t.decimation().neighbour_builds(), 1u);
    t.decimate(counted("features", 4));
    t.decimate(linear);
    EXPECT_EQ(t.decimation().neighbour_builds(), 1u);
}

TEST(PipelineLevel, TargetSearchReachesNearTheTarget) {
    pl::Session s(pl::load_grids(fin_request()), {});
    pl::LevelRequest r;
    r.strategy = "uniform-range";
    r.target = 0.6;
    r.check("--strategy", false);
    const pl::Level level = s.decimate(r);
    ASSERT_TRUE(level.target && level.n);
    EXPECT_EQ(level.target->n, *level.n);
    EXPECT_DOUBLE_EQ(level.target->reached, level.decimation());
    // The search's N gives that decimation when asked for directly.
    EXPECT_TRUE(same_masks(level, s.decimate(counted("uniform-range", *level.n))));
}

TEST(PipelineLevel, ImportanceRegionsKeepTheirVertices) {
    pl::Session s(pl::load_grids(fin_request()), {});
    pl::LevelRequest r = counted("uniform-range", 2);
    const pl::Level plain = s.decimate(r);
    const Bounds box = s.scene().grid_bounds();
    r.keep = {ImportanceRegion::box(box.min, box.max)};  // everything
    const pl::Level kept = s.decimate(r);
    EXPECT_GT(plain.decimation(), 0.5);
    EXPECT_EQ(kept.faces_kept(), kept.faces());
    r.keep = {ImportanceRegion::box(box.min, box.max, "nope")};
    EXPECT_THROW(s.decimate(r), Error);
}

TEST(PipelineRender, EqualsTheRendererWithAHandMadeCamera) {
    const TransferFunction tf = read_transfer_function(data_dir + "/bluntfin_density_tf.json");
    pl::Session s(pl::load_grids(fin_request()), {});
    pl::RenderRequest r;
    r.tf = &tf;
    r.width = 80;
    r.height = 60;
    r.camera.azimuth = 40.0;
    r.camera.elevation = 25.0;
    r.camera.zoom = 1.5;
    std::vector<float> got;
    const pl::RenderResult result = s.render(r, [&](int frame, const Image& image) {
        EXPECT_EQ(frame, 0);
        got = image.rgba;
    });
    ASSERT_EQ(result.frames.size(), 1u);

    const Scene scene = pl::load_grids(fin_request());
    Renderer renderer(scene, RenderSetup{});
    const Camera cam = orbit_camera(scene.grid_bounds(), 40.0, 25.0, 1.5, 80, 60);
    Image want;
    const FrameStats st = renderer.render(cam, tf, RenderOptions{}, want);
    EXPECT_EQ(got, want.rgba);
    EXPECT_EQ(result.frames[0].fragments, st.fragments);
    EXPECT_EQ(result.frames[0].faces_drawn, st.faces_drawn);
}

TEST(PipelineRender, TurntableFramesAndSharedNormalisation) {
    pl::Session s(pl::load_grids(fin_request()), {});
    pl::RenderRequest r;
    r.xray = XrayRamp{0.2, 2.0};
    r.width = r.height = 32;
    r.frames = 4;
    r.orbit = 180.0;
    const pl::RenderResult out = s.render(r);
    ASSERT_EQ(out.xray.size(), 4u);
    EXPECT_DOUBLE_EQ(out.xray_normalisation, xray_normalisation(out.xray));
    // Frame 2 of 4 over 180 degrees is the orbit at azimuth 30 + 90.
    const Scene scene = pl::load_grids(fin_request());
    Renderer renderer(scene, RenderSetup{});
    XrayImage want;
    renderer.render_xray(orbit_camera(scene.grid_bounds(), 120.0, 20.0, 1.0, 32, 32), XrayRamp{0.2, 2.0},
                         RenderOptions{}, want);
    EXPECT_EQ(out.xray[2].value, want.value);
}

TEST(PipelineRender, EyeWithoutCentreAndCentreWithoutEye) {
    const Bounds b{{0, 0, 0}, {2, 2, 2}};
    pl::CameraRequest r;
    r.centre = glm::dvec3(1, 1, 1);
    EXPECT_THROW(pl::make_camera(b, r, 10, 10), Error);
    r.eye = glm::dvec3(1, 1, 10);
    const Camera c = pl::make_camera(b, r, 10, 10);
    EXPECT_EQ(c.eye, glm::dvec3(1, 1, 10));
    EXPECT_EQ(c.centre, glm::dvec3(1, 1, 1));
    EXPECT_EQ(c.up, glm::dvec3(0, 1, 0));
    EXPECT_DOUBLE_EQ(c.ortho_height, std::sqrt(12.0));  // the diagonal at zoom 1
}

TEST(PipelineMetric, ErrorEqualsTheMetricCalledByHand) {
    pl::Session s(pl::load_grids(fin_request()), {});
    const pl::Level level = s.decimate(counted("features", 4));
    pl::MetricRequest m;
    m.views = 2;
    m.size = 40;
    const XrayError e = s.error(level, m);
    const double reference_seconds = s.metric().reference_seconds();
    ASSERT_EQ(e.views.size(), 4u);  // two views, the Q file's free stream gives two ramps
    EXPECT_EQ(s.metric_ramps().names, (std::vector<std::string>{"below", "above"}));

    Scene scene = pl::load_grids(fin_request());
    Renderer renderer(scene, RenderSetup{});
    XrayErrorOptions o;
    o.ramps = s.metric_ramps().ramps;
    o.ramp_names = s.metric_ramps().names;
    o.views = 2;
    o.size = 40;
    XrayErrorMetric metric(renderer, scene.grid_bounds(), o);
    renderer.set_face_active(0, level.masks[0].face_active);
    const XrayError want = metric.measure(renderer);
    EXPECT_EQ(e.error, want.error);
    EXPECT_EQ(e.max_view_error, want.max_view_error);

    // A second level against the same request reuses the reference images.
    const XrayError other = s.error(s.decimate(counted("uniform-range", 16)), m);
    EXPECT_EQ(s.metric().reference_seconds(), reference_seconds);
    EXPECT_NE(other.error, e.error);

    // Another request (one more view, then another size) renders its own reference.
    pl::MetricRequest three = m;
    three.views = 3;
    EXPECT_EQ(s.error(level, three).views.size(), 6u);
    EXPECT_EQ(s.metric().directions().size(), 3u);
    pl::MetricRequest larger = three;
    larger.size = 48;
    s.error(level, larger);
    EXPECT_EQ(s.metric().reference().front().width, 48);
}

TEST(PipelineSweep, PlansEveryEntry) {
    pl::SweepRequest r;
    r.strategies = {"features", "uniform-range+linear", "local:0.01", "curvature:3"};
    r.buckets = {2, 4};
    r.tolerances = {0.5};
    const auto levels = pl::plan_sweep(r);
    ASSERT_EQ(levels.size(), 2u + 2u + 1u + 1u);
    EXPECT_EQ(levels[0].parameter, "N=2");
    EXPECT_EQ(levels[2].parameter, "N=2 linear=0.005");
    EXPECT_EQ(levels[2].request.label(), "uniform-range+linear");
    EXPECT_EQ(levels[4].parameter, "tol=0.01");
    EXPECT_EQ(*levels[4].request.tolerance, 0.01);
    EXPECT_EQ(levels[5].parameter, "N=3");
    // auto with maximum errors: the ladder, or one.
    r.strategies = {"auto-error", "auto-error:0.1"};
    const auto errors = pl::plan_sweep(r);
    ASSERT_EQ(errors.size(), r.max_errors.size() + 1);
    for (std::size_t i = 0; i < errors.size(); ++i) {
        EXPECT_EQ(errors[i].request.strategy, "auto");
        EXPECT_EQ(errors[i].request.max_error, i < r.max_errors.size() ? r.max_errors[i] : 0.1);
        EXPECT_FALSE(errors[i].request.target);
    }
    EXPECT_EQ(errors[2].parameter, "max-error=0.05");
    r.strategies = {"auto-error+linear"};
    EXPECT_THROW(pl::plan_sweep(r), Error);
    // Isolated removals: a bucket strategy's at the linear tolerance, the local baseline's at its own.
    r.strategies = {"features+isolated", "local+isolated"};
    r.linear_tolerance = 0.05;
    const auto isolated = pl::plan_sweep(r);
    ASSERT_EQ(isolated.size(), 2u + 1u);
    EXPECT_EQ(isolated[0].parameter, "N=2 linear=0.05 isolated");
    EXPECT_EQ(isolated[0].request.label(), "features+linear+isolated");
    EXPECT_EQ(isolated[2].parameter, "tol=0.5 isolated");
    EXPECT_EQ(isolated[2].request.label(), "local+isolated");
    EXPECT_FALSE(isolated[2].request.linear);
    for (const auto& l : isolated) EXPECT_NO_THROW(l.request.check("--strategies", true));
    for (const char* bad : {"auto+isolated", "auto-error+isolated", "local+linear"}) {
        r.strategies = {bad};
        EXPECT_THROW(pl::plan_sweep(r), Error) << bad;
    }
    r.strategies = {"nope"};
    EXPECT_THROW(pl::plan_sweep(r), Error);
}

TEST(PipelineReport, DecimateReportCountsAddUp) {
    pl::Session s(pl::load_grids(fin_request()), {});
    const pl::LevelRequest r = counted("features", 4);
    const pl::Level level = s.decimate(r);
    const nlohmann::json j = pl::decimate_report(s, r, level);
    EXPECT_EQ(j["grids"][0]["faces"], 115816);
    EXPECT_EQ(j["grids"][0]["faces_kept"], level.faces_kept());
    EXPECT_EQ(j["buckets"], 4);
    EXPECT_EQ(j["boundaries"].size(), 4u);
    EXPECT_DOUBLE_EQ(j["decimation"].get<double>(), 1.0 - double(level.faces_kept()) / 115816.0);
}
