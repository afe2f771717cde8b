// SPDX-License-Identifier: MIT
// Issue 20: the README's headline figures are the command's, so the README cannot drift
// from the code. Each figure is computed here by running the main job's commands, then
// looked for, formatted as the README writes it, in README.md.
#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

using polyvol::testing::bluntfin_spec;
using polyvol::testing::data;
using polyvol::testing::run_cli;

namespace {

std::string readme() {
    std::ifstream f(std::string(POLYVOL_SOURCE_DIR) + "/README.md");
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

/// 79459 -> "79,459", as the README writes counts.
std::string grouped(std::size_t n) {
    const std::string digits = std::to_string(n);
    std::string s;
    for (std::size_t i = 0; i < digits.size(); ++i) {
        if (i > 0 && (digits.size() - i) % 3 == 0) s += ',';
        s += digits[i];
    }
    return s;
}

std::string percent(double fraction) {
    char b[16];
    std::snprintf(b, sizeof b, "%.1f%%", 100.0 * fraction);
    return b;
}

nlohmann::json render_json(const std::string& extra) {
    const auto r = run_cli("render " + bluntfin_spec() + " --tf " + data("bluntfin_density_tf.json") + " --size 500x500 --json" + extra);
    EXPECT_EQ(r.code, 0) << r.err;
    return nlohmann::json::parse(r.out);
}

}  // namespace

TEST(ReadmeFigures, TheMainJobsFacesAndDecimation) {
    const std::string text = readme();
    ASSERT_FALSE(text.empty());
    const auto full = render_json("");
    const auto dec = render_json(" --decimate features --buckets 4");
    const std::size_t faces = full["faces"];
    EXPECT_EQ(faces, 115816u);
    const std::string full_caption = "full: " + grouped(full["faces_drawn"]) + " faces drawn (" +
                                     grouped(full["faces_culled"]["empty"]) + " more culled as empty space)";
    EXPECT_NE(text.find(full_caption), std::string::npos) << "README lacks: " << full_caption;
    const std::string rate = percent(dec["decimation"]["fraction"]);
    const std::string dec_caption = "decimated: " + grouped(dec["faces_drawn"]) + " faces drawn (" + rate + " of " +
                                    grouped(faces) + " removed; " + grouped(dec["faces_culled"]["empty"]) +
                                    " more culled as empty space)";
    EXPECT_NE(text.find(dec_caption), std::string::npos) << "README lacks: " << dec_caption;
    const std::string intro = "(4 boundaries: " + rate + " of the faces removed)";
    EXPECT_NE(text.find(intro), std::string::npos) << "README lacks: " << intro;
}

TEST(ReadmeFigures, TheViewerScreenshotsCaption) {
    // "features strategy (N = 6, 44.4% of faces removed)" under docs/viewer.png.
    const auto r = run_cli("decimate " + bluntfin_spec() + " --strategy features --buckets 6 --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string want = "(N = 6, " + percent(nlohmann::json::parse(r.out)["decimation"]) + " of faces removed)";
    EXPECT_NE(readme().find(want), std::string::npos) << "README lacks: " << want;
}
