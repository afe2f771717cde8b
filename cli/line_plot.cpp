// SPDX-License-Identifier: MIT
#include "line_plot.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string_view>

#include "plot_canvas.hpp"
#include "polyvol/convert/file_io.hpp"
#include "polyvol/mesh/error.hpp"
#include "polyvol/render/image_io.hpp"

namespace polyvol::cli {

namespace {

constexpr int width = 900, height = 560;
/// Every text is the 5 x 7 font doubled in the PNG, and sans-serif of about that size in the SVG.
constexpr int text_scale = 2;
constexpr int text_height = Canvas::glyph_height * text_scale;
constexpr int svg_font_size = 9 * text_scale;
constexpr int margin = 16, tick_length = 5, tick_gap = 6;
constexpr double marker_size = 10, line_width = 2;
constexpr int legend_row = 24, legend_swatch = 32;
constexpr std::size_t legend_name_chars = 24;  // longer names are cut, so the plot keeps its width

/// Tableau's ten colours, told apart by hue on white; with four shapes a (colour, shape)
/// pair repeats only after 20 series.
constexpr std::array<Rgb, 10> palette = {{{31, 119, 180},
                                          {255, 127, 14},
                                          {44, 160, 44},
                                          {214, 39, 40},
                                          {148, 103, 189},
                                          {140, 86, 75},
                                          {227, 119, 194},
                                          {127, 127, 127},
                                          {188, 189, 34},
                                          {23, 190, 207}}};
constexpr std::array<MarkerShape, 4> shapes = {MarkerShape::circle, MarkerShape::square, MarkerShape::triangle,
                                               MarkerShape::diamond};
constexpr Rgb black{0, 0, 0}, white{255, 255, 255}, grid_grey{229, 229, 229}, legend_grey{153, 153, 153},
    label_grey{51, 51, 51};

struct Point {
    double x, y;
};

/// One axis in data units: [lo, hi], labelled at `ticks` (lo and hi among them).
struct Axis {
    double lo = 0, hi = 1;
    std::vector<double> ticks;
};

/// The smallest of 1, 2, 2.5, 5 x 10^k at or above v > 0, and the round step that splits
/// [0, it] into 5 parts (4 for 2 x 10^k, whose fifth, 0.4, is no round number).
struct NiceCeiling {
    double value, step;
};
NiceCeiling nice_ceiling(double v) {
    const double p = std::pow(10.0, std::floor(std::log10(v)));
    const double m = v / p * (1 - 1e-9);  // so 0.1 stays 0.1 through the rounding of log10 and the division
    if (m <= 1) return {p, 0.2 * p};
    if (m <= 2) return {2 * p, 0.5 * p};
    if (m <= 2.5) return {2.5 * p, 0.5 * p};
    if (m <= 5) return {5 * p, p};
    return {10 * p, 2 * p};
}

/// Always includes 0: whole steps of the smallest round step (1, 2, 2.5, 5 x 10^k) that
/// spans the data in at most 5, so the axis ends at most one step past the data.
Axis nice_axis(double min, double max) {
    min = std::min(min, 0.0);
    max = std::max(max, 0.0);
    if (max == min) max = 1;  // only zeros, or no data
    constexpr double slack = 1e-9;  // a quotient that is an integer but for rounding adds no step
    double step = nice_ceiling((max - min) / 5).value;
    const auto steps = [&] { return std::ceil(max / step - slack) - std::floor(min / step + slack); };
    while (steps() > 5) step = nice_ceiling(step * 1.01).value;  // the next round step up
    const long first = std::lround(std::floor(min / step + slack));
    const long last = std::lround(std::ceil(max / step - slack));
    Axis a;
    for (long k = first; k <= last; ++k) a.ticks.push_back(double(k) * step);
    a.lo = a.ticks.front();
    a.hi = a.ticks.back();
    return a;
}

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

/// The nearest pixel centre: a 1 px line there covers exactly one pixel column or row in the
/// PNG and is sharp in the SVG.
double crisp(double v) { return std::round(v - 0.5) + 0.5; }

enum class Anchor { start, middle, end };

/// A text by its top edge: `at.x` is its left end, centre or right end as `anchor` says.
struct Label {
    Point at;
    std::string text;
    Anchor anchor;
    Rgb colour;
    bool bold = false;
};

struct SeriesMarks {
    Rgb colour;
    MarkerShape shape;
    bool line;
    std::vector<Point> points;  // the finite ones, in pixels
};

struct LegendEntry {
    std::size_t series;
    double swatch_x0, swatch_x1, y;  // the sample line; its marker sits in the middle
};

/// Everything both writers draw, in pixels, so the SVG and the PNG show the same plot.
struct Layout {
    double plot_x0, plot_y0, plot_x1, plot_y1;  // the frame, on pixel centres
    std::vector<double> x_ticks, y_ticks;       // grid lines, on pixel centres
    std::vector<SeriesMarks> series;
    double legend_x0 = 0, legend_y0 = 0, legend_x1 = 0, legend_y1 = 0;
    std::vector<LegendEntry> legend;
    std::vector<Label> labels;
};

bool finite(const std::pair<double, double>& p) { return std::isfinite(p.first) && std::isfinite(p.second); }

Layout layout(const LinePlot& plot) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    double x_min = inf, x_max = -inf, y_min = inf, y_max = -inf;
    for (const PlotSeries& s : plot.series)
        for (const auto& p : s.points)
            if (finite(p)) {
                x_min = std::min(x_min, p.first);
                x_max = std::max(x_max, p.first);
                y_min = std::min(y_min, p.second);
                y_max = std::max(y_max, p.second);
            }
    if (x_min > x_max) x_min = x_max = y_min = y_max = 0;  // no finite point: the axes of [0, 1]
    const Axis ax = nice_axis(x_min, x_max), ay = nice_axis(y_min, y_max);

