// SPDX-License-Identifier: MIT
// `polyvol decimate` end to end on the blunt fin: JSON shape, counts against the library,
// the polydata and plot outputs, and exit code 2 on bad input.
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <map>
#include <png.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include "polyvol/convert/scene_io.hpp"
#include "polyvol/decimate.hpp"

namespace {

struct CliRun {
    int code = -1;
    std::string out;
};

CliRun run(const std::string& args) {
    const std::string cmd = std::string(POLYVOL_CLI) + " " + args + " 2>/dev/null";
    CliRun r;
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return r;
    std::array<char, 4096> buf;
    std::size_t n;
    while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
    const int status = pclose(p);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

const std::string data = POLYVOL_DATA_DIR;
const std::string fin = data + "/bluntfinxyz.bin+" + data + "/bluntfinq.bin";

std::filesystem::path temp(const std::string& name) {
    return std::filesystem::temp_directory_path() / ("polyvol_test_decimate_" + name);
}

TEST(DecimateCli, JsonMatchesTheLibrary) {
    const CliRun r = run("decimate " + fin + " --strategy uniform-range --buckets 8 --json");
    ASSERT_EQ(r.code, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["grids"].size(), 1u);
    const auto& g = j["grids"][0];
    EXPECT_EQ(g["name"], "bluntfinxyz");
    EXPECT_EQ(g["vertices"], 40960);
    EXPECT_EQ(g["faces"], 115816);
    EXPECT_EQ(j["boundaries"].size(), 7u);
    EXPECT_GE(j["seconds"].get<double>(), 0.0);

    const std::string spec[1] = {fin};
    const polyvol::Scene scene = polyvol::load_scene(spec);
    const auto h = polyvol::make_histogram(scene, "density");
    const auto b = polyvol::uniform_range_boundaries(h.min, h.max, 8);
    const auto masks = polyvol::decimate(scene, "density", b);
    EXPECT_EQ(g["vertices_kept"], masks[0].vertices_kept);
    EXPECT_EQ(g["faces_kept"], masks[0].faces_kept);
    EXPECT_DOUBLE_EQ(j["decimation"].get<double>(), masks[0].decimation());
    EXPECT_EQ(j["boundaries"].get<std::vector<double>>(), b);
}

TEST(DecimateCli, EveryStrategyRunsAndTheTargetIsReported) {
    for (const std::string& s : std::vector<std::string>{"uniform-histogram --buckets 8", "curvature --buckets 8", "features --buckets 8",
                                "tf --tf " + data + "/bluntfin_density_tf.json", "user --boundaries 0.9,1.1",
                                "local --tolerance 0.01", "features --buckets 8 --use 0,2"}) {
        const CliRun r = run("decimate " + fin + " --strategy " + s + " --json");
        ASSERT_EQ(r.code, 0) << s;
        const auto j = nlohmann::json::parse(r.out);
        const double d = j["decimation"];
        EXPECT_GT(d, 0.0) << s;
        EXPECT_LT(d, 1.0) << s;
    }
    const CliRun r = run("decimate " + fin + " --strategy uniform-range --target 0.5 --json");
    ASSERT_EQ(r.code, 0);
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_DOUBLE_EQ(j["target"]["reached"].get<double>(), j["decimation"].get<double>());
    EXPECT_LT(std::abs(j["decimation"].get<double>() - 0.5), 0.05);
    EXPECT_EQ(j["boundaries"].size() + 1, j["buckets"].get<std::size_t>());
}

TEST(DecimateCli, ImportanceRegionKeepsMore) {
    const std::string base = "decimate " + fin + " --strategy uniform-range --buckets 8 --json";
    const auto plain = nlohmann::json::parse(run(base).out);
    const CliRun r = run(base + " --keep bluntfinxyz@box:-100,-100,-100,100,100,100");
    ASSERT_EQ(r.code, 0);
    const auto kept = nlohmann::json::parse(r.out);
    EXPECT_EQ(kept["grids"][0]["vertices_kept"], 40960);
    EXPECT_EQ(kept["decimation"], 0.0);
    EXPECT_GT(plain["decimation"].get<double>(), 0.0);
}

TEST(DecimateCli, WritesTheKeptFacesAndThePlots) {
    const auto vtk = temp("kept.vtk"), svg = temp("plot.svg"), png = temp("plot.png");
    const CliRun r = run("decimate " + fin + " --strategy features --buckets 8 --out " + vtk.string() + " --plot " +
                      svg.string());
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_GT(std::filesystem::file_size(vtk), 1000u);
    std::ifstream s(svg);
    const std::string text((std::istreambuf_iterator<char>(s)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("<svg"), std::string::npos);
    EXPECT_NE(text.find("8 boundaries"), std::string::npos);
    // A bar for each of the 256 bins that holds a value (every one, for the blunt fin's
    // density), 8 boundary lines, and every text inside the 800 x 400 canvas.
    const auto occurrences = [&text](const std::string& what) {
        std::size_t n = 0;
        for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
        return n;
    };
    EXPECT_EQ(occurrences("fill=\"#bbbbbb\""), 256u);
    EXPECT_EQ(occurrences("stroke=\"#d02020\""), 8u);
    for (std::size_t at = text.find("<text"); at != std::string::npos; at = text.find("<text", at + 1)) {
        const double y = std::stod(text.substr(text.find(" y=\"", at) + 4));
        EXPECT_GT(y, 0.0) << text.substr(at, 80);
        EXPECT_LE(y, 400.0) << text.substr(at, 80);
    }
    ASSERT_EQ(run("decimate " + fin + " --strategy tf --tf " + data + "/bluntfin_density_tf.json --plot " +
                  svg.string()).code, 0);
    std::ifstream s2(svg);
    const std::string tf_text((std::istreambuf_iterator<char>(s2)), std::istreambuf_iterator<char>());
    EXPECT_NE(tf_text.find("transfer-function opacity"), std::string::npos);
    EXPECT_NE(tf_text.find("10 boundaries"), std::string::npos);
    ASSERT_EQ(run("decimate " + fin + " --strategy features --buckets 8 --plot " + png.string()).code, 0);
    std::ifstream p(png, std::ios::binary);
    char magic[8] = {};
    p.read(magic, 8);
    EXPECT_EQ(std::string(magic + 1, 3), "PNG");
    // Decoded: the histogram's grey bars, the smoothed curve's blue and the 8 boundaries' red
    // are all drawn, in the colours the SVG names (#bbbbbb, #1f4fd0, #d02020).
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    ASSERT_TRUE(png_image_begin_read_from_file(&image, png.string().c_str())) << image.message;
    image.format = PNG_FORMAT_RGB;
    std::vector<std::uint8_t> rgb(PNG_IMAGE_SIZE(image));
    ASSERT_TRUE(png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr)) << image.message;
    std::map<std::array<int, 3>, std::size_t> pixels;
    for (std::size_t i = 0; i + 2 < rgb.size(); i += 3) ++pixels[{rgb[i], rgb[i + 1], rgb[i + 2]}];
    const auto count = [&pixels](int r, int g, int b) { return pixels[std::array<int, 3>{r, g, b}]; };
    EXPECT_GT(count(187, 187, 187), 1000u);
    EXPECT_GT(count(31, 79, 208), 100u);
    EXPECT_GT(count(208, 32, 32), 100u);
    for (const auto& f : {vtk, svg, png}) std::filesystem::remove(f);
}

TEST(DecimateCli, BadInputExitsWithTwo) {
    const std::string base = "decimate " + fin + " ";
    for (const std::string& bad : std::vector<std::string>{"--strategy uniform-range --buckets 0", "--strategy uniform-range --buckets -3",
                                  "--strategy uniform-range", "--strategy curvature --target 1.5",
                                  "--strategy curvature --target -0.1", "--strategy user --boundaries 2,1",
                                  "--strategy user --boundaries 1,nan", "--strategy user",
                                  "--strategy tf", "--strategy user --boundaries 1 --target 0.5",
                                  "--strategy features --buckets 8 --field nothing",
                                  "--strategy features --buckets 8 --keep cube:1,2",
                                  "--strategy features --buckets 8 --keep nogrid@sphere:0,0,0,1",
                                  "--strategy features --buckets 8 --use 99",
                                  "--strategy features --buckets 8 --plot x.gif",
                                  "--strategy features --buckets 8 --out x.obj",
                                  "--strategy features --target 0.5 --use 0",
                                  "--strategy features --buckets 8 --tolerance 0.1",
                                  "--strategy local --tolerance -1",
                                  "--strategy histogram --buckets 8"})
        EXPECT_EQ(run(base + bad).code, 2) << bad;
    EXPECT_EQ(run("decimate nothing.xyz --strategy features --buckets 4").code, 2);
}

}  // namespace
