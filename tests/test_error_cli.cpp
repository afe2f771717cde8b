// SPDX-License-Identifier: MIT
// `polyvol error` and `polyvol bench` end to end on the blunt fin: the JSON shape, agreement
// with `polyvol decimate` and with the metric library, the images, the sweep's files.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <cstdio>
#include <sstream>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"
#include "polyvol/convert/plot3d.hpp"
#include "polyvol/convert/scene_io.hpp"

namespace fs = std::filesystem;
using polyvol::testing::bluntfin_spec;
using polyvol::testing::data;
using polyvol::testing::run_cli;
using polyvol::testing::slurp;

namespace {

fs::path fresh_dir(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("polyvol_test_error_" + name);
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

std::size_t count_of(const std::string& s, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
    return n;
}

std::size_t count_lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

}  // namespace

TEST(ErrorCli, JsonHasThePapersPairsAndAgreesWithDecimate) {
    const auto r = run_cli("error " + bluntfin_spec() + " --strategy uniform-range --buckets 8 --views 3 --size 96 --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    // Free stream from the Q file: density 1 (Mach 2.95 in its header); two ramps per view.
    EXPECT_EQ(j["free_stream"], 1.0);
    EXPECT_NE(j["free_stream_source"].get<std::string>().find("Mach"), std::string::npos);
    ASSERT_EQ(j["ramps"].size(), 2u);
    EXPECT_EQ(j["ramps"][0]["name"], "below");
    EXPECT_EQ(j["ramps"][0]["lo"], 1.0);  // falling: 0 at free stream, 1 at the minimum
    EXPECT_LT(j["ramps"][0]["hi"].get<double>(), 1.0);
    EXPECT_EQ(j["ramps"][1]["name"], "above");
    ASSERT_EQ(j["views"].size(), 6u);
    EXPECT_EQ(j["image_pairs"], 6);
    double sum = 0.0, worst = 0.0;
    for (const auto& v : j["views"]) {
        const double e = v["error"].get<double>();
        EXPECT_NEAR(e * e, v["mse"].get<double>(), 1e-12);
        EXPECT_GT(v["observed_pixels"].get<int>(), 100);
        EXPECT_GT(v["ssim"].get<double>(), 0.0);
        EXPECT_LE(v["ssim"].get<double>(), 1.0);
        EXPECT_NEAR(v["psnr"].get<double>(), 10.0 * std::log10(1.0 / v["mse"].get<double>()), 1e-9);
        EXPECT_EQ(v["direction"].size(), 3u);
        sum += v["mse"].get<double>();
        worst = std::max(worst, e);
    }
    EXPECT_NEAR(j["error"].get<double>(), std::sqrt(sum / 6.0), 1e-12);
    EXPECT_EQ(j["max_view_error"].get<double>(), worst);
    EXPECT_GT(j["error"].get<double>(), 0.001);
    EXPECT_LT(j["error"].get<double>(), 0.2);
    // The same decimation as `polyvol decimate` with the same options.
    const auto d = run_cli("decimate " + bluntfin_spec() + " --strategy uniform-range --buckets 8 --json");
    ASSERT_EQ(d.code, 0) << d.err;
    const auto dj = nlohmann::json::parse(d.out);
    EXPECT_EQ(j["decimation"], dj["decimation"]);
    EXPECT_EQ(j["boundaries"], dj["boundaries"]);
    EXPECT_EQ(j["faces_kept"], dj["grids"][0]["faces_kept"]);
}

TEST(ErrorCli, NothingDecimatedGivesZeroAndImagesAreWritten) {
    // A region around the whole fin keeps every vertex: the images are identical.
    const fs::path dir = fresh_dir("images");
    const auto r = run_cli("error " + bluntfin_spec() +
                           " --strategy uniform-range --buckets 4 --keep box:-100,-100,-100,100,100,100 --views 2 "
                           "--size 48 --images " + dir.string() + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["decimation"], 0.0);
    EXPECT_EQ(j["error"], 0.0);
    for (const auto& v : j["views"]) {
        EXPECT_TRUE(v["psnr"].is_null());  // infinite
        EXPECT_EQ(v["ssim"], 1.0);
    }
    std::size_t files = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        EXPECT_EQ(e.path().extension(), ".png");
        ++files;
    }
    EXPECT_EQ(files, 2u * 2u * 3u);  // views x ramps x (full, decimated, difference)
    EXPECT_TRUE(fs::exists(dir / "view01_below_full.png"));
    EXPECT_TRUE(fs::exists(dir / "view02_above_difference.png"));
    EXPECT_EQ(slurp(dir / "view01_above_full.png"), slurp(dir / "view01_above_decimated.png"));
}

TEST(ErrorCli, LinearRelaxationRemovesMoreAndTheTextReportIsShort) {
    auto decimation_of = [](const std::string& extra) {
        const auto r = run_cli("error " + bluntfin_spec() + " --strategy features --buckets 4 --views 1 --size 32 --json" + extra);
        EXPECT_EQ(r.code, 0) << r.err;
        return nlohmann::json::parse(r.out)["decimation"].get<double>();
    };
    const double plain = decimation_of(""), relaxed = decimation_of(" --linear 0.005");
    EXPECT_GT(relaxed, plain + 0.05);  // measured: 62.3 % -> 74.6 %
    // A target search with --linear fits the planes once and unites each bucket mask with
    // them: the rate it reports is the one the chosen N gives when run alone.
    const auto t = run_cli("decimate " + bluntfin_spec() + " --strategy features --target 0.7 --linear 0.005 --json");
    ASSERT_EQ(t.code, 0) << t.err;
    const auto tj = nlohmann::json::parse(t.out);
    const int n = tj["target"]["buckets"].get<int>();
    const auto alone = run_cli("decimate " + bluntfin_spec() + " --strategy features --buckets " + std::to_string(n) +
                               " --linear 0.005 --json");
    ASSERT_EQ(alone.code, 0) << alone.err;
    const auto aj = nlohmann::json::parse(alone.out);
    EXPECT_EQ(tj["target"]["reached"], aj["decimation"]);
    EXPECT_EQ(tj["decimation"], aj["decimation"]);
    EXPECT_GT(tj["target"]["evaluations"].get<int>(), 5);
    const auto text = run_cli("error " + bluntfin_spec() + " --strategy features --buckets 4 --views 2 --size 32");
    ASSERT_EQ(text.code, 0) << text.err;
    EXPECT_NE(text.out.find("x-ray error"), std::string::npos);
    EXPECT_NE(text.out.find("free stream density = 1"), std::string::npos);
    EXPECT_EQ(count_lines(text.out), 4u + 4u + 1u);  // decimation, free stream, error, header; 4 pairs; timing
}

TEST(ErrorCli, FreeStreamOfQFields) {
    // PLOT3D's non-dimensionalisation: density 1, pressure 1/gamma, speed M, energy
    // 1/(gamma (gamma - 1)) + M^2/2.
    polyvol::Grid g;
    EXPECT_FALSE(polyvol::plot3d_free_stream(g, "density").has_value());  // no Q file
    g.attributes["mach"] = 2.0;
    EXPECT_EQ(*polyvol::plot3d_free_stream(g, "density"), 1.0);
    EXPECT_DOUBLE_EQ(*polyvol::plot3d_free_stream(g, "pressure", 1.4), 1.0 / 1.4);
    EXPECT_EQ(*polyvol::plot3d_free_stream(g, "velocity_magnitude"), 2.0);
    EXPECT_EQ(*polyvol::plot3d_free_stream(g, "mach"), 2.0);
    EXPECT_DOUBLE_EQ(*polyvol::plot3d_free_stream(g, "energy", 1.4), 1.0 / (1.4 * 0.4) + 2.0);
    EXPECT_FALSE(polyvol::plot3d_free_stream(g, "vorticity").has_value());
    // The blunt fin's Q file says Mach 2.95; a user value overrides, a field without one
    // falls back to one ramp over the range.
    const auto over = run_cli("error " + bluntfin_spec() +
                              " --strategy uniform-range --buckets 4 --views 1 --size 32 --free-stream 2 --json");
    ASSERT_EQ(over.code, 0) << over.err;
    EXPECT_EQ(nlohmann::json::parse(over.out)["free_stream"], 2.0);
    EXPECT_EQ(nlohmann::json::parse(over.out)["free_stream_source"], "--free-stream");
    // A scene without a Q file (one hexahedron in VTK legacy, field t) has no free stream:
    // one ramp over the range.
    const fs::path vtk = fresh_dir("hex") / "hex.vtk";
    std::ofstream(vtk) << "# vtk DataFile Version 3.0\nhex\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 8 double\n"
                          "0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 1\nCELLS 1 9\n8 0 1 2 3 4 5 6 7\n"
                          "CELL_TYPES 1\n12\nPOINT_DATA 8\nSCALARS t double 1\nLOOKUP_TABLE default\n"
                          "0 1 2 3 4 5 6 7\n";
    const auto none = run_cli("error " + vtk.string() + " --strategy uniform-range --buckets 4 --views 2 --size 32 --field t --json");
    ASSERT_EQ(none.code, 0) << none.err;
    const auto nj = nlohmann::json::parse(none.out);
    EXPECT_TRUE(nj["free_stream"].is_null());
    ASSERT_EQ(nj["ramps"].size(), 1u);
    EXPECT_EQ(nj["ramps"][0]["name"], "range");
    EXPECT_EQ(nj["ramps"][0]["lo"], 0.0);
    EXPECT_EQ(nj["ramps"][0]["hi"], 7.0);
    EXPECT_EQ(nj["views"].size(), 2u);
    EXPECT_EQ(nj["error"], 0.0);  // every vertex is exterior: nothing is decimated
}

TEST(BenchCli, SweepWritesCsvMarkdownAndPlot) {
    const fs::path dir = fresh_dir("bench");
    const auto r = run_cli("bench " + bluntfin_spec() + " --tf " + data("bluntfin_density_tf.json") +
                           " --strategies uniform-range,features+linear,tf,local --buckets 2,4 --tolerances 0.01 "
                           "--views 1 --size 32 --render-size 64x48 --frames 1 --csv " + (dir / "s.csv").string() +
                           " --markdown " + (dir / "s.md").string() + " --plot " + (dir / "s.svg").string() + " --decimation-plot " + (dir / "d.png").string() + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    // none, uniform-range x 2, features+linear x 2, tf, local x 1.
    ASSERT_EQ(j["rows"].size(), 7u);
    EXPECT_EQ(j["rows"][0]["strategy"], "none");
    EXPECT_EQ(j["rows"][0]["error"], 0.0);
    EXPECT_EQ(j["rows"][0]["decimation"], 0.0);
    EXPECT_EQ(j["rows"][3]["strategy"], "features+linear");
    EXPECT_EQ(j["rows"][3]["parameter"], "N=2 linear=0.005");
    EXPECT_EQ(j["rows"][5]["strategy"], "tf");
    EXPECT_EQ(j["rows"][6]["parameter"], "tol=0.01");
    EXPECT_EQ(j["render_size"], nlohmann::json::array({64, 48}));
    for (std::size_t i = 1; i < 7; ++i) {
        const auto& row = j["rows"][i];
        EXPECT_GT(row["decimation"].get<double>(), 0.2) << i;
        EXPECT_GT(row["error"].get<double>(), 0.0) << i;
        EXPECT_GT(row["frame_seconds"].get<double>(), 0.0) << i;
        EXPECT_NEAR(row["speedup"].get<double>(),
                    j["rows"][0]["frame_seconds"].get<double>() / row["frame_seconds"].get<double>(), 1e-9);
        EXPECT_LT(row["faces_kept"].get<int>(), row["faces"].get<int>());
    }
    // uniform-range N=2 decimates as `polyvol decimate` does.
    const auto d = run_cli("decimate " + bluntfin_spec() + " --strategy uniform-range --buckets 2 --json");
    EXPECT_EQ(j["rows"][1]["decimation"], nlohmann::json::parse(d.out)["decimation"]);

    const std::string csv = slurp(dir / "s.csv");
    EXPECT_EQ(count_lines(csv), 8u);  // header + 7 rows
    EXPECT_EQ(csv.rfind("strategy,parameter,boundaries,decimation,faces,faces_kept,", 0), 0u);
    // Every row's numbers are the JSON's, printed to the CSV's decimals.
    {
        std::istringstream lines(csv);
        std::string line;
        std::getline(lines, line);
        const auto cells = [](const std::string& l) {
            std::vector<std::string> c;
            std::stringstream in(l);
            for (std::string cell; std::getline(in, cell, ',');) c.push_back(cell);
            return c;
        };
        const std::vector<std::string> header = cells(line);
        const auto column = [&](const std::string& name) {
            return std::size_t(std::find(header.begin(), header.end(), name) - header.begin());
        };
        const auto fixed = [](double v, int digits) {
            char buf[64];
            std::snprintf(buf, sizeof buf, "%.*f", digits, v);
            return std::string(buf);
        };
        for (std::size_t i = 0; std::getline(lines, line); ++i) {
            const std::vector<std::string> row = cells(line);
            ASSERT_EQ(row.size(), header.size()) << line;
            const auto& jr = j["rows"][i];
            EXPECT_EQ(row[column("strategy")], jr["strategy"].get<std::string>()) << i;
            EXPECT_EQ(row[column("decimation")], fixed(jr["decimation"].get<double>(), 6)) << i;
            EXPECT_EQ(row[column("faces_kept")], std::to_string(jr["faces_kept"].get<long>())) << i;
            EXPECT_EQ(row[column("error")], fixed(jr["error"].get<double>(), 6)) << i;
        }
    }
    const std::string md = slurp(dir / "s.md");
    EXPECT_EQ(count_lines(md), 9u);  // header, rule, 7 rows
    const std::string svg = slurp(dir / "s.svg");
    EXPECT_NE(svg.find("<svg"), std::string::npos);
    for (const char* name : {"undecimated", "uniform-range", "features+linear", "tf", "local"})
        EXPECT_NE(svg.find(name), std::string::npos) << name;
    // A curve for each strategy of two levels and the frontier; tf, local and the undecimated
    // scene are points.
    EXPECT_EQ(count_of(svg, "<polyline"), 3u);
    EXPECT_NE(svg.find(">frontier<"), std::string::npos);
    EXPECT_EQ(slurp(dir / "d.png").substr(1, 3), "PNG");
}

TEST(ErrorCli, AutoReportsItsCandidatesAndTheColourErrorWithTheTransferFunction) {
    const auto r = run_cli("error " + bluntfin_spec() + " --strategy auto --target 0.6 --tf " +
                           data("bluntfin_density_tf.json") + " --views 2 --size 64 --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_TRUE(j.contains("auto"));
    EXPECT_EQ(j["auto"]["candidates"].size(), 20u);
    EXPECT_EQ(j["auto"]["chosen"], "uniform-histogram+linear");
    EXPECT_EQ(j["auto"]["linear"], 0.005);
    EXPECT_EQ(j["strategy"], "auto");
    EXPECT_EQ(j["faces_kept"], 47123);
    ASSERT_TRUE(j.contains("colour_error"));
    EXPECT_EQ(j["colour_error"]["views"].size(), 2u);
    EXPECT_GT(j["colour_error"]["error"].get<double>(), 0.0);
    // The human form says both errors.
    const auto h = run_cli("error " + bluntfin_spec() + " --strategy features --buckets 4 --tf " +
                           data("bluntfin_density_tf.json") + " --views 1 --size 32");
    ASSERT_EQ(h.code, 0) << h.err;
    EXPECT_NE(h.out.find("colour error "), std::string::npos) << h.out;
    EXPECT_NE(h.out.find("x-ray error "), std::string::npos) << h.out;
    // auto needs a target, and chooses its own boundaries.
    EXPECT_EQ(run_cli("error " + bluntfin_spec() + " --strategy auto").code, 2);
    EXPECT_EQ(run_cli("error " + bluntfin_spec() + " --strategy auto --target 0.6 --buckets 4").code, 2);
}

// error's auto judges by the metric's ramps, as decimate's does: the same candidates, judged
// errors and choice (it once judged with a free stream of 0 whatever the Q file said).
TEST(ErrorCli, AutoJudgesAsDecimateDoes) {
    for (const std::string how : {"--target 0.84", "--max-error 0.05"}) {
        const auto d = run_cli("decimate " + bluntfin_spec() + " --strategy auto " + how + " --json");
        const auto e = run_cli("error " + bluntfin_spec() + " --strategy auto " + how + " --views 1 --size 32 --json");
        ASSERT_EQ(d.code, 0) << d.err;
        ASSERT_EQ(e.code, 0) << e.err;
        const auto jd = nlohmann::json::parse(d.out)["auto"], je = nlohmann::json::parse(e.out)["auto"];
        EXPECT_EQ(je["chosen"], jd["chosen"]) << how;
        EXPECT_EQ(je["chosen_buckets"], jd["chosen_buckets"]) << how;
        ASSERT_EQ(je["candidates"].size(), jd["candidates"].size()) << how;
        for (std::size_t i = 0; i < jd["candidates"].size(); ++i)
            if (jd["candidates"][i]["eligible"].get<bool>()) {
                EXPECT_EQ(je["candidates"][i]["judged_error"], jd["candidates"][i]["judged_error"]) << how << " " << i;
            }
    }
    // On the blunt fin at 84% (measured): curvature relaxed at 0.005, N = 1, judged 0.179.
    const auto d = run_cli("decimate " + bluntfin_spec() + " --strategy auto --target 0.84 --json");
    const auto j = nlohmann::json::parse(d.out)["auto"];
    EXPECT_EQ(j["chosen"], "curvature+linear");
    EXPECT_NEAR(j["chosen_judged_error"].get<double>(), 0.1792, 5e-4);
}

TEST(BenchCli, AutoWithAMaximumErrorIsASweepEntry) {
    const auto r = run_cli("bench " + bluntfin_spec() + " --tf " + data("bluntfin_density_tf.json") +
                           " --strategies auto-error:0.05 --views 1 --size 32 --render-size 64x48 --frames 1 --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["rows"].size(), 2u);  // none, then auto's level
    EXPECT_EQ(j["rows"][1]["strategy"], "auto");
    EXPECT_EQ(j["rows"][1]["parameter"], "max-error=0.05");
    EXPECT_EQ(j["rows"][1]["faces_kept"], 45648);  // as decimate --strategy auto --max-error 0.05 gives
    EXPECT_EQ(run_cli("bench " + bluntfin_spec() + " --tf " + data("bluntfin_density_tf.json") +
                      " --strategies auto-error:-1 --views 1 --size 32 --render-size 64x48 --frames 1")
                  .code,
              2);
}

TEST(ErrorCli, AutoWithAMaximumError) {
    const auto d = run_cli("decimate " + bluntfin_spec() + " --strategy auto --max-error 0.05 --json");
    ASSERT_EQ(d.code, 0) << d.err;
    const auto j = nlohmann::json::parse(d.out);
    EXPECT_EQ(j["auto"]["mode"], "max-error");
    EXPECT_EQ(j["auto"]["max_error"], 0.05);
    EXPECT_EQ(j["auto"]["targets"].size(), 6u);
    EXPECT_EQ(j["auto"]["chosen"], "features+linear");
    EXPECT_EQ(j["buckets"], 8);
    EXPECT_LE(j["auto"]["chosen_judged_error"].get<double>(), 0.05);
    // The human form says what auto chose and why.
    const auto h = run_cli("decimate " + bluntfin_spec() + " --strategy auto --max-error 0.05");
    ASSERT_EQ(h.code, 0) << h.err;
    EXPECT_NE(h.out.find("auto (error at most 0.05): features + linear 0.005 N=8, judged error 0.04413"),
              std::string::npos)
        << h.out;
    // Refused: with a target too, negative, on another strategy; an error no level meets.
    EXPECT_EQ(run_cli("decimate " + bluntfin_spec() + " --strategy auto --max-error 0.05 --target 0.5").code, 2);
    EXPECT_EQ(run_cli("decimate " + bluntfin_spec() + " --strategy auto --max-error -1").code, 2);
    EXPECT_EQ(run_cli("decimate " + bluntfin_spec() + " --strategy features --max-error 0.05").code, 2);
    const auto none = run_cli("decimate " + bluntfin_spec() + " --strategy auto --max-error 1e-6");
    EXPECT_EQ(none.code, 2);
    EXPECT_NE(none.err.find("no candidate level errs that little"), std::string::npos) << none.err;
}
