// SPDX-License-Identifier: MIT
// The CLI's line plots (cli/line_plot.cpp, for `polyvol bench`): one curve and marker set per
// series, the legend, the round-number axes, SVG and PNG drawing the same layout, and a
// clear failure for a file that is neither.
#include <png.h>

#include <sstream>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "error_of.hpp"
#include "line_plot.hpp"
#include "plot_canvas.hpp"

using namespace polyvol;
using namespace polyvol::cli;
namespace fs = std::filesystem;

namespace {

/// A fresh directory per test, removed afterwards.
class Plot : public ::testing::Test {
protected:
    void SetUp() override {
        dir = fs::temp_directory_path() /
              ("polyvol-plot-" + std::to_string(::getpid()) + "-" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    void TearDown() override { fs::remove_all(dir); }
    std::string file(const std::string& name) const { return (dir / name).string(); }
    fs::path dir;
};

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t count(const std::string& s, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + what.size())) ++n;
    return n;
}

/// The contents of the SVG's right-aligned texts: the y axis's tick labels, bottom up.
std::vector<std::string> y_tick_labels(const std::string& svg) {
    std::vector<std::string> out;
    const std::string key = "text-anchor=\"end\"";
    for (std::size_t at = svg.find(key); at != std::string::npos; at = svg.find(key, at + 1)) {
        const std::size_t open = svg.find('>', at) + 1;
        out.push_back(svg.substr(open, svg.find("</text>", open) - open));
    }
    return out;
}

/// The y tick labels of a plot of one line through (0, 0) and (1, y_max).
std::vector<std::string> ticks_for(const std::string& path, double y_min, double y_max) {
    write_line_plot(path, {"", "", "", {{"s", {{0, y_min}, {1, y_max}}}}});
    return y_tick_labels(read_text(path));
}

/// A numeric attribute of the first element at or after `from` that has it.
double attribute(const std::string& svg, std::size_t from, const std::string& name) {
    const std::size_t at = svg.find(" " + name + "=\"", from);
    if (at == std::string::npos) return std::nan("");
    return std::stod(svg.substr(at + name.size() + 3));
}

struct Decoded {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;
    std::array<int, 3> at(int x, int y) const {
        const std::size_t i = (std::size_t(y) * width + x) * 3;
        return {rgb[i], rgb[i + 1], rgb[i + 2]};
    }
};

Decoded read_png(const std::string& path) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    Decoded d;
    if (!png_image_begin_read_from_file(&image, path.c_str())) return d;
    image.format = PNG_FORMAT_RGB;
    d.rgb.resize(PNG_IMAGE_SIZE(image));
    if (!png_image_finish_read(&image, nullptr, d.rgb.data(), 0, nullptr)) return d;
    d.width = int(image.width);
    d.height = int(image.height);
    return d;
}

/// Three strategies' curves and a reference point, x up to 37 ms and y up to 0.083.
LinePlot bench_like() {
    return {"frame time against image error",
            "image error (RMS)",
            "frame time (ms)",
            {{"uniform-range", {{0.0, 5.0}, {0.02, 12.0}, {0.05, 25.0}, {0.083, 37.0}}},
             {"features", {{0.01, 8.0}, {0.03, 18.0}, {0.06, 30.0}}},
             {"ramps & <tf>", {{0.015, 20.0}, {0.04, 10.0}}},
             {"full mesh", {{0.0, 33.0}}, false}}};
}

}  // namespace

TEST_F(Plot, SvgHasALinePerCurveAMarkerPerPointAndALegend) {
    const std::string svg = file("bench.svg");
    write_line_plot(svg, bench_like());
    const std::string s = read_text(svg);
    ASSERT_EQ(s.rfind("<svg", 0), 0u);
    EXPECT_NE(s.find("</svg>"), std::string::npos);
    EXPECT_EQ(count(s, "<polyline"), 3u);  // not the markers-only reference
    EXPECT_EQ(count(s, "<g "), count(s, "</g>"));  // every group closed, none closed twice
    EXPECT_NE(s.find("<g stroke=\"#e5e5e5\""), std::string::npos);  // the grid lines, in grid grey
    EXPECT_EQ(count(s, "class=\"marker\""), 4u + 3 + 2 + 1);
    EXPECT_EQ(count(s, "class=\"legend-marker\""), 4u);
    // Each series' markers in its own group, in order, each with its own colour and shape.
    std::vector<std::size_t> groups;
    for (std::size_t at = s.find("class=\"series-markers\""); at != std::string::npos;
         at = s.find("class=\"series-markers\"", at + 1))
        groups.push_back(at);
    ASSERT_EQ(groups.size(), 4u);
    const std::array<std::size_t, 4> points = {4, 3, 2, 1};
    const std::array<const char*, 4> elements = {"<circle", "<rect", "<polygon", "<polygon"};
    const std::array<const char*, 4> colours = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"};
    for (std::size_t i = 0; i < 4; ++i) {
        const std::string g = s.substr(groups[i], s.find("</g>", groups[i]) - groups[i]);
        EXPECT_EQ(count(g, "class=\"marker\""), points[i]) << i;
        EXPECT_EQ(count(g, elements[i]), points[i]) << i;
        EXPECT_EQ(count(g, colours[i]), points[i]) << i;
    }
    for (const char* name : {">uniform-range<", ">features<", ">ramps &amp; &lt;tf&gt;<", ">full mesh<",
                             ">frame time against image error<", ">image error (RMS)<", ">frame time (ms)<"})
        EXPECT_NE(s.find(name), std::string::npos) << name;
}

