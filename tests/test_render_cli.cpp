// SPDX-License-Identifier: MIT
// `polyvol render` end to end: the JSON it promises, images written, x-ray sets, decimation,
// turntables, and clear failures.
#include <algorithm>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

using polyvol::testing::bluntfin_spec;
using polyvol::testing::data;
using polyvol::testing::run_cli;
namespace fs = std::filesystem;

namespace {
std::string tmp(const std::string& name) {
    return (std::filesystem::temp_directory_path() / ("polyvol_render_cli_" + name)).string();
}
}  // namespace

TEST(CliRender, BluntFinColourJson) {
    const std::string out = tmp("fin.png");
    const auto r = run_cli("render " + bluntfin_spec() + " --tf " + data("bluntfin_density_tf.json") +
                           " --size 120x100 --view 30,20 --wall k=1 --json --out " + out);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["width"], 120);
    EXPECT_EQ(j["height"], 100);
    EXPECT_EQ(j["frames"], 1);
    EXPECT_EQ(j["faces"], 115816);
    for (const char* k : {"setup_seconds", "frame_seconds", "faces_drawn", "fragments"}) EXPECT_TRUE(j.contains(k)) << k;
    for (const char* k : {"empty", "inactive", "behind", "outside", "no_pixel_centre"})
        EXPECT_TRUE(j["faces_culled"].contains(k)) << k;
    EXPECT_TRUE(j["decimation"].is_null());
    EXPECT_EQ(j["fields"][0]["association"], "vertex");
    EXPECT_EQ(j["fields"][0]["nonfinite_values"], 0);
    EXPECT_GT(j["fragments"].get<double>(), 1000);
    EXPECT_GT(j["rays_terminated"].get<double>(), 0);  // the wall
    EXPECT_GT(std::filesystem::file_size(out), 100u);
    std::filesystem::remove(out);
}

TEST(CliRender, SaysHowManyValuesAreMissing) {
    const std::string path = tmp("nan.vtk");
    {
        std::ofstream f(path);
        f << "# vtk DataFile Version 3.0\none tet\nASCII\nDATASET UNSTRUCTURED_GRID\n"
             "POINTS 5 double\n0 0 0  1 0 0  0 1 0  0 0 1  1 1 1\nCELLS 2 10\n4 0 1 2 3\n4 1 2 3 4\n"
             "CELL_TYPES 2\n10\n10\nPOINT_DATA 5\nSCALARS density double 1\nLOOKUP_TABLE default\n1 2 3 nan 2\n";
    }
    const std::string base = "render " + path + " --tf " + data("bluntfin_density_tf.json") + " --size 16x16";
    const auto j = run_cli(base + " --json");
    ASSERT_EQ(j.code, 0) << j.err;
    EXPECT_EQ(nlohmann::json::parse(j.out)["fields"][0]["nonfinite_values"], 1);
    const auto t = run_cli(base + " --out " + tmp("nan.png"));
    ASSERT_EQ(t.code, 0) << t.err;
    EXPECT_NE(t.out.find("1 NaN or infinite values drawn as missing data"), std::string::npos) << t.out;
    std::filesystem::remove(path);
    std::filesystem::remove(tmp("nan.png"));
}

TEST(CliRender, DecimatedTurntableIsCheaper) {
    const std::string base = "render " + bluntfin_spec() + " --tf " + data("bluntfin_density_tf.json") +
                             " --size 80x80 --frames 3 --orbit 90 --json";
    const auto full = run_cli(base);
    const auto dec = run_cli(base + " --decimate tf");
    ASSERT_EQ(full.code, 0) << full.err;
    ASSERT_EQ(dec.code, 0) << dec.err;
    const auto a = nlohmann::json::parse(full.out), b = nlohmann::json::parse(dec.out);
    EXPECT_EQ(b["frames"], 3);
    EXPECT_EQ(b["frame_seconds_all"].size(), 3u);
    EXPECT_GT(b["decimation"]["fraction"].get<double>(), 0.2);
    EXPECT_GT(b["faces_culled"]["inactive"].get<double>(), 0);
    EXPECT_LT(b["fragments"].get<double>(), a["fragments"].get<double>());
}

TEST(CliRender, XrayFramesShareOneNormalisation) {
    const std::string out = tmp("x.png");
    const auto r = run_cli("render " + data("multi-bin.xyz") + "+" + data("multi-bin.q") +
                           " --xray 0.5,1.5 --bits 16 --size 40x40 --frames 2 --json --out " + out);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["mode"], "xray");
    EXPECT_GT(j["xray"]["normalisation"].get<double>(), 0.0);
    for (const char* f : {"x_000.png", "x_001.png"}) {
        const std::string p = tmp(f);
        EXPECT_TRUE(std::filesystem::exists(p)) << p;
        std::filesystem::remove(p);
    }
}

