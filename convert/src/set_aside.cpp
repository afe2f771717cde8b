// SPDX-License-Identifier: MIT
#include "set_aside.hpp"
#include "polyvol/convert/notes.hpp"

#include <cstdio>

#include "byte_buffer.hpp"

namespace polyvol::detail {

std::optional<LowerCellType> lower_from_vtk_code(long code) {
    using S = LowerShape;
    switch (code) {
        case 1: return LowerCellType{S::point, 1, 0};     // VTK_VERTEX
        case 2: return LowerCellType{S::point, 0, 0};     // VTK_POLY_VERTEX
        case 3: return LowerCellType{S::line, 2, 0};      // VTK_LINE
        case 4: return LowerCellType{S::line, 0, 0};      // VTK_POLY_LINE
        case 21: return LowerCellType{S::line, 3, 0};     // VTK_QUADRATIC_EDGE
        case 35: return LowerCellType{S::line, 4, 0};     // VTK_CUBIC_LINE
        case 5: return LowerCellType{S::polygon, 3, 3};   // VTK_TRIANGLE
        case 6: return LowerCellType{S::strip, 0, 0};     // VTK_TRIANGLE_STRIP
        case 7: return LowerCellType{S::polygon, 0, 0};   // VTK_POLYGON
        case 8: return LowerCellType{S::pixel, 4, 4};     // VTK_PIXEL
        case 9: return LowerCellType{S::polygon, 4, 4};   // VTK_QUAD
        case 22: return LowerCellType{S::polygon, 6, 3};  // VTK_QUADRATIC_TRIANGLE
        case 23: return LowerCellType{S::polygon, 8, 4};  // VTK_QUADRATIC_QUAD
        case 28: return LowerCellType{S::polygon, 9, 4};  // VTK_BIQUADRATIC_QUAD
        case 34: return LowerCellType{S::polygon, 7, 3};  // VTK_BIQUADRATIC_TRIANGLE
        default: return std::nullopt;
    }
}

std::optional<LowerCellType> lower_from_gmsh_code(long code) {
    using S = LowerShape;
    switch (code) {
        case 15: return LowerCellType{S::point, 1, 0};
        case 1: return LowerCellType{S::line, 2, 0};
        case 8: return LowerCellType{S::line, 3, 0};
        case 26: return LowerCellType{S::line, 4, 0};
        case 2: return LowerCellType{S::polygon, 3, 3};
        case 9: return LowerCellType{S::polygon, 6, 3};
        case 20: return LowerCellType{S::polygon, 9, 3};
        case 21: return LowerCellType{S::polygon, 10, 3};
        case 3: return LowerCellType{S::polygon, 4, 4};
        case 10: return LowerCellType{S::polygon, 9, 4};
        case 16: return LowerCellType{S::polygon, 8, 4};
        default: return std::nullopt;
    }
}

std::string lower_count_error(const LowerCellType& t, std::size_t n) {
    if (t.n_nodes != 0)
        return n == std::size_t(t.n_nodes) ? std::string()
                                            : "has " + std::to_string(n) + " points, not " + std::to_string(t.n_nodes);
    const std::size_t least = t.shape == LowerShape::point ? 1 : t.shape == LowerShape::line ? 2 : 3;
    return n >= least ? std::string() : "has " + std::to_string(n) + " points, fewer than " + std::to_string(least);
}

void set_aside(SetAsideCells& out, const LowerCellType& t, std::span<const Index> ids) {
    switch (t.shape) {
        case LowerShape::point: ++out.points; return;
        case LowerShape::line: ++out.lines; return;
        case LowerShape::pixel:
            out.triangles.push_back({ids[0], ids[1], ids[3]});  // pixel: 0 1 3 2 around it
            out.triangles.push_back({ids[0], ids[3], ids[2]});
            break;
        case LowerShape::strip:  // every other triangle of a strip turns the other way
            for (std::size_t k = 2; k < ids.size(); ++k)
                out.triangles.push_back(k % 2 ? std::array{ids[k - 1], ids[k - 2], ids[k]}
                                              : std::array{ids[k - 2], ids[k - 1], ids[k]});
            break;
        case LowerShape::polygon:
            triangulate_from_smallest(t.corners ? ids.first(static_cast<std::size_t>(t.corners)) : ids,
                                      [&](Index a, Index b, Index c) { out.triangles.push_back({a, b, c}); });
            break;
    }
    ++out.faces;
}

bool linear_lists_higher_order(CellType type, std::size_t n) {
    switch (type) {
        case CellType::tetrahedron: return n == 10;
        case CellType::hexahedron: return n == 20 || n == 27;
        case CellType::wedge: return n == 15 || n == 18;
        case CellType::pyramid: return n == 13 || n == 14;
        case CellType::polyhedron: break;
    }
    return false;
}

void KeptCells::keep_volume_cell_values(std::vector<FileField>& fields, SetAsideCells& set_aside) const {
    if (!on_) return;
    const std::vector<std::size_t>& kept = kept_;
    for (FileField& f : fields) {
        if (!f.on_cells) continue;
        set_aside.cell_fields = true;
        const std::size_t nc = static_cast<std::size_t>(f.n_components);
        std::vector<double> picked(kept.size() * nc);
        for (std::size_t c = 0; c < kept.size(); ++c)
            for (std::size_t k = 0; k < nc; ++k) picked[c * nc + k] = f.values[kept[c] * nc + k];
        f.values = std::move(picked);
    }
}

namespace {

std::string count_of(CellType t, std::size_t n) {
    const bool one = n == 1;
    std::string_view name = one ? "polyhedron" : "polyhedra";
    switch (t) {
        case CellType::tetrahedron: name = one ? "tetrahedron" : "tetrahedra"; break;
        case CellType::hexahedron: name = one ? "hexahedron" : "hexahedra"; break;
        case CellType::wedge: name = one ? "wedge" : "wedges"; break;
        case CellType::pyramid: name = one ? "pyramid" : "pyramids"; break;
        case CellType::polyhedron: break;
    }
    return std::to_string(n) + " " + std::string(name);
}

std::string counted(std::size_t n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace

std::optional<Surface> set_aside_surface(MeshData& mesh, const std::string& file) {
    SetAsideCells s = std::move(mesh.set_aside);
    mesh.set_aside = {};
    if (!s.by_corners.empty()) {
        std::string note;
        std::size_t total = 0;
        for (const auto& [key, n] : s.by_corners) {
            const auto [type, listed] = key;
            note += (note.empty() ? "" : "; ") + count_of(type, n) + (n == 1 ? " lists " : " list ") +
                    std::to_string(listed) + " points: read by " + (n == 1 ? "its " : "their ") +
                    std::to_string(descriptor(type).n_vertices) + " corners";
            total += n;
        }
        polyvol::note(file, note + " (the other points stay, used by no cell)");
        mesh.read_counts["cells_read_by_corners"] = total;
    }
    if (s.faces + s.lines + s.points == 0) return std::nullopt;
    std::string note;
    if (s.faces) {
        note = counted(s.triangles.size(), "triangle", "triangles");
        if (s.faces != s.triangles.size()) note += " (of " + counted(s.faces, "surface cell", "surface cells") + ")";
        note += " kept as a surface";
        mesh.read_counts["surface_cells"] = s.faces;
        mesh.read_counts["surface_triangles"] = s.triangles.size();
    }
    if (s.lines || s.points) {
        std::string dropped;
        if (s.lines) dropped = counted(s.lines, "line", "lines");
        if (s.points) dropped += (dropped.empty() ? "" : " and ") + counted(s.points, "point", "points");
        note += (note.empty() ? "" : ", ") + dropped + " dropped";
        if (s.lines) mesh.read_counts["lines_dropped"] = s.lines;
        if (s.points) mesh.read_counts["points_dropped"] = s.points;
    }
    if (s.cell_fields) note += "; their cell field values are not kept";
    polyvol::note(file, note);
    if (s.triangles.empty()) return std::nullopt;

    Surface surface;
    surface.name = file_stem(file);
    std::vector<Index> new_index(mesh.positions.size(), invalid_index);
    for (auto& tri : s.triangles)
        for (Index& v : tri) {
            if (new_index[v] == invalid_index) {
                new_index[v] = static_cast<Index>(surface.positions.size());
                surface.positions.push_back(mesh.positions[v]);
            }
            v = new_index[v];
        }
    surface.triangles = std::move(s.triangles);
    return surface;
}

}  // namespace polyvol::detail