TEST_F(Plot, AxesEndAtMostOneRoundStepPastTheData) {
    const std::string svg = file("bench.svg");
    write_line_plot(svg, bench_like());
    const std::string s = read_text(svg);
    // The smallest round step (1, 2, 2.5, 5 x 10^k) spanning the data in at most 5: y, frame
    // time up to 37 -> 0..40 in tens; x, error up to 0.083 -> 0..0.1 in 0.02s.
    EXPECT_EQ(y_tick_labels(s), (std::vector<std::string>{"0", "10", "20", "30", "40"}));
    for (const char* tick : {">0.02<", ">0.04<", ">0.06<", ">0.08<", ">0.1<"}) EXPECT_NE(s.find(tick), std::string::npos) << tick;
    EXPECT_EQ(s.find(">0.12<"), std::string::npos);
    EXPECT_EQ(s.find(">60<"), std::string::npos);

    using V = std::vector<std::string>;
    const std::string p = file("ticks.svg");
    EXPECT_EQ(ticks_for(p, 0, 0.083), (V{"0", "0.02", "0.04", "0.06", "0.08", "0.1"}));
    EXPECT_EQ(ticks_for(p, 0, 0.1), (V{"0", "0.02", "0.04", "0.06", "0.08", "0.1"}));  // exactly nice stays
    EXPECT_EQ(ticks_for(p, 0, 1.05), (V{"0", "0.25", "0.5", "0.75", "1", "1.25"}));
    EXPECT_EQ(ticks_for(p, 0, 2.2), (V{"0", "0.5", "1", "1.5", "2", "2.5"}));
    EXPECT_EQ(ticks_for(p, 0, 4.1), (V{"0", "1", "2", "3", "4", "5"}));
    EXPECT_EQ(ticks_for(p, 0, 640), (V{"0", "200", "400", "600", "800"}));
    EXPECT_EQ(ticks_for(p, 0, 0.594), (V{"0", "0.2", "0.4", "0.6"}));
    EXPECT_EQ(ticks_for(p, 0.5, 7e-3), (V{"0", "0.1", "0.2", "0.3", "0.4", "0.5"}));  // y_min the larger
    EXPECT_EQ(ticks_for(p, 0, 0), (V{"0", "0.2", "0.4", "0.6", "0.8", "1"}));  // all zero: 0..1
    // Below zero the axis extends by whole steps from the data minimum.
    EXPECT_EQ(ticks_for(p, -0.3, 2), (V{"-0.5", "0", "0.5", "1", "1.5", "2"}));
    EXPECT_EQ(ticks_for(p, -0.083, -0.01), (V{"-0.1", "-0.08", "-0.06", "-0.04", "-0.02", "0"}));
}

TEST_F(Plot, NonFinitePointsAreSkipped) {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
    const std::string svg = file("gaps.svg");
    write_line_plot(svg, {"t", "x", "y", {{"a", {{0.0, 1.0}, {nan, 2.0}, {1.0, inf}, {2.0, 3.0}, {-inf, 1.0}}}}});
    const std::string s = read_text(svg);
    EXPECT_EQ(count(s, "class=\"marker\""), 2u);
    EXPECT_EQ(count(s, "<polyline"), 1u);
    EXPECT_EQ(s.find("nan"), std::string::npos);
    EXPECT_EQ(s.find("inf"), std::string::npos);
    EXPECT_EQ(y_tick_labels(s), (std::vector<std::string>{"0", "1", "2", "3"}));
}