    Layout L;
    // Left: room for the widest y tick label. Right: the legend, as wide as its longest name.
    int widest_tick = 0;
    for (double t : ay.ticks) widest_tick = std::max(widest_tick, Canvas::text_width(number(t), text_scale));
    std::vector<std::string> names;
    int widest_name = 0;
    for (const PlotSeries& s : plot.series) {
        names.push_back(s.name.size() <= legend_name_chars ? s.name : s.name.substr(0, legend_name_chars - 3) + "...");
        widest_name = std::max(widest_name, Canvas::text_width(names.back(), text_scale));
    }
    L.plot_x0 = crisp(margin + widest_tick + tick_gap + tick_length);
    L.plot_y0 = crisp(margin + 3 * text_height + 6);  // below the title and the y axis label
    L.plot_y1 = crisp(height - margin - 2 * text_height - 2 * tick_gap - tick_length);
    if (plot.series.empty()) {
        L.plot_x1 = crisp(width - 2 * margin);
    } else {
        L.legend_x1 = crisp(width - margin);
        L.legend_x0 = crisp(L.legend_x1 - (12 + legend_swatch + 8 + widest_name + 12));
        L.legend_y0 = L.plot_y0;
        L.legend_y1 = crisp(L.legend_y0 + 16 + double(legend_row) * double(plot.series.size()));
        L.plot_x1 = crisp(L.legend_x0 - 2 * margin);
    }
    const auto px = [&](double x) { return L.plot_x0 + (x - ax.lo) / (ax.hi - ax.lo) * (L.plot_x1 - L.plot_x0); };
    const auto py = [&](double y) { return L.plot_y1 - (y - ay.lo) / (ay.hi - ay.lo) * (L.plot_y1 - L.plot_y0); };

    for (double t : ax.ticks) {
        L.x_ticks.push_back(crisp(px(t)));
        L.labels.push_back({{L.x_ticks.back(), L.plot_y1 + tick_length + tick_gap}, number(t), Anchor::middle, black});
    }
    for (double t : ay.ticks) {
        L.y_ticks.push_back(crisp(py(t)));
        L.labels.push_back({{L.plot_x0 - tick_length - tick_gap, L.y_ticks.back() - text_height / 2.0}, number(t),
                            Anchor::end, black});
    }
    for (std::size_t i = 0; i < plot.series.size(); ++i) {
        const PlotSeries& s = plot.series[i];
        SeriesMarks m{palette[i % palette.size()], shapes[i % shapes.size()], s.line, {}};
        for (const auto& p : s.points)
            if (finite(p)) m.points.push_back({px(p.first), py(p.second)});
        L.series.push_back(std::move(m));
        const double y = L.legend_y0 + 8 + legend_row * (double(i) + 0.5), x0 = L.legend_x0 + 12;
        L.legend.push_back({i, x0, x0 + legend_swatch, y});
        L.labels.push_back({{x0 + legend_swatch + 8, y - text_height / 2.0}, names[i], Anchor::start, black});
    }
    // The title over the plot, the y axis label above its axis (horizontal, so both formats
    // draw it alike), the x axis label under the tick labels.
    const double centre = (L.plot_x0 + L.plot_x1) / 2;
    L.labels.push_back({{centre, double(margin)}, plot.title, Anchor::middle, black, true});
    L.labels.push_back({{double(margin), L.plot_y0 - 10 - text_height}, plot.y_label, Anchor::start, label_grey});
    L.labels.push_back({{centre, L.plot_y1 + tick_length + 2 * tick_gap + text_height}, plot.x_label, Anchor::middle,
                        label_grey});
    return L;
}

std::string hex(Rgb c) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", c[0], c[1], c[2]);
    return buf;
}

