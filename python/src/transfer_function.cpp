// SPDX-License-Identifier: MIT
// polyvol.TransferFunction: from control points, from polyvol's or ParaView's JSON (text,
// dict or file), to polyvol's JSON.
#include "bindings.hpp"

namespace polyvol::python {

namespace {

/// polyvol's JSON of colour points [(value, (r, g, b)), ...] and opacity points
/// [(value, alpha), ...], parsed by the library so its checks and units apply.
TransferFunction from_points(py::handle color, py::handle opacity, const std::string& field, double unit) {
    nlohmann::json j;
    if (!field.empty()) j["field"] = field;
    j["opacity_unit_length"] = unit;
    j["color"] = nlohmann::json::array();
    j["opacity"] = nlohmann::json::array();
    for (auto p : color) {
        auto t = p.cast<py::sequence>();
        if (t.size() != 2) throw Error("color: each point is (value, (r, g, b))");
        auto rgb = t[1].cast<std::vector<double>>();
        if (rgb.size() != 3) throw Error("color: each point is (value, (r, g, b))");
        j["color"].push_back({{"value", t[0].cast<double>()}, {"rgb", rgb}});
    }
    for (auto p : opacity) {
        auto t = p.cast<py::sequence>();
        if (t.size() != 2) throw Error("opacity: each point is (value, alpha)");
        j["opacity"].push_back({{"value", t[0].cast<double>()}, {"alpha", t[1].cast<double>()}});
    }
    return parse_transfer_function(j.dump(), "TransferFunction");
}

TransferFunction from_json(py::handle text, const std::string& field, double unit) {
    TransferFunctionReadOptions o;
    o.field = field;
    o.opacity_unit_length = unit;
    const std::string s = py::isinstance<py::str>(text) ? text.cast<std::string>() : to_json(text).dump();
    return parse_transfer_function(s, "JSON", o);
}

}  // namespace

TransferFunction transfer_function_from(py::handle obj, const std::string& field) {
    if (py::isinstance<TransferFunction>(obj)) return obj.cast<TransferFunction>();
    if (py::isinstance<py::dict>(obj) || py::isinstance<py::list>(obj)) return from_json(obj, field, 1.0);
    TransferFunctionReadOptions o;
    o.field = field;
    return read_transfer_function(str_of(obj), o);
}

void bind_transfer_function(py::module_& m) {
    py::class_<TransferFunction>(m, "TransferFunction", R"doc(
A piecewise-linear transfer function over one field: colour (linear RGB 0..1) and extinction,
each with its own sorted control points; constant beyond the ends. Alpha is the opacity reached
over `opacity_unit_length` grid units of constant value.)doc")
        .def(py::init(&from_points), py::arg("color"), py::arg("opacity"), py::arg("field") = "",
             py::arg("opacity_unit_length") = 1.0,
             "From points: color [(value, (r, g, b)), ...], opacity [(value, alpha), ...], values strictly increasing.")
        .def_static("from_json", &from_json, py::arg("json"), py::arg("field") = "", py::arg("opacity_unit_length") = 1.0,
                    "From polyvol's JSON or ParaView's colour map JSON (RGBPoints, Points): text, or a parsed dict/list. "
                    "field and opacity_unit_length apply where the JSON does not say (ParaView's never does).")
        .def_static(
            "read",
            [](py::handle path, const std::string& field, double unit) {
                TransferFunctionReadOptions o;
                o.field = field;
                o.opacity_unit_length = unit;
                return read_transfer_function(str_of(path), o);
            },
            py::arg("path"), py::arg("field") = "", py::arg("opacity_unit_length") = 1.0,
            "From a JSON file (polyvol's or ParaView's).")
        .def("to_json", [](const TransferFunction& tf) { return transfer_function_json(tf); },
             "polyvol's JSON text (alpha per 1 grid unit).")
        .def_property("field", &TransferFunction::field, &TransferFunction::set_field, "The field it colours ('' = any).")
        .def_property_readonly(
            "color_points",
            [](const TransferFunction& tf) {
                py::list l;
                for (const auto& p : tf.color_points()) l.append(py::make_tuple(p.value, py::make_tuple(p.rgb.x, p.rgb.y, p.rgb.z)));
                return l;
            },
            "[(value, (r, g, b)), ...]")
        .def_property_readonly(
            "opacity_points",
            [](const TransferFunction& tf) {
                py::list l;
                for (const auto& p : tf.opacity_points()) l.append(py::make_tuple(p.value, p.extinction));
                return l;
            },
            "[(value, extinction per grid unit), ...]")
        .def_property_readonly("notes", &TransferFunction::notes, "What a reader approximated (ParaView midpoints).")
        .def("rgb", [](const TransferFunction& tf, double v) { auto c = tf.rgb_at(v); return py::make_tuple(c.x, c.y, c.z); },
             py::arg("value"), "Colour at a value.")
        .def("extinction", &TransferFunction::extinction_at, py::arg("value"), "Extinction per grid unit at a value.")
        .def("__repr__", [](const TransferFunction& tf) {
            return "<polyvol.TransferFunction field='" + tf.field() + "', " + std::to_string(tf.color_points().size()) +
                   " colour and " + std::to_string(tf.opacity_points().size()) + " opacity points>";
        });
}

}  // namespace polyvol::python