TEST_F(Plot, PngHasTheSvgsLayoutAndTheSeriesColours) {
    const std::string svg = file("bench.svg"), png = file("bench.png");
    write_line_plot(svg, bench_like());
    write_line_plot(png, bench_like());
    const std::string s = read_text(svg);

    std::ifstream in(png, std::ios::binary);
    std::array<unsigned char, 24> head{};
    in.read(reinterpret_cast<char*>(head.data()), head.size());
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(head.data()), 8), "\x89PNG\r\n\x1a\n");
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(head.data()) + 12, 4), "IHDR");
    const auto be32 = [&](int at) { return head[at] << 24 | head[at + 1] << 16 | head[at + 2] << 8 | head[at + 3]; };
    EXPECT_EQ(be32(16), 900);
    EXPECT_EQ(be32(20), 560);

    const Decoded d = read_png(png);
    ASSERT_EQ(d.width, 900);
    ASSERT_EQ(d.height, 560);
    EXPECT_EQ(d.at(0, 0), (std::array<int, 3>{255, 255, 255}));
    // The first point of series 0 (a circle) and 1 (a square), where the SVG puts them.
    const std::size_t g0 = s.find("class=\"series-markers\""), g1 = s.find("class=\"series-markers\"", g0 + 1);
    const double cx = attribute(s, g0, "cx"), cy = attribute(s, g0, "cy");
    const double sx = attribute(s, g1, "x") + attribute(s, g1, "width") / 2;
    const double sy = attribute(s, g1, "y") + attribute(s, g1, "height") / 2;
    ASSERT_TRUE(std::isfinite(cx) && std::isfinite(cy) && std::isfinite(sx) && std::isfinite(sy));
    EXPECT_EQ(d.at(int(cx), int(cy)), (std::array<int, 3>{31, 119, 180}));
    EXPECT_EQ(d.at(int(sx), int(sy)), (std::array<int, 3>{255, 127, 14}));
    // Series 2 (a triangle) and 3 (a diamond): the first marker's point, under its shape.
    const auto polygon = [&](std::size_t group) {
        const std::size_t at = s.find("points=\"", s.find("<polygon", group)) + 8;
        std::vector<double> v;
        std::istringstream points(s.substr(at, s.find('"', at) - at));
        for (std::string xy; points >> xy;) {
            v.push_back(std::stod(xy.substr(0, xy.find(','))));
            v.push_back(std::stod(xy.substr(xy.find(',') + 1)));
        }
        return v;
    };
    const std::size_t g2 = s.find("class=\"series-markers\"", g1 + 1), g3 = s.find("class=\"series-markers\"", g2 + 1);
    const std::vector<double> tri = polygon(g2), dia = polygon(g3);  // apex first, then clockwise
    ASSERT_EQ(tri.size(), 6u);
    ASSERT_EQ(dia.size(), 8u);
    const double tr = (tri[3] - tri[1]) / 2, dr = dia[2] - dia[0];
    // (left of the point and below it: the series' line leaves the point to the right)
    EXPECT_EQ(d.at(int(tri[0] - 0.3 * tr), int(tri[1] + 1.8 * tr)), (std::array<int, 3>{44, 160, 44}));
    EXPECT_EQ(d.at(int(dia[0]), int(dia[1] + dr)), (std::array<int, 3>{214, 39, 40}));
    // Every series' colour is drawn somewhere (curve, markers or legend).
    const std::array<std::array<int, 3>, 4> colours = {{{31, 119, 180}, {255, 127, 14}, {44, 160, 44}, {214, 39, 40}}};
    for (const auto& c : colours) {
        bool found = false;
        for (int y = 0; y < d.height && !found; ++y)
            for (int x = 0; x < d.width && !found; ++x) found = d.at(x, y) == c;
        EXPECT_TRUE(found) << c[0] << "," << c[1] << "," << c[2];
    }
}

TEST_F(Plot, TheLegendHoldsItsRowsWithEqualMarginsAboveAndBelow) {
    // Four series: rows of 24 pixels and 8 above and below them, so the box is 112 high and
    // the first entry's marker sits 20 below its top, the last 20 above its bottom.
    const std::string svg = file("legend.svg");
    write_line_plot(svg, bench_like());
    const std::string s = read_text(svg);
    const std::size_t box = s.rfind("<rect", s.find("class=\"legend\""));
    const double top = attribute(s, box, "y"), height = attribute(s, box, "height");
    EXPECT_EQ(height, 112.0);
    const std::size_t first = s.find("class=\"legend-marker\"");
    EXPECT_EQ(attribute(s, first, "cy") - top, 20.0);  // series 0: a circle
}

