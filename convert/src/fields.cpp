// SPDX-License-Identifier: MIT
#include "fields.hpp"

#include <algorithm>
#include <cmath>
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
            const std::size_t n = nc == 0 ? 0 : f.values.size() / nc;
            for (std::size_t k = 0; k < nc; ++k) {
                std::vector<double> v(n);
                for (std::size_t i = 0; i < n; ++i) v[i] = f.values[i * nc + k];
                add_property_from_file(file, set, f.name + "_" + std::to_string(k), std::move(v));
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

std::vector<OutField> out_fields(const MeshView& g, std::span<const std::string> selected, const std::string& path) {
    for (const std::string& name : selected)
        if (!g.vertex_properties.contains(name) && !g.cell_properties.contains(name))
            throw Error("grid '" + g.name + "' has no vertex or cell field '" + name + "'", path);
    std::vector<OutField> out;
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
            out.push_back(f);
        }
    }
    return out;
}

}  // namespace polyvol::detail
