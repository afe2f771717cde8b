// SPDX-License-Identifier: MIT
#include "fields.hpp"
#include "polyvol/convert/notes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "byte_buffer.hpp"

namespace polyvol::detail {

namespace {

bool fits_int32(const std::vector<double>& v) {
    for (double x : v)
        if (!(x >= std::numeric_limits<std::int32_t>::min() && x <= std::numeric_limits<std::int32_t>::max()) ||
            x != std::floor(x))
            return false;
    return true;
}

}  // namespace

void attach_fields(PropertySet& vertex_properties, PropertySet& cell_properties, std::vector<FileField>& fields,
                   const std::string& file, std::span<const std::size_t> cell_of_grid_cell) {
    for (FileField& f : fields) {
        PropertySet& set = f.on_cells ? cell_properties : vertex_properties;
        const std::size_t nc = static_cast<std::size_t>(f.n_components);
        if (f.on_cells && !cell_of_grid_cell.empty()) {
            std::vector<double> picked(cell_of_grid_cell.size() * nc);
            for (std::size_t c = 0; c < cell_of_grid_cell.size(); ++c)
                for (std::size_t k = 0; k < nc; ++k) picked[c * nc + k] = f.values[cell_of_grid_cell[c] * nc + k];
            f.values = std::move(picked);
        }
        if (nc == 1) {
            if (f.integer && fits_int32(f.values)) {
                std::vector<std::int32_t> iv(f.values.size());
                for (std::size_t i = 0; i < iv.size(); ++i) iv[i] = static_cast<std::int32_t>(f.values[i]);
                add_property_from_file(file, set, f.name, std::move(iv));
            } else {
                add_property_from_file(file, set, f.name, std::move(f.values));
            }
        } else if (nc == 3) {
            std::vector<glm::dvec3> v(f.values.size() / 3);
            for (std::size_t i = 0; i < v.size(); ++i) v[i] = {f.values[3 * i], f.values[3 * i + 1], f.values[3 * i + 2]};
            add_property_from_file(file, set, f.name, std::move(v));
        } else {
            TupleArray t;
            t.n_components = f.n_components;
            t.integer = f.integer && fits_int32(f.values);
            t.values = std::move(f.values);
            try {
                set.add_tuples(f.name, std::move(t));
            } catch (const Error& e) {
                throw Error(e.message(), file);
            }
        }
        f.values = {};
    }
}

std::vector<std::size_t> unblanked_cells(std::array<Index, 3> dims, std::span<const std::int32_t> iblank) {
    std::vector<std::size_t> kept;
    if (iblank.empty()) return kept;
    const auto [ni, nj, nk] = dims;
    std::size_t c = 0;
    for (Index k = 0; k + 1 < nk; ++k)
        for (Index j = 0; j + 1 < nj; ++j)
            for (Index i = 0; i + 1 < ni; ++i, ++c) {
                bool blank = false;
                for (Index dk = 0; dk < 2; ++dk)
                    for (Index dj = 0; dj < 2; ++dj)
                        for (Index di = 0; di < 2; ++di)
                            blank = blank || iblank[(i + di) + ni * ((j + dj) + std::size_t(nj) * (k + dk))] == 0;
                if (!blank) kept.push_back(c);
            }
    return kept;
}

namespace {

const FileField* ghost_array(const std::vector<FileField>& fields, bool on_cells) {
    for (const FileField& f : fields)
        if (f.name == "vtkGhostType" && f.on_cells == on_cells && f.n_components == 1) return &f;
    return nullptr;
}

bool has_flag(double v, int flag) { return (static_cast<long>(v) & flag) != 0; }

}  // namespace

std::size_t blank_hidden_points(const std::vector<FileField>& fields, std::size_t n_points, std::vector<std::int32_t>& iblank) {
    const FileField* g = ghost_array(fields, false);
    if (!g || g->values.size() != n_points) return 0;
    std::size_t hidden = 0;
    for (std::size_t i = 0; i < n_points; ++i) {
        if (!has_flag(g->values[i], vtk_hidden_point)) continue;
        if (iblank.empty()) iblank.assign(n_points, 1);
        iblank[i] = 0;
        ++hidden;
    }
    return hidden;
}

std::size_t count_hidden_points(const std::vector<FileField>& fields) {
    const FileField* g = ghost_array(fields, false);
    if (!g) return 0;
    return static_cast<std::size_t>(
        std::count_if(g->values.begin(), g->values.end(), [](double v) { return has_flag(v, vtk_hidden_point); }));
}

void keep_cell_values(std::vector<FileField>& fields, std::span<const std::size_t> kept) {
    if (kept.empty()) return;
    for (FileField& f : fields) {
        if (!f.on_cells) continue;
        const std::size_t nc = static_cast<std::size_t>(f.n_components);
        std::vector<double> picked(kept.size() * nc);
        for (std::size_t c = 0; c < kept.size(); ++c)
            for (std::size_t k = 0; k < nc; ++k) picked[c * nc + k] = f.values[kept[c] * nc + k];
        f.values = std::move(picked);
    }
}

std::size_t drop_hidden_cells(CellArrays& cells, std::vector<FileField>& fields) {
    const FileField* g = ghost_array(fields, true);
    if (!g || g->values.size() != cells.size()) return 0;
    std::vector<std::size_t> kept;
    for (std::size_t c = 0; c < cells.size(); ++c)
        if (!has_flag(g->values[c], vtk_hidden_cell)) kept.push_back(c);
    const std::size_t hidden = cells.size() - kept.size();
    if (hidden == 0) return 0;
    CellArrays out;
    std::size_t poly = 0, poly_row = 0;  // the polyhedron and face row cell c starts at
    std::vector<std::vector<Index>> faces;
    std::size_t next = 0;
    for (std::size_t c = 0; c < cells.size(); ++c) {
        const bool keep = next < kept.size() && kept[next] == c;
        next += keep;
        if (cells.type[c] != CellType::polyhedron) {
            if (keep) out.add(cells.type[c], cells.vertices[c]);
            continue;
        }
        const Index nf = cells.polyhedron_face_count[poly++];
        faces.clear();
        for (Index f = 0; f < nf; ++f, ++poly_row) {
            const auto fv = cells.polyhedron_faces[poly_row];
            if (keep) faces.emplace_back(fv.begin(), fv.end());
        }
        if (keep) out.add_polyhedron(faces);
    }
    cells = std::move(out);
    keep_cell_values(fields, kept);
    return hidden;
}

void note_hidden(ReadCounts& counts, const std::string& file, std::size_t hidden_points, bool points_blanked,
                 std::size_t hidden_cells, bool block_to_cells) {
    if (hidden_points + hidden_cells == 0) return;
    std::string note;
    if (hidden_points) {
        note = std::to_string(hidden_points) + (hidden_points == 1 ? " point" : " points") + " hidden (vtkGhostType) " +
               (points_blanked ? "blanked (IBLANK 0: the cells around them left out)"
                               : "kept (only a curvilinear block blanks points)");
        counts[points_blanked ? "hidden_points_blanked" : "hidden_points_kept"] = hidden_points;
    }
    if (hidden_cells) {
        note += (note.empty() ? "" : "; ") + std::to_string(hidden_cells) + (hidden_cells == 1 ? " cell" : " cells") +
                " hidden (vtkGhostType) left out" +
                (block_to_cells ? ", so the block is read as an unstructured grid of its other cells" : "");
        counts["hidden_cells_dropped"] = hidden_cells;
    }
    polyvol::note(file, note);
}

std::vector<OutField> out_fields(const MeshView& g, std::span<const std::string> selected, const std::string& path,
                                 std::span<const int> holds) {
    for (const std::string& name : selected)
        if (!g.vertex_properties.contains(name) && !g.cell_properties.contains(name))
            throw Error("grid '" + g.name + "' has no vertex or cell field '" + name + "'", path);
    std::vector<OutField> out;
    std::string split;  // the TupleArrays written as components
    for (const PropertySet* set : {&g.vertex_properties, &g.cell_properties}) {
        for (const auto& [name, array] : set->all()) {
            if (!field_selected(selected, name)) continue;
            OutField f;
            f.name = name;
            f.on_cells = set == &g.cell_properties;
            if (auto* d = std::get_if<std::vector<double>>(&array)) f.scalars = d->data(), f.n = d->size();
            else if (auto* i = std::get_if<std::vector<std::int32_t>>(&array)) f.integers = i->data(), f.n = i->size();
            else if (auto* v = std::get_if<std::vector<glm::dvec3>>(&array))
                f.vectors = v->data(), f.n = v->size(), f.n_components = 3;
            else if (auto* t = std::get_if<TupleArray>(&array)) {
                f.tuples = t->values.data(), f.n = t->size(), f.n_components = t->n_components;
                f.tuple_stride = std::size_t(t->n_components), f.integer_tuples = t->integer;
                if (!holds.empty() && std::find(holds.begin(), holds.end(), t->n_components) == holds.end()) {
                    split += (split.empty() ? "" : ", ") + name + " (" + std::to_string(t->n_components) + ")";
                    for (int k = 0; k < t->n_components; ++k) {
                        OutField c = f;
                        c.name = name + "_" + std::to_string(k);
                        c.n_components = 1;
                        c.tuples = t->values.data() + k;
                        out.push_back(c);
                    }
                    continue;
                }
            }
            out.push_back(f);
        }
    }
    if (!split.empty())
        note(path, "fields of more components than this format holds written as their components (NAME_0, NAME_1, ...): " + split);
    return out;
}

void note_whole_grid_dropped(std::span<const MeshView> meshes, const std::string& path, std::string_view format,
                             const std::function<bool(std::string_view)>& attribute_kept) {
    std::vector<std::string> names;
    for (const MeshView& g : meshes) {
        for (const DatasetArray& a : g.dataset_arrays) names.push_back(a.name);
        for (const auto& [name, value] : g.attributes)
            if (!attribute_kept || !attribute_kept(name)) names.push_back(name);
    }
    if (names.empty()) return;
    std::sort(names.begin(), names.end());
    names.erase(std::unique(names.begin(), names.end()), names.end());
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    note(path, "whole-grid data not written (a " + std::string(format) + " file has no place for it): " + list);
}

}  // namespace polyvol::detail