TEST_F(Plot, TenSeriesTakeTableausTenColoursInOrder) {
    // Tableau 10 (matplotlib's tab10), published values, then the colours repeat with the next
    // shape.
    LinePlot p{"t", "x", "y", {}};
    for (int i = 0; i < 11; ++i) p.series.push_back({"s" + std::to_string(i), {{double(i), double(i)}}});
    const std::string svg = file("ten.svg");
    write_line_plot(svg, p);
    const std::string s = read_text(svg);
    const std::array<const char*, 11> tab10 = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                                               "#e377c2", "#7f7f7f", "#bcbd22", "#17becf", "#1f77b4"};
    std::size_t at = 0;
    for (std::size_t i = 0; i < tab10.size(); ++i) {
        at = s.find("class=\"series-markers\"", at + 1);
        ASSERT_NE(at, std::string::npos) << i;
        const std::string g = s.substr(at, s.find("</g>", at) - at);
        EXPECT_NE(g.find(std::string("fill=\"") + tab10[i] + "\""), std::string::npos) << i << ": " << g;
    }
}

TEST_F(Plot, ExtensionIsCaseInsensitive) {
    write_line_plot(file("a.PNG"), bench_like());
    write_line_plot(file("b.Svg"), bench_like());
    EXPECT_EQ(read_png(file("a.PNG")).width, 900);
    EXPECT_NE(read_text(file("b.Svg")).find("<svg"), std::string::npos);
}

TEST_F(Plot, AnotherExtensionThrowsAndWritesNothing) {
    for (const char* name : {"plot.gif", "plot", "plot.svg.txt"}) {
        const std::string path = file(name);
        const std::string message = error_of([&] { write_line_plot(path, bench_like()); });
        EXPECT_NE(message.find(path), std::string::npos) << message;
        EXPECT_NE(message.find(".svg or .png"), std::string::npos) << message;
    }
    EXPECT_TRUE(fs::is_empty(dir));
}

TEST_F(Plot, EmptyPlotsAndLongNamesStillDraw) {
    write_line_plot(file("empty.svg"), {});
    write_line_plot(file("empty.png"), {});
    EXPECT_EQ(count(read_text(file("empty.svg")), "<polyline"), 0u);
    EXPECT_EQ(read_png(file("empty.png")).height, 560);
    const std::string name(60, 'n');
    write_line_plot(file("long.svg"), {"", "", "", {{name, {{1, 1}, {2, 2}}}, {"empty", {}}}});
    const std::string s = read_text(file("long.svg"));
    EXPECT_EQ(s.find(name), std::string::npos);
    EXPECT_NE(s.find(">" + std::string(21, 'n') + "...<"), std::string::npos);  // cut to 24 characters
    EXPECT_EQ(count(s, "class=\"legend-marker\""), 2u);
}

TEST(PlotCanvas, TextWidthAndMarkers) {
    EXPECT_EQ(Canvas::text_width("", 2), 0);
    EXPECT_EQ(Canvas::text_width("a", 1), 5);
    EXPECT_EQ(Canvas::text_width("0.02", 2), (4 * 6 - 1) * 2);
    Canvas c(40, 20);
    c.marker(10, 10, 9, MarkerShape::diamond, {1, 2, 3});
    const auto at = [&](int x, int y) {
        const auto d = c.data();
        const std::size_t i = (std::size_t(y) * 40 + x) * 3;
        return std::array<int, 3>{d[i], d[i + 1], d[i + 2]};
    };
    EXPECT_EQ(at(10, 10), (std::array<int, 3>{1, 2, 3}));
    EXPECT_EQ(at(6, 6), (std::array<int, 3>{255, 255, 255}));  // outside the diamond, inside its box
    c.text(20, 2, "Ab", 1, {0, 0, 0});
    int inked = 0;
    for (int y = 0; y < 20; ++y)
        for (int x = 20; x < 40; ++x) inked += at(x, y)[0] == 0;
    EXPECT_GT(inked, 20);
}

TEST(PlotCanvas, ALineIsItsWidthAboutItsCentre) {
    // A horizontal line at y = 10.9 from x = 4 to 14, 4 pixels thick: the square brush spans
    // y in [8.9, 12.9) and x in [2, 16), so rows 8 to 12 and columns 2 to 15 are inked (the
    // pixels the span meets), none beyond.
    Canvas c(20, 20);
    c.line(4, 10.9, 14, 10.9, 4, {9, 8, 7});
    const auto inked = [&](int x, int y) { return c.data()[(std::size_t(y) * 20 + x) * 3] == 9; };
    for (int y = 0; y < 20; ++y) EXPECT_EQ(inked(10, y), y >= 8 && y <= 12) << y;
    for (int x = 0; x < 20; ++x) EXPECT_EQ(inked(x, 10), x >= 2 && x <= 15) << x;
}
