// SPDX-License-Identifier: MIT
// polyvol.Grid: one volume mesh as numpy views (points, cells per type, faces, fields), and
// grids built from arrays (unstructured, curvilinear, VTK's cell arrays).
#include <array>
#include <map>

#include "bindings.hpp"

namespace polyvol::python {

namespace {

constexpr std::array<CellType, 4> fixed_types{CellType::tetrahedron, CellType::hexahedron, CellType::wedge,
                                              CellType::pyramid};

std::optional<CellType> type_named(const std::string& name) {
    for (CellType t : fixed_types)
        if (cell_type_name(t) == name) return t;
    return std::nullopt;
}

/// The fixed type with `n` vertices (4 tet, 8 hex, 6 wedge, 5 pyramid).
std::optional<CellType> type_of_size(std::size_t n) {
    for (CellType t : fixed_types)
        if (static_cast<std::size_t>(descriptor(t).n_vertices) == n) return t;
    return std::nullopt;
}

/// VTK's cell type codes of the fixed types.
std::optional<CellType> type_of_vtk(int code) {
    switch (code) {
        case 10: return CellType::tetrahedron;
        case 12: return CellType::hexahedron;
        case 13: return CellType::wedge;
        case 14: return CellType::pyramid;
        default: return std::nullopt;
    }
}

void add_fields(Grid& g, const py::handle& fields, const std::string& arg, bool cells_only) {
    if (fields.is_none()) return;
    if (!py::isinstance<py::dict>(fields)) throw Error(arg + ": expected a dict of name -> array");
    for (auto [k, v] : fields.cast<py::dict>()) {
        const std::string name = str_of(k);
        const std::string a = arg + "['" + name + "']";
        py::array arr = py::array::ensure(v);
        const std::size_t n = arr ? static_cast<std::size_t>(arr.ndim() ? arr.shape(0) : 0) : 0;
        // A field of one value a vertex is a vertex field, one a cell a cell field.
        if (!cells_only && n == g.vertex_properties.n_entities())
            add_field(g.vertex_properties, name, v, a);
        else if (n == g.cell_properties.n_entities())
            add_field(g.cell_properties, name, v, a);
        else
            throw Error(a + ": " + std::to_string(n) + " values for " + std::to_string(g.n_vertices()) + " points and " +
                        std::to_string(g.topology.n_cells()) + " cells");
    }
}

PyGrid standalone(Grid g) {
    Scene s;
    s.add(std::move(g));
    return PyGrid{std::make_shared<PyScene>(std::move(s)), 0};
}

PyGrid from_arrays(py::handle points, py::handle cells, py::handle fields, py::handle cell_fields,
                   const std::string& name) {
    std::vector<glm::dvec3> positions = points_from(points, "points");
    CellArrays ca;
    auto add_block = [&](CellType t, py::handle block, const std::string& arg) {
        const std::size_t k = static_cast<std::size_t>(descriptor(t).n_vertices);
        std::size_t rows = 0;
        std::vector<Index> idx = indices_from(block, arg, positions.size(), 2, k, &rows);
        ca.type.insert(ca.type.end(), rows, t);
        ca.vertices.append_rows(k, idx);
    };
    if (py::isinstance<py::dict>(cells)) {
        for (auto [key, block] : cells.cast<py::dict>()) {
            const std::string type = str_of(key);
            auto t = type_named(type);
            if (!t) throw Error("cells: unknown cell type '" + type + "' (tet, hex, wedge, pyramid)");
            add_block(*t, block, "cells['" + type + "']");
        }
    } else {
        py::array a = py::array::ensure(cells);
        if (!a || a.ndim() != 2) throw Error("cells: expected an (n, k) array or a dict of cell type -> (n, k) array");
        auto t = type_of_size(static_cast<std::size_t>(a.shape(1)));
        if (!t) throw Error("cells: " + std::to_string(a.shape(1)) + " vertices a cell is no cell type (4 tet, 5 pyramid, 6 wedge, 8 hex)");
        add_block(*t, a, "cells");
    }
    Grid g;
    {
        py::gil_scoped_release nogil;
        g = Grid(name, std::move(positions), std::move(ca));
    }
    add_fields(g, fields, "fields", false);
    add_fields(g, cell_fields, "cell_fields", true);
    return standalone(std::move(g));
}

PyGrid curvilinear(py::handle xyz, py::handle iblank, py::handle fields, const std::string& name) {
    py::array a = py::array::ensure(xyz);
    if (!a || a.ndim() != 4 || a.shape(3) != 3)
        throw Error("xyz: expected shape (ni, nj, nk, 3)" +
                    (a ? ", got " + py::str(py::tuple(a.attr("shape"))).cast<std::string>() : std::string()));
    const std::array<Index, 3> dims{static_cast<Index>(a.shape(0)), static_cast<Index>(a.shape(1)),
                                    static_cast<Index>(a.shape(2))};
    // i fastest: the Fortran order of (ni, nj, nk), each point's x, y, z together.
    py::module_ np = py::module_::import("numpy");
    py::object flat = np.attr("asarray")(a).attr("transpose")(2, 1, 0, 3).attr("reshape")(-1, 3);
    std::vector<glm::dvec3> positions = points_from(flat, "xyz");
    std::vector<std::int32_t> ib;
    if (!iblank.is_none()) {
        py::array b = py::array::ensure(iblank);
        if (!b || b.ndim() != 3 || b.shape(0) != a.shape(0) || b.shape(1) != a.shape(1) || b.shape(2) != a.shape(2))
            throw Error("iblank: expected shape (ni, nj, nk) = (" + std::to_string(dims[0]) + ", " + std::to_string(dims[1]) +
                        ", " + std::to_string(dims[2]) + ")");
        if (b.dtype().kind() != 'i' && b.dtype().kind() != 'u' && b.dtype().kind() != 'b')
            throw Error("iblank: expected integers, got dtype " + py::str(b.dtype()).cast<std::string>());
        auto c = py::array_t<std::int32_t, py::array::forcecast>::ensure(
            np.attr("asarray")(b).attr("transpose")(2, 1, 0).attr("reshape")(-1));
        ib.assign(c.data(), c.data() + c.size());
    }
    Grid g;
    {
        py::gil_scoped_release nogil;
        g = make_curvilinear_grid(name, dims, std::move(positions), std::move(ib));
    }
    if (!fields.is_none()) {
        if (!py::isinstance<py::dict>(fields)) throw Error("fields: expected a dict of name -> array");
        py::dict flat_fields;
        for (auto [k, v] : fields.cast<py::dict>()) {
            py::array f = py::array::ensure(v);
            const std::string arg = "fields['" + str_of(k) + "']";
            if (!f || f.ndim() < 3 || f.shape(0) != a.shape(0) || f.shape(1) != a.shape(1) || f.shape(2) != a.shape(2))
                throw Error(arg + ": expected shape (ni, nj, nk) or (ni, nj, nk, 3) as xyz");
            flat_fields[k] = f.ndim() == 3 ? np.attr("asarray")(f).attr("transpose")(2, 1, 0).attr("reshape")(-1)
                                           : np.attr("asarray")(f).attr("transpose")(2, 1, 0, 3).attr("reshape")(-1, 3);
        }
        add_fields(g, flat_fields, "fields", false);
    }
    return standalone(std::move(g));
}

/// VTK's arrays: cell types (VTK codes), offsets (n + 1) and connectivity; fields per point
/// and per cell. Pure tetrahedral (or hexahedral) grids go in with one copy of each array.
PyGrid from_vtk_arrays(py::handle points, py::handle types, py::handle offsets, py::handle connectivity,
                       py::handle fields, py::handle cell_fields, const std::string& name) {
    std::vector<glm::dvec3> positions = points_from(points, "points");
    std::size_t n_cells = 0, n_offsets = 0, n_conn = 0;
    const std::vector<Index> type_codes = indices_from(types, "types", 256, 1, 0, &n_cells);
    const std::vector<Index> offs = indices_from(offsets, "offsets", invalid_index, 1, 0, &n_offsets);
    std::vector<Index> conn = indices_from(connectivity, "connectivity", positions.size(), 1, 0, &n_conn);
    if (n_offsets != n_cells + 1) throw Error("offsets: expected " + std::to_string(n_cells + 1) + " offsets");
    Grid g;
    {
        py::gil_scoped_release nogil;
        CellArrays ca;
        ca.type.resize(n_cells);
        bool uniform = true;
        std::size_t stride = n_cells ? offs[1] - offs[0] : 0;
        for (std::size_t c = 0; c < n_cells; ++c) {
            auto t = type_of_vtk(static_cast<int>(type_codes[c]));
            if (!t) throw Error("types: VTK cell type " + std::to_string(type_codes[c]) + " of cell " + std::to_string(c) +
                                " is not a tetrahedron (10), hexahedron (12), wedge (13) or pyramid (14)");
            ca.type[c] = *t;
            const std::size_t k = offs[c + 1] - offs[c];
            if (offs[c + 1] < offs[c] || offs[c + 1] > n_conn || k != static_cast<std::size_t>(descriptor(*t).n_vertices))
                throw Error("offsets: cell " + std::to_string(c) + " of type " + std::string(cell_type_name(*t)) + " has " +
                            std::to_string(k) + " vertices");
            uniform = uniform && k == stride && offs[c] == c * stride;
        }
        if (uniform) {
            conn.resize(n_cells * stride);
            ca.vertices = RaggedArray::uniform(stride, std::move(conn));
        } else {
            for (std::size_t c = 0; c < n_cells; ++c)
                ca.vertices.push_back(std::span<const Index>(conn.data() + offs[c], offs[c + 1] - offs[c]));
        }
        g = Grid(name, std::move(positions), std::move(ca));
    }
    add_fields(g, fields, "fields", false);
    add_fields(g, cell_fields, "cell_fields", true);
    return standalone(std::move(g));
}

/// The cells of one type as an (n, k) array: a view when the grid has only that type,
/// otherwise a copy of its rows.
py::array cells_of_type(const Grid& g, CellType t, py::handle base) {
    const CellArrays& cells = g.topology.cells();
    const std::size_t k = static_cast<std::size_t>(descriptor(t).n_vertices);
    std::size_t n = 0;
    for (CellType c : cells.type) n += c == t;
    if (n == cells.size() && cells.vertices.is_uniform())
        return view(cells.vertices.values().data(), {static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(k)},
                    {static_cast<py::ssize_t>(k * sizeof(Index)), sizeof(Index)}, base, false);
    py::array_t<Index> out({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(k)});
    Index* o = out.mutable_data();
    for (std::size_t c = 0; c < cells.size(); ++c)
        if (cells.type[c] == t)
            for (Index v : cells.vertices[c]) *o++ = v;
    return out;
}

py::dict fields_of(const PyGrid& pg, const PropertySet& set, py::handle self) {
    py::dict d;
    for (const auto& [name, array] : set.all()) {
        d[py::str(name)] = property_view(array, self, true);
        pg.owner->writable_views = true;
    }
    return d;
}

}  // namespace

void bind_grid(py::module_& m) {
    py::class_<PyGrid>(m, "Grid", R"doc(
One volume mesh of a scene: an unstructured grid of tetrahedra, hexahedra, wedges and pyramids
(VTK vertex order), or a curvilinear block of (ni, nj, nk) points. Its arrays are numpy views of
the library's memory (no copy; the Grid is each view's base and keeps the data alive): points,
cells, faces are read-only; fields are writable, and a write shows in the next render or
decimation of the scene.)doc")
        .def_static("from_arrays", &from_arrays, py::arg("points"), py::arg("cells"), py::arg("fields") = py::none(),
                    py::arg("cell_fields") = py::none(), py::arg("name") = "grid",
                    R"doc(
An unstructured grid from arrays (copied once; the faces are built).

points: (n, 3) reals. cells: an (m, k) integer array (k = 4 tet, 5 pyramid, 6 wedge, 8 hex) or a
dict {"tet": (m, 4), "hex": (m, 8), "wedge": (m, 6), "pyramid": (m, 5)}, VTK vertex order, indices
into points. fields: name -> (n,) or (n, 3) reals, or (n,) int32, per point (or per cell when the
length is the cell count); cell_fields: per cell only. Raises polyvol.Error naming the argument
for a wrong dtype, shape or index.)doc")
        .def_static("curvilinear", &curvilinear, py::arg("xyz"), py::arg("iblank") = py::none(),
                    py::arg("fields") = py::none(), py::arg("name") = "block",
                    R"doc(
A curvilinear block: xyz[i, j, k] = (x, y, z), shape (ni, nj, nk, 3); iblank (ni, nj, nk) integers
(0 blanks a point: the hexahedra around it leave the grid); fields (ni, nj, nk) or (ni, nj, nk, 3).)doc")
        .def_static("_from_vtk_arrays", &from_vtk_arrays, py::arg("points"), py::arg("types"), py::arg("offsets"),
                    py::arg("connectivity"), py::arg("fields") = py::none(), py::arg("cell_fields") = py::none(),
                    py::arg("name") = "grid", "A grid from VTK's cell arrays (types, offsets, connectivity): from_vtk's step.")
        .def_property_readonly("name", [](const PyGrid& g) { return g.grid().name; }, "The grid's name in its scene.")
        .def_property_readonly(
            "kind", [](const PyGrid& g) { return g.grid().kind == GridKind::curvilinear ? "curvilinear" : "unstructured"; },
            "'unstructured' or 'curvilinear'.")
        .def_property_readonly(
            "dims",
            [](const PyGrid& g) -> py::object {
                const Grid& gr = g.grid();
                if (gr.kind != GridKind::curvilinear) return py::none();
                return py::make_tuple(gr.dims[0], gr.dims[1], gr.dims[2]);
            },
            "(ni, nj, nk) of a curvilinear block, None otherwise.")
        .def_property_readonly(
            "points",
            [](py::object self) {
                const Grid& g = self.cast<const PyGrid&>().grid();
                return view(reinterpret_cast<const double*>(g.positions.data()),
                            {static_cast<py::ssize_t>(g.positions.size()), 3}, {sizeof(glm::dvec3), sizeof(double)}, self,
                            false);
            },
            "(n, 3) float64 positions, read-only view.")
        .def(
            "block_points",
            [](py::object self) {
                const Grid& g = self.cast<const PyGrid&>().grid();
                if (g.kind != GridKind::curvilinear) throw Error("block_points: the grid is not a curvilinear block");
                const auto s = static_cast<py::ssize_t>(sizeof(glm::dvec3));
                return view(reinterpret_cast<const double*>(g.positions.data()),
                            {g.dims[0], g.dims[1], g.dims[2], 3},
                            {s, s * g.dims[0], s * g.dims[0] * g.dims[1], sizeof(double)}, self, false);
            },
            "A curvilinear block's points as an (ni, nj, nk, 3) read-only view: [i, j, k] is point (i, j, k).")
        .def(
            "block_field",
            [](py::object self, const std::string& name) {
                const PyGrid& pg = self.cast<const PyGrid&>();
                const Grid& g = pg.grid();
                if (g.kind != GridKind::curvilinear) throw Error("block_field: the grid is not a curvilinear block");
                pg.owner->writable_views = true;
                const auto& all = g.vertex_properties.all();
                auto it = all.find(name);
                if (it == all.end()) (void)g.vertex_properties.get<double>(name);  // throws naming the fields
                py::array flat = property_view(it->second, self, true);
                std::vector<py::ssize_t> shape{g.dims[0], g.dims[1], g.dims[2]};
                if (flat.ndim() == 2) shape.push_back(flat.shape(1));  // a vector's 3, a tuple's components
                return flat.attr("reshape")(py::tuple(py::cast(shape)), py::arg("order") = "F");
            },
            py::arg("name"), "A vertex field of a curvilinear block as an (ni, nj, nk[, 3]) writable view.")
        .def_property_readonly(
            "cells",
            [](py::object self) {
                const Grid& g = self.cast<const PyGrid&>().grid();
                py::dict d;
                const auto counts = g.topology.cell_type_counts();
                for (CellType t : fixed_types)
                    if (counts[static_cast<std::size_t>(t)]) d[py::str(std::string(cell_type_name(t)))] = cells_of_type(g, t, self);
                if (counts[static_cast<std::size_t>(CellType::polyhedron)])
                    d["polyhedron"] = py::int_(counts[static_cast<std::size_t>(CellType::polyhedron)]);
                return d;
            },
            "Cells by type, VTK vertex order: {'hex': (m, 8) uint32, ...}; a read-only view when the grid has one type, "
            "copies otherwise (polyhedra: their count).")
        .def_property_readonly(
            "fields",
            [](py::object self) {
                const PyGrid& pg = self.cast<const PyGrid&>();
                py::dict d = fields_of(pg, pg.grid().vertex_properties, self);
                for (auto [k, v] : fields_of(pg, pg.grid().cell_properties, self))
                    if (!d.contains(k)) d[k] = v;
                return d;
            },
            "name -> writable view of every vertex field, then every cell field (a cell field of a name a vertex field "
            "has is in cell_fields only): (n,) float64, (n, 3) float64 vectors, (n,) int32 flags.")
        .def_property_readonly(
            "vertex_fields", [](py::object self) { const PyGrid& pg = self.cast<const PyGrid&>(); return fields_of(pg, pg.grid().vertex_properties, self); },
            "name -> writable view of each field per point.")
        .def_property_readonly(
            "cell_fields", [](py::object self) { const PyGrid& pg = self.cast<const PyGrid&>(); return fields_of(pg, pg.grid().cell_properties, self); },
            "name -> writable view of each field per cell.")
        .def_property_readonly(
            "faces",
            [](py::object self) -> py::array {
                const RaggedArray& f = self.cast<const PyGrid&>().grid().topology.face_vertex_array();
                if (f.is_uniform()) {
                    const auto k = static_cast<py::ssize_t>(f.empty() ? 0 : f.row_size(0));
                    return view(f.values().data(), {static_cast<py::ssize_t>(f.size()), k},
                                {k * static_cast<py::ssize_t>(sizeof(Index)), sizeof(Index)}, self, false);
                }
                std::size_t k = 0;
                for (std::size_t r = 0; r < f.size(); ++r) k = std::max(k, f.row_size(r));
                py::array_t<Index> out({static_cast<py::ssize_t>(f.size()), static_cast<py::ssize_t>(k)});
                Index* o = out.mutable_data();
                for (std::size_t r = 0; r < f.size(); ++r) {
                    auto row = f[r];
                    for (std::size_t i = 0; i < k; ++i) *o++ = i < row.size() ? row[i] : invalid_index;
                }
                return out;
            },
            "(F, k) uint32 vertices of every face (each stored once, oriented out of its first cell); a read-only view "
            "when every face has k vertices, else a copy padded with 0xffffffff.")
        .def_property_readonly(
            "boundary_faces",
            [](const PyGrid& pg) {
                const Topology& t = pg.grid().topology;
                py::array_t<Index> out(static_cast<py::ssize_t>(t.n_boundary_faces()));
                Index* o = out.mutable_data();
                for (Index f = 0; f < t.n_faces(); ++f)
                    if (t.is_boundary(FaceHandle(f))) *o++ = f;
                return out;
            },
            "Indices of the faces on the grid's boundary (one cell), ascending.")
        .def(
            "vtk_cells",
            [](py::object self) {
                const CellArrays& cells = self.cast<const PyGrid&>().grid().topology.cells();
                const std::size_t n = cells.size();
                py::array_t<std::uint8_t> types(static_cast<py::ssize_t>(n));
                py::array_t<std::int64_t> offsets(static_cast<py::ssize_t>(n + 1));
                auto* t = types.mutable_data();
                auto* o = offsets.mutable_data();
                static constexpr std::uint8_t codes[] = {10, 12, 13, 14, 42};
                o[0] = 0;
                for (std::size_t c = 0; c < n; ++c) {
                    if (cells.type[c] == CellType::polyhedron) throw Error("vtk_cells: polyhedra are not supported");
                    t[c] = codes[static_cast<std::size_t>(cells.type[c])];
                    o[c + 1] = static_cast<std::int64_t>(cells.vertices.row_begin(c) + cells.vertices.row_size(c));
                }
                const auto& v = cells.vertices.values();
                py::array conn = view(v.data(), {static_cast<py::ssize_t>(n ? o[n] : 0)}, {sizeof(Index)}, self, false);
                return py::make_tuple(types, offsets, conn);
            },
            "(types, offsets, connectivity) in cell order, as VTK's cell arrays: VTK type codes (uint8), n + 1 offsets "
            "(int64) and a read-only uint32 view of the vertex indices.")
        .def_property_readonly("n_points", [](const PyGrid& g) { return g.grid().n_vertices(); }, "Number of points.")
        .def_property_readonly("n_cells", [](const PyGrid& g) { return g.grid().topology.n_cells(); }, "Number of cells.")
        .def_property_readonly("n_faces", [](const PyGrid& g) { return g.grid().topology.n_faces(); }, "Number of faces (each stored once).")
        .def_property_readonly("attributes", [](const PyGrid& g) { return py::cast(std::map<std::string, double>(g.grid().attributes.begin(), g.grid().attributes.end())); },
                               "Scalars of the whole grid (PLOT3D's mach, alpha, reynolds, time).")
        .def_property_readonly(
            "bounds",
            [](const PyGrid& g) {
                const Bounds b = g.grid().bounds();
                return py::make_tuple(py::make_tuple(b.min.x, b.min.y, b.min.z), py::make_tuple(b.max.x, b.max.y, b.max.z));
            },
            "((xmin, ymin, zmin), (xmax, ymax, zmax)).")
        .def("__repr__", [](const PyGrid& pg) {
            const Grid& g = pg.grid();
            return "<polyvol.Grid '" + g.name + "' " + (g.kind == GridKind::curvilinear ? "curvilinear" : "unstructured") +
                   ", " + std::to_string(g.n_vertices()) + " points, " + std::to_string(g.topology.n_cells()) + " cells>";
        });
}

}  // namespace polyvol::python
