// SPDX-License-Identifier: MIT
// Every command's --json on the blunt fin, timings aside, against a committed copy: the
// pipeline's refactors (and any other) must not change what a script reads. A deliberate
// change re-records the copies: POLYVOL_UPDATE_GOLDEN=1 ctest -R CliJsonGolden.
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

using polyvol::testing::bluntfin_spec;
using polyvol::testing::data;
using polyvol::testing::run_cli;
using polyvol::testing::slurp;

namespace {

/// Drops what varies from run to run: timings (keys containing "seconds"), the speed-up
/// (a ratio of timings), the process's peak memory and paths of temporary outputs; the data directory, which depends
/// on the checkout, becomes "$DATA".
void drop_volatile(nlohmann::json& j) {
    if (j.is_string()) {
        std::string s = j.get<std::string>();
        const std::string dir = POLYVOL_DATA_DIR;
        for (std::size_t at; (at = s.find(dir)) != std::string::npos;) s.replace(at, dir.size(), "$DATA");
        j = s;
        return;
    }
    if (j.is_array()) {
        for (auto& e : j) drop_volatile(e);
        return;
    }
    if (!j.is_object()) return;
    for (auto it = j.begin(); it != j.end();) {
        const std::string& k = it.key();
        if (k.find("seconds") != std::string::npos || k == "speedup" || k == "peak_memory_bytes" || k == "out" ||
            k == "output" || k == "images")
            it = j.erase(it);
        else
            drop_volatile(*it++);
    }
}

std::string golden_path(const std::string& name) {
    return std::string(POLYVOL_SOURCE_DIR) + "/tests/golden/" + name + ".json";
}

void expect_golden(const std::string& name, const std::string& args) {
    const auto r = run_cli(args + " --json");
    ASSERT_EQ(r.code, 0) << args << "\n" << r.err;
    nlohmann::json j = nlohmann::json::parse(r.out);
    drop_volatile(j);
    const std::string got = j.dump(2) + "\n";
    const std::string path = golden_path(name);
    if (const char* update = std::getenv("POLYVOL_UPDATE_GOLDEN"); update && std::string(update) == "1") {
        std::ofstream(path, std::ios::binary) << got;
        return;
    }
    ASSERT_TRUE(std::filesystem::exists(path)) << "no committed copy " << path;
    EXPECT_EQ(got, slurp(path)) << name << ": polyvol " << args;
}

std::string tmp(const std::string& name) {
    return (std::filesystem::temp_directory_path() / ("polyvol_golden_" + name)).string();
}

const std::string tf = data("bluntfin_density_tf.json");

}  // namespace

TEST(CliJsonGolden, Info) { expect_golden("info", "info " + bluntfin_spec()); }

TEST(CliJsonGolden, DecimateFeatures) {
    expect_golden("decimate_features", "decimate " + bluntfin_spec() + " --strategy features --buckets 4");
}

TEST(CliJsonGolden, DecimateTargetLinear) {
    expect_golden("decimate_target_linear",
                  "decimate " + bluntfin_spec() + " --strategy uniform-range --target 0.6 --linear 0.005");
}

TEST(CliJsonGolden, DecimateLocalKeep) {
    expect_golden("decimate_local_keep", "decimate " + bluntfin_spec() +
                                             " --strategy local --tolerance 0.02 --keep box:-10,-10,-10,0,10,10");
}

TEST(CliJsonGolden, DecimateTfUse) {
    expect_golden("decimate_tf_use", "decimate " + bluntfin_spec() + " --strategy tf --tf " + tf + " --use 0,2");
}

TEST(CliJsonGolden, RenderColourDecimated) {
    expect_golden("render_colour_decimated", "render " + bluntfin_spec() + " --tf " + tf +
                                                 " --size 160x120 --view 40,25 --wall k=1 --decimate features "
                                                 "--buckets 4 --out " + tmp("colour.png"));
    std::filesystem::remove(tmp("colour.png"));
}

TEST(CliJsonGolden, RenderXrayTurntable) {
    expect_golden("render_xray_turntable", "render " + bluntfin_spec() +
                                               " --xray 0.2,2 --size 96x80 --frames 3 --orbit 90 --perspective "
                                               "--zoom 1.3");
}

TEST(CliJsonGolden, RenderEyeOverlap) {
    expect_golden("render_eye_overlap", "render " + data("multi-bin.xyz") + "+" + data("multi-bin.q") + " --tf " + tf +
                                            " --size 64x64 --eye 5,3,4 --overlap sum --termination 0.9");
}

TEST(CliJsonGolden, Error) {
    expect_golden("error", "error " + bluntfin_spec() + " --strategy features --buckets 4 --views 3 --size 48");
}

TEST(CliJsonGolden, ErrorLinearFreeStream) {
    expect_golden("error_linear_free_stream", "error " + bluntfin_spec() +
                                                  " --strategy uniform-histogram --buckets 6 --linear 0.005 "
                                                  "--free-stream 1.1 --views 2 --size 40");
}

TEST(CliJsonGolden, Bench) {
    expect_golden("bench", "bench " + bluntfin_spec() + " --tf " + tf +
                               " --strategies features,uniform-range+linear,local:0.01,tf --buckets 3,4 --views 2 "
                               "--size 40 --render-size 48x48 --frames 1");
}

TEST(CliJsonGolden, Convert) {
    expect_golden("convert", "convert " + bluntfin_spec() + " " + tmp("fin.vtu"));
    std::filesystem::remove(tmp("fin.vtu"));
}

TEST(CliJsonGolden, Tetrahedralize) {
    expect_golden("tetrahedralize", "tetrahedralize " + bluntfin_spec() + " " + tmp("fin_tets.vtu"));
    std::filesystem::remove(tmp("fin_tets.vtu"));
}