std::string escaped(std::string_view s) {
    std::string out;
    for (char ch : s) {
        if (ch == '&') out += "&amp;";
        else if (ch == '<') out += "&lt;";
        else if (ch == '>') out += "&gt;";
        else if (ch == '"') out += "&quot;";
        else out += ch;
    }
    return out;
}

std::string svg_line(double x0, double y0, double x1, double y1) {
    return "<line x1=\"" + number(x0) + "\" y1=\"" + number(y0) + "\" x2=\"" + number(x1) + "\" y2=\"" + number(y1) +
           "\"/>";
}

std::string svg_marker(Point p, MarkerShape shape, Rgb c, const char* kind) {
    const double r = marker_size / 2;
    const std::string head = std::string(" class=\"") + kind + "\" fill=\"" + hex(c) + "\"";
    const auto xy = [](double x, double y) { return number(x) + "," + number(y); };
    switch (shape) {
    case MarkerShape::circle:
        return "<circle" + head + " cx=\"" + number(p.x) + "\" cy=\"" + number(p.y) + "\" r=\"" + number(r) + "\"/>";
    case MarkerShape::square:
        return "<rect" + head + " x=\"" + number(p.x - r) + "\" y=\"" + number(p.y - r) + "\" width=\"" +
               number(marker_size) + "\" height=\"" + number(marker_size) + "\"/>";
    case MarkerShape::triangle:
        return "<polygon" + head + " points=\"" + xy(p.x, p.y - r) + " " + xy(p.x + r, p.y + r) + " " +
               xy(p.x - r, p.y + r) + "\"/>";
    case MarkerShape::diamond:
        return "<polygon" + head + " points=\"" + xy(p.x, p.y - r) + " " + xy(p.x + r, p.y) + " " +
               xy(p.x, p.y + r) + " " + xy(p.x - r, p.y) + "\"/>";
    }
    return {};
}

void write_svg(const std::string& path, const Layout& L) {
    std::string s;
    const auto add = [&](const std::string& x) { s += x; s += '\n'; };
    const auto rect = [&](double x0, double y0, double x1, double y1, const std::string& attrs) {
        add("<rect x=\"" + number(x0) + "\" y=\"" + number(y0) + "\" width=\"" + number(x1 - x0) + "\" height=\"" +
            number(y1 - y0) + "\" " + attrs + "/>");
    };
    add("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width) + "\" height=\"" +
        std::to_string(height) + "\" viewBox=\"0 0 " + std::to_string(width) + " " + std::to_string(height) +
        "\" font-family=\"sans-serif\" font-size=\"" + std::to_string(svg_font_size) + "\">");
    add("<rect width=\"100%\" height=\"100%\" fill=\"white\"/>");
    add("<g stroke=\"" + hex(grid_grey) + "\" stroke-width=\"1\">");
    for (double x : L.x_ticks) add(svg_line(x, L.plot_y0, x, L.plot_y1));
    for (double y : L.y_ticks) add(svg_line(L.plot_x0, y, L.plot_x1, y));
    add("</g>");
    rect(L.plot_x0, L.plot_y0, L.plot_x1, L.plot_y1, "fill=\"none\" stroke=\"black\"");
    add("<g stroke=\"black\" stroke-width=\"1\">");
    for (double x : L.x_ticks) add(svg_line(x, L.plot_y1, x, L.plot_y1 + tick_length));
    for (double y : L.y_ticks) add(svg_line(L.plot_x0 - tick_length, y, L.plot_x0, y));
    add("</g>");
    // Every line under every marker, so no curve hides another's measurements.
    for (const SeriesMarks& m : L.series) {
        if (!m.line || m.points.size() < 2) continue;
        std::string pts;
        for (Point p : m.points) pts += number(p.x) + "," + number(p.y) + " ";
        pts.pop_back();
        add("<polyline fill=\"none\" stroke=\"" + hex(m.colour) + "\" stroke-width=\"" + number(line_width) +
            "\" stroke-linejoin=\"round\" points=\"" + pts + "\"/>");
    }
    for (const SeriesMarks& m : L.series) {
        add("<g class=\"series-markers\" stroke=\"white\" stroke-width=\"1\">");
        for (Point p : m.points) add(svg_marker(p, m.shape, m.colour, "marker"));
        add("</g>");
    }
    if (!L.legend.empty()) {
        rect(L.legend_x0, L.legend_y0, L.legend_x1, L.legend_y1,
             "class=\"legend\" fill=\"white\" stroke=\"" + hex(legend_grey) + "\"");
        for (const LegendEntry& e : L.legend) {
            const SeriesMarks& m = L.series[e.series];
            if (m.line)
                add("<line x1=\"" + number(e.swatch_x0) + "\" y1=\"" + number(e.y) + "\" x2=\"" + number(e.swatch_x1) +
                    "\" y2=\"" + number(e.y) + "\" stroke=\"" + hex(m.colour) + "\" stroke-width=\"" +
                    number(line_width) + "\"/>");
            add("<g stroke=\"white\" stroke-width=\"1\">" +
                svg_marker({(e.swatch_x0 + e.swatch_x1) / 2, e.y}, m.shape, m.colour, "legend-marker") + "</g>");
        }
    }
    for (const Label& l : L.labels) {
        if (l.text.empty()) continue;
        const char* anchor = l.anchor == Anchor::start ? "start" : l.anchor == Anchor::middle ? "middle" : "end";
        add("<text x=\"" + number(l.at.x) + "\" y=\"" + number(l.at.y + text_height) + "\" text-anchor=\"" + anchor +
            "\" fill=\"" + hex(l.colour) + "\"" + (l.bold ? " font-weight=\"bold\"" : "") + ">" + escaped(l.text) +
            "</text>");
    }
    add("</svg>");
    write_file_atomically(path, [&](std::FILE* f) {
        if (std::fwrite(s.data(), 1, s.size(), f) != s.size()) throw Error("write failed", path);
    });
}