TEST(CliRender, Failures) {
    EXPECT_EQ(run_cli("render " + bluntfin_spec() + " --json").code, 2);  // no --tf, no --xray
    const auto r = run_cli("render " + bluntfin_spec() + " --tf /nonexistent.json --out x.png");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("/nonexistent.json"), std::string::npos) << r.err;
    EXPECT_EQ(run_cli("render " + bluntfin_spec() + " --xray 2,1 --json").code, 2);
    EXPECT_EQ(run_cli("render " + bluntfin_spec() + " --xray 0,1 --size 10 --json").code, 2);
    EXPECT_EQ(run_cli("render " + bluntfin_spec() + " --xray 0,1 --wall q=1 --json").code, 2);
    EXPECT_EQ(run_cli("render " + bluntfin_spec() + " --xray 0,1 --buckets 4 --json").code, 2);
}

TEST(CliRender, DecimatesUnstructuredGridsLikeTheDecimateCommand) {
    // Tetrahedral grids need the neighbour lists the blocks' implicit 26-neighbourhood spares;
    // render and decimate must remove exactly the same faces.
    const std::string tf = data("bluntfin_density_tf.json");
    const auto r = run_cli("render " + bluntfin_spec() + " --tf " + tf +
                           " --tetrahedra --size 40x40 --decimate tf --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto d = run_cli("decimate " + bluntfin_spec() + " --tetrahedra --strategy tf --tf " + tf + " --json");
    ASSERT_EQ(d.code, 0) << d.err;
    const auto rj = nlohmann::json::parse(r.out), dj = nlohmann::json::parse(d.out);
    EXPECT_EQ(rj["faces"], 381548);
    EXPECT_EQ(rj["decimation"]["fraction"], dj["decimation"]);
    EXPECT_EQ(rj["faces_culled"]["inactive"], dj["grids"][0]["faces"].get<int>() - dj["grids"][0]["faces_kept"].get<int>());
}

// A camera inside the fin: faces crossing the near plane are clipped and the cut cells
// capped, not culled; a near plane beyond the whole scene culls every face as behind it.
TEST(CliRender, NearPlaneClipsInsideTheVolume) {
    const std::string common = "render " + bluntfin_spec() + " --tf " + data("bluntfin_density_tf.json") +
                               " --size 64x64 --perspective --eye 9,4,2.5 --centre -2,1,1 --json";
    const auto inside = run_cli(common);
    ASSERT_EQ(inside.code, 0) << inside.err;
    const auto j = nlohmann::json::parse(inside.out);
    EXPECT_GT(j["faces_clipped"].get<double>(), 0);
    EXPECT_GT(j["cap_triangles"].get<double>(), 0);
    EXPECT_GT(j["fragments"].get<double>(), 0);

    const auto beyond = run_cli(common + " --near 1e6");
    ASSERT_EQ(beyond.code, 0) << beyond.err;
    const auto k = nlohmann::json::parse(beyond.out);
    EXPECT_EQ(k["faces_drawn"], 0);
    // Empty-space culling comes first and does not depend on the view.
    EXPECT_GT(k["faces_culled"]["empty"].get<double>(), 0);
    EXPECT_EQ(k["faces_culled"]["empty"], j["faces_culled"]["empty"]);
    EXPECT_EQ(k["faces_culled"]["behind"].get<double>() + k["faces_culled"]["empty"].get<double>(), k["faces"].get<double>());
    EXPECT_EQ(k["fragments"], 0);

    EXPECT_EQ(run_cli(common + " --near -1").code, 2);
}

// render --budget: probe frames, then the finest level and resolution predicted to fit.
TEST(CliRender, BudgetPicksTheFinestLevelThatFitsAndSaysSo) {
    const std::string base = "render " + bluntfin_spec() + " --tf " + data("bluntfin_density_tf.json") + " --size 200x160 --json";
    // A minute fits anything: the user's level (here features N=4) at full size.
    const auto loose = run_cli(base + " --decimate features --buckets 4 --budget 60s");
    ASSERT_EQ(loose.code, 0) << loose.err;
    const auto j = nlohmann::json::parse(loose.out);
    const auto& b = j["budget"];
    EXPECT_EQ(b["level"], 0);
    EXPECT_EQ(b["scale"], 1.0);
    EXPECT_EQ(b["fits"], true);
    EXPECT_EQ(b["budget_seconds"], 60.0);
    EXPECT_EQ(b["probes"].size(), 4u);
    EXPECT_EQ(j["width"], 200);
    const auto& ladder = b["ladder"];
    ASSERT_GE(ladder.size(), 2u);
    EXPECT_NEAR(ladder[0]["decimation"].get<double>(), 0.6232, 1e-3);  // features N=4, as decimate gives
    for (std::size_t l = 1; l < ladder.size(); ++l)
        EXPECT_LT(ladder[l]["faces_kept"].get<double>(), ladder[l - 1]["faces_kept"].get<double>());
    EXPECT_EQ(b["decimation"], ladder[0]["decimation"]);
    // A microsecond fits nothing: the coarsest level at the smallest scale, and says so.
    const auto tight = run_cli(base + " --budget 0.001ms");
    ASSERT_EQ(tight.code, 0) << tight.err;
    const auto t = nlohmann::json::parse(tight.out);
    EXPECT_EQ(t["budget"]["fits"], false);
    EXPECT_EQ(t["budget"]["level"].get<std::size_t>() + 1, t["budget"]["ladder"].size());
    EXPECT_EQ(t["budget"]["scale"], 0.25);
    EXPECT_EQ(t["width"], 50);
    EXPECT_EQ(t["height"], 40);
    EXPECT_EQ(t["budget"]["ladder"][0]["decimation"], 0.0);  // no --decimate: the finest is everything
}

// render --decimate auto --budget: the level auto predicts to fit with the least judged error.
TEST(CliRender, BudgetWithAutoChoosesAndSaysSo) {
    const std::string base = "render " + bluntfin_spec() + " --tf " + data("bluntfin_density_tf.json") +
                             " --size 200x160 --decimate auto";
    // A minute: the whole scene fits, no decimation.
    const auto loose = run_cli(base + " --budget 60s --json");
    ASSERT_EQ(loose.code, 0) << loose.err;
    const auto j = nlohmann::json::parse(loose.out);
    EXPECT_EQ(j["auto"]["mode"], "budget");
    EXPECT_EQ(j["auto"]["chosen"], "none");
    EXPECT_EQ(j["auto"]["budget_seconds"], 60.0);
    EXPECT_EQ(j["auto"]["probe_frames"], 14);
    EXPECT_EQ(j["budget"]["ladder"][0]["decimation"], 0.0);
    EXPECT_EQ(j["budget"]["level"], 0);
    // The controller takes auto's probes of this view: none again.
    EXPECT_TRUE(j["budget"]["probes"].empty());
    // A microsecond: nothing fits, the fastest level, then the smallest scale.
    const auto tight = run_cli(base + " --budget 0.001ms --json");
    ASSERT_EQ(tight.code, 0) << tight.err;
    const auto t = nlohmann::json::parse(tight.out);
    EXPECT_EQ(t["auto"]["fits"], false);
    EXPECT_EQ(t["budget"]["fits"], false);
    EXPECT_EQ(t["budget"]["scale"], 0.25);
    double fastest = 1e300;
    for (const auto& c : t["auto"]["candidates"]) {
        EXPECT_EQ(c["fits"], false);
        fastest = std::min(fastest, c["predicted_seconds"].get<double>());
    }
    bool chosen_is_fastest = false;
    for (const auto& c : t["auto"]["candidates"])
        chosen_is_fastest |= c["predicted_seconds"].get<double>() == fastest &&
                             c["buckets"] == t["auto"]["chosen_buckets"] &&
                             (c["linear"].is_null() ? c["strategy"].get<std::string>()
                                                    : c["strategy"].get<std::string>() + "+linear") == t["auto"]["chosen"];
    EXPECT_TRUE(chosen_is_fastest);
    // The human form says what auto chose within the budget.
    const auto h = run_cli(base + " --budget 60s --out " + (fs::temp_directory_path() / "polyvol_auto_budget.png").string());
    ASSERT_EQ(h.code, 0) << h.err;
    EXPECT_NE(h.out.find("auto within 60000.0 ms: the whole scene, predicted "), std::string::npos) << h.out;
    fs::remove(fs::temp_directory_path() / "polyvol_auto_budget.png");
    // Refused: x-ray (what costs time is what a transfer function makes visible), with a target too.
    const auto xray = run_cli("render " + bluntfin_spec() + " --xray 0.5,1.5 --size 32x32 --json --decimate auto --budget 30ms");
    EXPECT_EQ(xray.code, 2);
    EXPECT_NE(xray.err.find("give --tf (colour)"), std::string::npos) << xray.err;
    // With a target, auto's level at the target is the ladder's finest (as before).
    const auto target = run_cli(base + " --target 0.6 --budget 60s --json");
    ASSERT_EQ(target.code, 0) << target.err;
    const auto jt = nlohmann::json::parse(target.out);
    EXPECT_EQ(jt["auto"]["mode"], "target");
    EXPECT_EQ(jt["auto"]["chosen"], "uniform-histogram+linear");
    EXPECT_NEAR(jt["budget"]["ladder"][0]["decimation"].get<double>(), 0.593, 1e-3);
}

TEST(CliRender, BudgetRefusesWhatItCannotDo) {
    const std::string base = "render " + bluntfin_spec() + " --tf " + data("bluntfin_density_tf.json") + " --size 32x32 --json";
    const auto word = run_cli(base + " --budget fast");
    EXPECT_EQ(word.code, 2);
    EXPECT_NE(word.err.find("--budget: 'fast' is not a time (say 30ms or 0.03s)"), std::string::npos) << word.err;
    const auto frames = run_cli(base + " --budget 30ms --frames 3");
    EXPECT_EQ(frames.code, 2);
    EXPECT_NE(frames.err.find("--budget renders one frame"), std::string::npos) << frames.err;
}
