// SPDX-License-Identifier: MIT
#include "polyvol/render/transfer_function.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "polyvol/mesh/error.hpp"

namespace polyvol {

namespace {

constexpr double max_alpha = 1.0 - 1e-9;

double alpha_to_extinction(double alpha, double unit_length) {
    return -std::log1p(-std::min(alpha, max_alpha)) / unit_length;
}

template <class P>
glm::dvec3 lerp_rgb(const std::vector<P>& pts, double s) {
    if (s <= pts.front().value) return pts.front().rgb;
    if (s >= pts.back().value) return pts.back().rgb;
    auto it = std::upper_bound(pts.begin(), pts.end(), s,
                               [](double v, const P& p) { return v < p.value; });
    const P& b = *it;
    const P& a = *(it - 1);
    const double t = (s - a.value) / (b.value - a.value);
    return a.rgb + (b.rgb - a.rgb) * t;
}

double lerp_sigma(const std::vector<OpacityPoint>& pts, double s) {
    if (s <= pts.front().value) return pts.front().extinction;
    if (s >= pts.back().value) return pts.back().extinction;
    auto it = std::upper_bound(pts.begin(), pts.end(), s,
                               [](double v, const OpacityPoint& p) { return v < p.value; });
    const OpacityPoint& b = *it;
    const OpacityPoint& a = *(it - 1);
    const double t = (s - a.value) / (b.value - a.value);
    return a.extinction + (b.extinction - a.extinction) * t;
}

double number(const nlohmann::json& j, const char* key, const std::string& source,
              const std::string& where) {
    if (!j.contains(key) || !j[key].is_number())
        throw Error(where + ": needs a number \"" + key + "\"", source);
    const double v = j[key].get<double>();
    if (!std::isfinite(v)) throw Error(where + ": \"" + key + "\" is not finite", source);
    return v;
}

TransferFunction parse_polyvol(const nlohmann::json& j, const std::string& source,
                               const TransferFunctionReadOptions& options) {
    std::string field = options.field;
    if (j.contains("field")) {
        if (!j["field"].is_string()) throw Error("\"field\" must be a string", source);
        field = j["field"].get<std::string>();
    }
    double unit = 1.0;
    if (j.contains("opacity_unit_length")) unit = number(j, "opacity_unit_length", source, "transfer function");
    if (!(unit > 0.0)) throw Error("\"opacity_unit_length\" must be positive", source);
    if (!j.contains("color") || !j["color"].is_array() || j["color"].empty())
        throw Error("needs a non-empty array \"color\"", source);
    if (!j.contains("opacity") || !j["opacity"].is_array() || j["opacity"].empty())
        throw Error("needs a non-empty array \"opacity\"", source);
    std::vector<ColorPoint> color;
    for (std::size_t i = 0; i < j["color"].size(); ++i) {
        const auto& p = j["color"][i];
        const std::string where = "color[" + std::to_string(i) + "]";
        ColorPoint c;
        c.value = number(p, "value", source, where);
        if (!p.contains("rgb") || !p["rgb"].is_array() || p["rgb"].size() != 3)
            throw Error(where + ": needs \"rgb\": [r, g, b]", source);
        for (int k = 0; k < 3; ++k) {
            if (!p["rgb"][k].is_number()) throw Error(where + ": rgb must be numbers", source);
            c.rgb[k] = p["rgb"][k].get<double>();
        }
        color.push_back(c);
    }
    std::vector<OpacityPoint> opacity;
    for (std::size_t i = 0; i < j["opacity"].size(); ++i) {
        const auto& p = j["opacity"][i];
        const std::string where = "opacity[" + std::to_string(i) + "]";
        OpacityPoint o;
        o.value = number(p, "value", source, where);
        if (p.contains("extinction")) {
            o.extinction = number(p, "extinction", source, where);
            if (o.extinction < 0.0) throw Error(where + ": extinction must not be negative", source);
        } else {
            const double a = number(p, "alpha", source, where);
            if (a < 0.0 || a > 1.0) throw Error(where + ": alpha must be in [0, 1]", source);
            o.extinction = alpha_to_extinction(a, unit);
        }
        opacity.push_back(o);
    }
    try {
        return TransferFunction(field, std::move(color), std::move(opacity));
    } catch (const Error& e) {
        throw Error(e.message(), source);
    }
}

TransferFunction parse_paraview(const nlohmann::json& j, const std::string& source,
                                const TransferFunctionReadOptions& options) {
    const auto& rgb = j["RGBPoints"];
    if (!rgb.is_array() || rgb.empty() || rgb.size() % 4 != 0)
        throw Error("\"RGBPoints\" must be a non-empty array of x, r, g, b quadruples", source);
    std::vector<ColorPoint> color;
    for (std::size_t i = 0; i < rgb.size(); i += 4) {
        ColorPoint c;
        for (std::size_t k = 0; k < 4; ++k)
            if (!rgb[i + k].is_number()) throw Error("\"RGBPoints\" must hold numbers", source);
        c.value = rgb[i].get<double>();
        c.rgb = {rgb[i + 1].get<double>(), rgb[i + 2].get<double>(), rgb[i + 3].get<double>()};
        color.push_back(c);
    }
    std::vector<OpacityPoint> opacity;
    std::vector<std::string> notes;
    if (j.contains("Points")) {
        const auto& pts = j["Points"];
        if (!pts.is_array() || pts.empty() || pts.size() % 4 != 0)
            throw Error("\"Points\" must be an array of x, alpha, midpoint, sharpness quadruples", source);
        bool approximated = false;
        for (std::size_t i = 0; i < pts.size(); i += 4) {
            for (std::size_t k = 0; k < 4; ++k)
                if (!pts[i + k].is_number()) throw Error("\"Points\" must hold numbers", source);
            const double a = pts[i + 1].get<double>();
            if (a < 0.0 || a > 1.0) throw Error("\"Points\": alpha must be in [0, 1]", source);
            opacity.push_back({pts[i].get<double>(), alpha_to_extinction(a, options.opacity_unit_length)});
            if (pts[i + 2].get<double>() != 0.5 || pts[i + 3].get<double>() != 0.0) approximated = true;
        }
        if (approximated)
            notes.push_back("ParaView opacity midpoint/sharpness ignored: opacity is linear between points");
    } else {
        opacity.push_back({color.front().value, 0.0});
        notes.push_back("ParaView map without \"Points\": opacity is zero");
    }
    try {
        TransferFunction tf(options.field, std::move(color), std::move(opacity));
        for (auto& n : notes) tf.add_note(std::move(n));
        return tf;
    } catch (const Error& e) {
        throw Error(e.message(), source);
    }
}

}  // namespace

TransferFunction::TransferFunction(std::string field, std::vector<ColorPoint> color,
                                   std::vector<OpacityPoint> opacity)
    : field_(std::move(field)), color_(std::move(color)), opacity_(std::move(opacity)) {
    if (color_.empty()) throw Error("transfer function needs at least one colour point");
    if (opacity_.empty()) throw Error("transfer function needs at least one opacity point");
    for (std::size_t i = 0; i < color_.size(); ++i) {
        const auto& c = color_[i];
        if (!std::isfinite(c.value)) throw Error("colour point " + std::to_string(i) + ": value not finite");
        for (int k = 0; k < 3; ++k)
            if (!(c.rgb[k] >= 0.0 && c.rgb[k] <= 1.0))
                throw Error("colour point " + std::to_string(i) + ": rgb must be in [0, 1]");
        if (i > 0 && !(c.value > color_[i - 1].value))
            throw Error("colour point " + std::to_string(i) + ": values must increase");
    }
    for (std::size_t i = 0; i < opacity_.size(); ++i) {
        const auto& o = opacity_[i];
        if (!std::isfinite(o.value)) throw Error("opacity point " + std::to_string(i) + ": value not finite");
        if (!(o.extinction >= 0.0) || !std::isfinite(o.extinction))
            throw Error("opacity point " + std::to_string(i) + ": extinction must be finite and >= 0");
        if (i > 0 && !(o.value > opacity_[i - 1].value))
            throw Error("opacity point " + std::to_string(i) + ": values must increase");
    }
    build();
}

void TransferFunction::build() {
    knot_value_.clear();
    for (const auto& c : color_) knot_value_.push_back(c.value);
    for (const auto& o : opacity_) knot_value_.push_back(o.value);
    std::sort(knot_value_.begin(), knot_value_.end());
    knot_value_.erase(std::unique(knot_value_.begin(), knot_value_.end()), knot_value_.end());
    knot_sigma_.resize(knot_value_.size());
    knot_rgb_.resize(knot_value_.size());
    for (std::size_t i = 0; i < knot_value_.size(); ++i) {
        knot_sigma_[i] = extinction_at(knot_value_[i]);
        knot_rgb_[i] = rgb_at(knot_value_[i]);
    }
    knot_inv_width_.assign(knot_value_.size(), 0.0);
    for (std::size_t i = 1; i < knot_value_.size(); ++i) knot_inv_width_[i] = 1.0 / (knot_value_[i] - knot_value_[i - 1]);
    // interval_of: bin b covers [k0 + b / scale, k0 + (b + 1) / scale); it stores the number
    // of knots <= its start, which never passes the knot that ends the bin's first interval.
    constexpr std::size_t bins = 1024;
    const double lo = knot_value_.front(), hi = knot_value_.back();
    lookup_.assign(bins + 1, 0);
    lookup_scale_ = hi > lo ? static_cast<double>(bins) / (hi - lo) : 0.0;
    for (std::size_t b = 0; b <= bins; ++b) {
        const double start = lo + static_cast<double>(b) / static_cast<double>(bins) * (hi - lo);
        std::size_t i = 0;
        while (i < knot_value_.size() && knot_value_[i] <= start) ++i;
        // Rounding of `start` against (s - lo) * scale: step back one so the scan never
        // starts past s.
        lookup_[b] = static_cast<std::uint32_t>(i > 0 ? i - 1 : 0);
    }
}

glm::dvec3 TransferFunction::rgb_at(double s) const { return lerp_rgb(color_, s); }
double TransferFunction::extinction_at(double s) const { return lerp_sigma(opacity_, s); }

bool TransferFunction::transparent_between(double lo, double hi) const {
    if (lo > hi) std::swap(lo, hi);
    if (extinction_at(lo) > 0.0 || extinction_at(hi) > 0.0) return false;
    for (const auto& o : opacity_)
        if (o.value > lo && o.value < hi && o.extinction > 0.0) return false;
    return true;
}

TransferFunction parse_transfer_function(std::string_view json_text, const std::string& source,
                                         const TransferFunctionReadOptions& options) {
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(json_text.begin(), json_text.end());
    } catch (const nlohmann::json::parse_error& e) {
        throw Error::at_byte(std::string("not valid JSON: ") + e.what(), source, e.byte);
    } catch (const nlohmann::json::exception& e) {
        // e.g. out_of_range 406: a number too large for a double
        throw Error(std::string("not valid JSON: ") + e.what(), source);
    }
    if (j.is_array()) {
        if (j.empty() || !j[0].is_object()) throw Error("expected a colour map object", source);
        j = j[0];
    }
    if (!j.is_object()) throw Error("expected a JSON object", source);
    try {
        if (j.contains("RGBPoints")) return parse_paraview(j, source, options);
        return parse_polyvol(j, source, options);
    } catch (const nlohmann::json::exception& e) {
        // A value of the wrong JSON type that the checks above did not foresee.
        throw Error(std::string("unexpected JSON: ") + e.what(), source);
    }
}

TransferFunction read_transfer_function(const std::string& path,
                                        const TransferFunctionReadOptions& options) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error("cannot open transfer function", path);
    std::ostringstream ss;
    ss << in.rdbuf();
    return parse_transfer_function(ss.str(), path, options);
}

std::string transfer_function_json(const TransferFunction& tf) {
    nlohmann::json j;
    j["field"] = tf.field();
    j["opacity_unit_length"] = 1.0;
    j["color"] = nlohmann::json::array();
    for (const auto& c : tf.color_points()) j["color"].push_back({{"value", c.value}, {"rgb", {c.rgb.x, c.rgb.y, c.rgb.z}}});
    j["opacity"] = nlohmann::json::array();
    for (const auto& o : tf.opacity_points()) j["opacity"].push_back({{"value", o.value}, {"extinction", o.extinction}});
    return j.dump(2);
}

std::vector<double> control_point_values(const TransferFunction& tf) { return tf.knots(); }

}  // namespace polyvol