void write_png_plot(const std::string& path, const Layout& L) {
    Canvas c(width, height);
    for (double x : L.x_ticks) c.line(x, L.plot_y0, x, L.plot_y1, 1, grid_grey);
    for (double y : L.y_ticks) c.line(L.plot_x0, y, L.plot_x1, y, 1, grid_grey);
    c.line(L.plot_x0, L.plot_y0, L.plot_x1, L.plot_y0, 1, black);
    c.line(L.plot_x0, L.plot_y1, L.plot_x1, L.plot_y1, 1, black);
    c.line(L.plot_x0, L.plot_y0, L.plot_x0, L.plot_y1, 1, black);
    c.line(L.plot_x1, L.plot_y0, L.plot_x1, L.plot_y1, 1, black);
    for (double x : L.x_ticks) c.line(x, L.plot_y1, x, L.plot_y1 + tick_length, 1, black);
    for (double y : L.y_ticks) c.line(L.plot_x0 - tick_length, y, L.plot_x0, y, 1, black);
    for (const SeriesMarks& m : L.series)
        if (m.line)
            for (std::size_t i = 0; i + 1 < m.points.size(); ++i)
                c.line(m.points[i].x, m.points[i].y, m.points[i + 1].x, m.points[i + 1].y, line_width, m.colour);
    // A white rim, as the SVG's stroke, keeps overlapping markers apart.
    const auto marker = [&](Point p, const SeriesMarks& m) {
        c.marker(p.x, p.y, marker_size + 2, m.shape, white);
        c.marker(p.x, p.y, marker_size, m.shape, m.colour);
    };
    for (const SeriesMarks& m : L.series)
        for (Point p : m.points) marker(p, m);
    if (!L.legend.empty()) {
        c.fill(L.legend_x0, L.legend_y0, L.legend_x1, L.legend_y1, white);
        c.line(L.legend_x0, L.legend_y0, L.legend_x1, L.legend_y0, 1, legend_grey);
        c.line(L.legend_x0, L.legend_y1, L.legend_x1, L.legend_y1, 1, legend_grey);
        c.line(L.legend_x0, L.legend_y0, L.legend_x0, L.legend_y1, 1, legend_grey);
        c.line(L.legend_x1, L.legend_y0, L.legend_x1, L.legend_y1, 1, legend_grey);
        for (const LegendEntry& e : L.legend) {
            const SeriesMarks& m = L.series[e.series];
            if (m.line) c.line(e.swatch_x0, e.y, e.swatch_x1, e.y, line_width, m.colour);
            marker({(e.swatch_x0 + e.swatch_x1) / 2, e.y}, m);
        }
    }
    for (const Label& l : L.labels) {
        const int w = Canvas::text_width(l.text, text_scale);
        const double x = l.anchor == Anchor::start ? l.at.x : l.anchor == Anchor::middle ? l.at.x - w / 2.0 : l.at.x - w;
        const int ix = int(std::lround(x)), iy = int(std::lround(l.at.y));
        c.text(ix, iy, l.text, text_scale, l.colour);
        if (l.bold) c.text(ix + 1, iy, l.text, text_scale, l.colour);
    }
    write_png(path, width, height, 3, c.data());
}

}  // namespace

void write_line_plot(const std::string& path, const LinePlot& plot) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
    if (ext != ".svg" && ext != ".png") throw Error("plot: the file must end in .svg or .png", path);
    const Layout L = layout(plot);
    if (ext == ".svg") write_svg(path, L);
    else write_png_plot(path, L);
}

}  // namespace polyvol::cli
