// SPDX-License-Identifier: MIT
// numpy arrays in and out: views over the library's vectors, and checked conversions of
// arguments whose errors name the argument.
#include <cstring>

#include "bindings.hpp"

namespace polyvol::python {

namespace {

std::string shape_text(const py::array& a) {
    std::string s = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
    return s + (a.ndim() == 1 ? ",)" : ")");
}

std::string dtype_text(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

py::array as_array(py::handle obj, const std::string& arg) {
    py::array a;
    try {
        a = py::array::ensure(obj);
    } catch (const py::error_already_set&) {
    }
    if (!a) throw Error(arg + ": expected an array, got " + py::str(py::type::of(obj)).cast<std::string>());
    return a;
}

bool is_real(const py::array& a) {
    const char k = a.dtype().kind();
    return k == 'f' || k == 'i' || k == 'u';
}

}  // namespace

py::array bool_view(const std::uint8_t* data, std::size_t n, py::handle base) {
    py::array a(py::dtype("bool"), {static_cast<py::ssize_t>(n)}, {py::ssize_t{1}}, data, base);
    a.attr("flags").attr("writeable") = false;
    return a;
}

std::vector<glm::dvec3> points_from(py::handle obj, const std::string& arg) {
    py::array a = as_array(obj, arg);
    if (!is_real(a)) throw Error(arg + ": expected real numbers, got dtype " + dtype_text(a));
    if (a.ndim() != 2 || a.shape(1) != 3) throw Error(arg + ": expected shape (n, 3), got " + shape_text(a));
    auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
    std::vector<glm::dvec3> out(static_cast<std::size_t>(a.shape(0)));
    if (!out.empty()) std::memcpy(out.data(), d.data(), out.size() * sizeof(glm::dvec3));
    return out;
}

std::vector<Index> indices_from(py::handle obj, const std::string& arg, std::size_t limit, int ndim,
                                std::size_t columns, std::size_t* rows) {
    py::array a = as_array(obj, arg);
    const char k = a.dtype().kind();
    if (k != 'i' && k != 'u') throw Error(arg + ": expected integer indices, got dtype " + dtype_text(a));
    if (a.ndim() != ndim || (ndim == 2 && columns && static_cast<std::size_t>(a.shape(1)) != columns))
        throw Error(arg + ": expected shape " + (ndim == 1 ? std::string("(n,)") : "(n, " + std::to_string(columns) + ")") +
                    ", got " + shape_text(a));
    auto d = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
    const std::size_t n = static_cast<std::size_t>(d.size());
    std::vector<Index> out(n);
    const std::int64_t* p = d.data();
    for (std::size_t i = 0; i < n; ++i) {
        if (p[i] < 0 || static_cast<std::uint64_t>(p[i]) >= limit)
            throw Error(arg + ": index " + std::to_string(p[i]) + " at position " + std::to_string(i) +
                        " is out of range (0 .. " + std::to_string(limit) + ")");
        out[i] = static_cast<Index>(p[i]);
    }
    if (rows) *rows = a.ndim() == 2 ? static_cast<std::size_t>(a.shape(0)) : n;
    return out;
}

void add_field(PropertySet& set, const std::string& name, py::handle obj, const std::string& arg) {
    py::array a = as_array(obj, arg);
    const std::size_t n = set.n_entities();
    if (a.ndim() < 1 || static_cast<std::size_t>(a.shape(0)) != n || a.ndim() > 2 || (a.ndim() == 2 && a.shape(1) != 3))
        throw Error(arg + ": expected shape (" + std::to_string(n) + ",) or (" + std::to_string(n) + ", 3), got " +
                    shape_text(a));
    if (a.dtype().is(py::dtype::of<std::int32_t>()) && a.ndim() == 1) {
        auto d = py::array_t<std::int32_t, py::array::c_style>::ensure(a);
        set.add(name, std::vector<std::int32_t>(d.data(), d.data() + n));
        return;
    }
    if (!is_real(a)) throw Error(arg + ": expected real numbers (or int32 flags), got dtype " + dtype_text(a));
    auto d = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
    if (a.ndim() == 1) {
        set.add(name, std::vector<double>(d.data(), d.data() + n));
    } else {
        std::vector<glm::dvec3> v(n);
        if (n) std::memcpy(v.data(), d.data(), n * sizeof(glm::dvec3));
        set.add(name, std::move(v));
    }
}

py::array property_view(const PropertyArray& array, py::handle base, bool writable) {
    if (auto* s = std::get_if<std::vector<double>>(&array))
        return view(s->data(), {static_cast<py::ssize_t>(s->size())}, {sizeof(double)}, base, writable);
    if (auto* v = std::get_if<std::vector<glm::dvec3>>(&array))
        return view(reinterpret_cast<const double*>(v->data()), {static_cast<py::ssize_t>(v->size()), 3},
                    {sizeof(glm::dvec3), sizeof(double)}, base, writable);
    if (auto* t = std::get_if<TupleArray>(&array))  // (n, components): a tensor, a 2D vector, ...
        return view(t->values.data(), {static_cast<py::ssize_t>(t->size()), static_cast<py::ssize_t>(t->n_components)},
                    {static_cast<py::ssize_t>(std::size_t(t->n_components) * sizeof(double)), py::ssize_t(sizeof(double))}, base, writable);
    const auto& i = std::get<std::vector<std::int32_t>>(array);
    return view(i.data(), {static_cast<py::ssize_t>(i.size())}, {sizeof(std::int32_t)}, base, writable);
}

std::string str_of(py::handle h) {
    if (py::isinstance<py::str>(h)) return h.cast<std::string>();
    // os.PathLike
    return py::str(py::module_::import("os").attr("fspath")(h)).cast<std::string>();
}

py::object to_python(const nlohmann::json& j) {
    // JSON text through Python's json module: exact for doubles (shortest round trip).
    return py::module_::import("json").attr("loads")(j.dump());
}

nlohmann::json to_json(py::handle h) {
    return nlohmann::json::parse(py::module_::import("json").attr("dumps")(h).cast<std::string>());
}

}  // namespace polyvol::python
