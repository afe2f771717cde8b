// SPDX-License-Identifier: MIT
#include "histogram_plot.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "plot_canvas.hpp"
#include "polyvol/convert/file_io.hpp"
#include "polyvol/render/image_io.hpp"

namespace polyvol::cli {

namespace {

constexpr int width = 800, height = 400;
constexpr int left = 60, right = 20, top = 40, bottom = 50;
constexpr int plot_w = width - left - right, plot_h = height - top - bottom;

struct Layout {
    const Histogram& h;
    double ymax;
    double x_of_bin(double b) const { return left + b / histogram_bins * plot_w; }  // b in bins
    double x_of_value(double v) const {
        const double span = h.max - h.min;
        return span > 0 ? x_of_bin((v - h.min) / span * histogram_bins) : double(left);
    }
    double y_of(double count) const { return top + plot_h * (1.0 - std::min(count, ymax) / ymax); }
};

Layout layout(const Histogram& h) {
    const double m = *std::max_element(h.smoothed.begin(), h.smoothed.end());
    return {h, m > 0 ? m * 1.15 : 1.0};
}

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v);
    return buf;
}

using Curve = std::span<const std::pair<double, double>>;

void write_svg(const std::string& path, const Histogram& h, std::span<const double> boundaries,
               const std::string& title, Curve curve) {
    const Layout L = layout(h);
    std::string s;
    auto add = [&](const std::string& x) { s += x; s += '\n'; };
    add("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(width) + "\" height=\"" +
        std::to_string(height) + "\" font-family=\"sans-serif\" font-size=\"12\">");
    add("<rect width=\"100%\" height=\"100%\" fill=\"white\"/>");
    for (int i = 0; i < histogram_bins; ++i) {
        if (h.raw[i] <= 0) continue;
        const double y = L.y_of(h.raw[i]);
        add("<rect x=\"" + number(L.x_of_bin(i)) + "\" y=\"" + number(y) + "\" width=\"" +
            number(double(plot_w) / histogram_bins) + "\" height=\"" + number(top + plot_h - y) +
            "\" fill=\"#bbbbbb\"/>");
        if (h.raw[i] > L.ymax)
            add("<text x=\"" + number(L.x_of_bin(i + 0.5)) + "\" y=\"" + number(top - 4) +
                "\" text-anchor=\"middle\" fill=\"#777777\">" + number(h.raw[i]) + "</text>");
    }
    std::string pts;
    for (int i = 0; i < histogram_bins; ++i)
        pts += number(L.x_of_bin(i + 0.5)) + "," + number(L.y_of(h.smoothed[i])) + " ";
    add("<polyline fill=\"none\" stroke=\"#1f4fd0\" stroke-width=\"2\" points=\"" + pts + "\"/>");
    if (!curve.empty()) {
        std::string cp;
        for (auto [v, y] : curve)
            cp += number(std::clamp(L.x_of_value(v), double(left), double(left + plot_w))) + "," +
                  number(top + plot_h * (1.0 - std::clamp(y, 0.0, 1.0))) + " ";
        add("<polyline fill=\"none\" stroke=\"#20a040\" stroke-width=\"2\" points=\"" + cp + "\"/>");
    }
    for (double b : boundaries) {
        const double x = L.x_of_value(b);
        if (x < left || x > left + plot_w) continue;
        add("<line x1=\"" + number(x) + "\" y1=\"" + number(top) + "\" x2=\"" + number(x) + "\" y2=\"" +
            number(top + plot_h) + "\" stroke=\"#d02020\" stroke-width=\"1\"/>");
    }
    add("<rect x=\"" + std::to_string(left) + "\" y=\"" + std::to_string(top) + "\" width=\"" +
        std::to_string(plot_w) + "\" height=\"" + std::to_string(plot_h) + "\" fill=\"none\" stroke=\"black\"/>");
    add("<text x=\"" + std::to_string(left) + "\" y=\"" + std::to_string(top + plot_h + 18) + "\">" + number(h.min) +
        "</text>");
    add("<text x=\"" + std::to_string(left + plot_w) + "\" y=\"" + std::to_string(top + plot_h + 18) +
        "\" text-anchor=\"end\">" + number(h.max) + "</text>");
    add("<text x=\"" + std::to_string(width / 2) + "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">" + title +
        " (" + std::to_string(boundaries.size()) + " boundaries)</text>");
    add("<text x=\"" + std::to_string(width / 2) + "\" y=\"" + std::to_string(height - 10) +
        "\" text-anchor=\"middle\" fill=\"#555555\">grey: raw 256 bins; blue: smoothed (sigma 2.82 bins); red: "
        "bucket boundaries" + std::string(curve.empty() ? "" : "; green: transfer-function opacity") + "</text>");
    add("</svg>");
    write_file_atomically(path, [&](std::FILE* f) {
        if (std::fwrite(s.data(), 1, s.size(), f) != s.size()) throw Error("write failed", path);
    });
}

void write_png_plot(const std::string& path, const Histogram& h, std::span<const double> boundaries, Curve curve) {
    const Layout L = layout(h);
    Canvas c(width, height);
    for (int i = 0; i < histogram_bins; ++i)
        if (h.raw[i] > 0) c.fill(L.x_of_bin(i), L.y_of(h.raw[i]), L.x_of_bin(i + 1), top + plot_h, {187, 187, 187});
    for (int i = 0; i + 1 < histogram_bins; ++i)
        c.line(L.x_of_bin(i + 0.5), L.y_of(h.smoothed[i]), L.x_of_bin(i + 1.5), L.y_of(h.smoothed[i + 1]), 2.0,
               {31, 79, 208});
    for (double b : boundaries) {
        const double x = L.x_of_value(b);
        if (x >= left && x <= left + plot_w) c.line(x, top, x, top + plot_h, 1.0, {208, 32, 32});
    }
    auto curve_x = [&](double v) { return std::clamp(L.x_of_value(v), double(left), double(left + plot_w)); };
    auto curve_y = [&](double y) { return top + plot_h * (1.0 - std::clamp(y, 0.0, 1.0)); };
    for (std::size_t i = 0; i + 1 < curve.size(); ++i)
        c.line(curve_x(curve[i].first), curve_y(curve[i].second), curve_x(curve[i + 1].first),
               curve_y(curve[i + 1].second), 2.0, {32, 160, 64});
    c.line(left, top, left + plot_w, top, 1, {0, 0, 0});
    c.line(left, top + plot_h, left + plot_w, top + plot_h, 1, {0, 0, 0});
    c.line(left, top, left, top + plot_h, 1, {0, 0, 0});
    c.line(left + plot_w, top, left + plot_w, top + plot_h, 1, {0, 0, 0});
    c.text(left, top + plot_h + 10, number(h.min), 2, {0, 0, 0});
    const std::string hi = number(h.max);
    c.text(left + plot_w - Canvas::text_width(hi, 2), top + plot_h + 10, hi, 2, {0, 0, 0});
    write_png(path, width, height, 3, c.data());
}

}  // namespace

void write_histogram_plot(const std::string& path, const Histogram& h, std::span<const double> boundaries,
                          const std::string& title, Curve curve) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return char(std::tolower(ch)); });
    if (ext == ".svg") write_svg(path, h, boundaries, title, curve);
    else if (ext == ".png") write_png_plot(path, h, boundaries, curve);
    else throw Error("--plot: the file must end in .png or .svg", path);
}

}  // namespace polyvol::cli
