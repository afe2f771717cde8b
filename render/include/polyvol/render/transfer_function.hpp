// SPDX-License-Identifier: MIT
#pragma once
/// A piecewise-linear transfer function over one scalar field: colour (linear RGB, 0..1) and
/// extinction (opacity per unit length), each with its own sparse, sorted control points.
/// Between control points both are linear in the value; beyond the first and last control
/// point each stays at its end value.
///
/// Units. Extinction sigma is in 1 / (grid coordinate length): a ray through a length d of
/// constant value keeps exp(-sigma d) of the light behind it. Files give opacity as "alpha":
/// the opacity reached over `opacity_unit_length` grid units of constant value, so
/// sigma = -ln(1 - alpha) / opacity_unit_length (alpha = 1 is taken as 1 - 1e-9). The
/// extinction, not alpha, is what is interpolated between control points.
///
/// polyvol's own JSON format ("polyvol transfer function", read by read_transfer_function):
///
///   {
///     "field": "density",               // vertex or cell field it colours (optional)
///     "opacity_unit_length": 1.0,       // grid units over which "alpha" is reached
///     "color":   [ {"value": 0.19, "rgb": [0.1, 0.3, 1.0]}, ... ],   // >= 1 point
///     "opacity": [ {"value": 0.19, "alpha": 0.2}, ... ]              // >= 1 point
///   }
///
/// An opacity point may give "extinction" (per grid unit) instead of "alpha". Values must
/// be finite and strictly increasing within each list; rgb and alpha in [0, 1].
///
/// ParaView's exported colour map JSON is read too: an array of (or one) object with
/// "RGBPoints": [x, r, g, b, ...] and optionally "Points": [x, alpha, midpoint, sharpness,
/// ...] (its opacity curve; without it the opacity is 0). ParaView's midpoint and sharpness
/// are not modelled: the curve is taken as linear between its points, and a note says so
/// when any point is not the linear default (0.5, 0).
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace polyvol {

struct ColorPoint {
    double value = 0.0;
    glm::dvec3 rgb{0.0};
};

struct OpacityPoint {
    double value = 0.0;
    double extinction = 0.0;  ///< per grid unit length
};

struct TransferFunctionReadOptions {
    /// Used when the file does not name its field (ParaView's maps never do).
    std::string field;
    /// ParaView's scalar opacity unit distance, for "Points" alphas (grid units).
    double opacity_unit_length = 1.0;
};

class TransferFunction {
public:
    TransferFunction() = default;
    /// Sorts nothing: points must be strictly increasing. Throws polyvol::Error otherwise.
    TransferFunction(std::string field, std::vector<ColorPoint> color,
                     std::vector<OpacityPoint> opacity);

    const std::string& field() const { return field_; }
    void set_field(std::string f) { field_ = std::move(f); }
    const std::vector<ColorPoint>& color_points() const { return color_; }
    const std::vector<OpacityPoint>& opacity_points() const { return opacity_; }
    /// Things the reader approximated (ParaView midpoint/sharpness); empty when exact.
    const std::vector<std::string>& notes() const { return notes_; }
    void add_note(std::string n) { notes_.push_back(std::move(n)); }

    glm::dvec3 rgb_at(double s) const;
    double extinction_at(double s) const;

    /// The union of colour and opacity control-point values, ascending, without repeats:
    /// between two consecutive knots both colour and extinction are linear in the value.
    const std::vector<double>& knots() const { return knot_value_; }
    const std::vector<double>& knot_extinction() const { return knot_sigma_; }
    const std::vector<glm::dvec3>& knot_rgb() const { return knot_rgb_; }
    /// 1 / (knots[i] - knots[i - 1]) for i >= 1 (entry 0 is 0).
    const std::vector<double>& knot_inverse_width() const { return knot_inv_width_; }
    /// The number of knots <= s (0 below the first knot, knots().size() from the last on),
    /// by a uniform lookup table and a short scan: the hot path of segment integration.
    std::size_t interval_of(double s) const {
        const std::size_t n = knot_value_.size();
        if (!(s >= knot_value_[0])) return 0;
        if (s >= knot_value_[n - 1]) return n;
        const double u = (s - knot_value_[0]) * lookup_scale_;
        std::size_t i = lookup_[static_cast<std::size_t>(u)];
        while (knot_value_[i] <= s) ++i;
        return i;
    }
    /// True when the extinction is zero everywhere in [lo, hi] (any order).
    bool transparent_between(double lo, double hi) const;

private:
    void build();

    std::string field_;
    std::vector<ColorPoint> color_;
    std::vector<OpacityPoint> opacity_;
    std::vector<std::string> notes_;
    std::vector<double> knot_value_;
    std::vector<double> knot_sigma_;
    std::vector<glm::dvec3> knot_rgb_;
    std::vector<double> knot_inv_width_;
    std::vector<std::uint32_t> lookup_;  // per uniform bin of the knot range: knots <= its start
    double lookup_scale_ = 0.0;
};

/// Parses polyvol's JSON or ParaView's colour map JSON (told apart by "RGBPoints").
/// `source` names the text in errors (a file name). Throws polyvol::Error.
TransferFunction parse_transfer_function(std::string_view json_text, const std::string& source,
                                         const TransferFunctionReadOptions& options = {});
TransferFunction read_transfer_function(const std::string& path,
                                        const TransferFunctionReadOptions& options = {});
/// polyvol's JSON for `tf` (alpha given per 1 grid unit, i.e. opacity_unit_length 1).
std::string transfer_function_json(const TransferFunction& tf);

/// Every control-point value of the colour and opacity curves, ascending, without repeats:
/// what the decimation's transfer-function bucket strategy places its boundaries at.
std::vector<double> control_point_values(const TransferFunction& tf);

}  // namespace polyvol
