// SPDX-License-Identifier: MIT
// The view-independent cache: triangles of every face, the field per vertex, the mask.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "frame.hpp"
#include "polyvol/mesh/cell_volume.hpp"
#include "polyvol/mesh/error.hpp"

namespace polyvol {

using namespace render_detail;

namespace {

/// Appends face f's triangles: a fan from its smallest vertex index, keeping its order
/// (reversed when `reversed`).
void split_face(std::span<const Index> fv, Index vertex_begin, bool reversed,
                std::vector<std::array<Index, 3>>& tris) {
    const std::size_t n = fv.size();
    if (n < 3) return;
    std::size_t k = 0;
    for (std::size_t i = 1; i < n; ++i)
        if (fv[i] < fv[k]) k = i;
    // (k + i) mod n without a division per vertex (a set-up splits millions of faces).
    auto at = [&](std::size_t i) { return fv[k + i < n ? k + i : k + i - n]; };
    for (std::size_t i = 1; i + 1 < n; ++i) {
        const Index b = vertex_begin + at(i), c = vertex_begin + at(i + 1);
        tris.push_back({vertex_begin + fv[k], reversed ? c : b, reversed ? b : c});
    }
}

/// Counts the non-finite values (missing data, drawn transparent); throws on a finite value
/// that a float cannot hold, which would otherwise turn into an infinity, i.e. missing data.
std::size_t check_values(const Grid& g, const std::string& field, std::span<const double> values,
                         const char* entity) {
    std::size_t nonfinite = 0;
    for (std::size_t i = 0; i < values.size(); ++i) {
        const double v = values[i];
        if (!std::isfinite(v)) {
            ++nonfinite;
        } else if (std::abs(v) > std::numeric_limits<float>::max()) {
            char text[32];
            std::snprintf(text, sizeof text, "%g", v);
            throw Error("grid '" + g.name + "': field '" + field + "' has the value " + text + " at " + entity + " " +
                        std::to_string(i) + ", beyond the renderer's float range (+-3.4e+38)");
        }
    }
    return nonfinite;
}

}  // namespace

Renderer::Renderer(const Scene& scene, RenderSetup setup) : impl_(std::make_unique<Impl>()) {
    const auto t0 = std::chrono::steady_clock::now();
    impl_->scene = &scene;
    impl_->setup = std::move(setup);
    SceneCache& c = impl_->cache;
    const RenderSetup& s = impl_->setup;
    const auto& grids = scene.grids();
    if (grids.size() + scene.surfaces().size() > 65535) throw Error("too many grids and surfaces to render");
    if (s.walls.size() > grids.size()) throw Error("wall flags given for more grids than the scene has");
    c.n_grids = grids.size();
    const bool cell_constant = s.cell_data == CellData::constant_per_cell;

    std::size_t n_faces = 0, n_vertices = 0;
    for (const Grid& g : grids) n_faces += g.topology.n_faces(), n_vertices += g.n_vertices();
    for (const Surface& sf : scene.surfaces()) n_faces += sf.triangles.size(), n_vertices += sf.positions.size();
    if (n_vertices >= invalid_index || n_faces >= invalid_index) throw Error("scene too large to render");
    c.n_vertices = static_cast<Index>(n_vertices);
    c.tri_begin.reserve(n_faces + 1);
    c.face_part.reserve(n_faces);
    c.face_flags.reserve(n_faces);
    c.vertex_value.reserve(n_vertices);
    c.tris.reserve(2 * n_faces);
    if (cell_constant) c.face_side_value.reserve(n_faces);

    Index vbase = 0;
    for (std::size_t gi = 0; gi < grids.size(); ++gi) {
        const Grid& g = grids[gi];
        const Topology& t = g.topology;
        Part p;
        p.positions = g.positions;
        p.topology = &g.topology;
        p.vertex_begin = vbase;
        p.face_begin = static_cast<Index>(c.face_part.size());
        if (g.positions.size() != g.n_vertices())
            throw Error("grid '" + g.name + "' has " + std::to_string(g.positions.size()) +
                        " positions for " + std::to_string(g.n_vertices()) + " vertices");
        // The field: per vertex, or per cell (averaged to vertices, or kept per cell), read
        // by the rule every command follows (scalar_field: a vector by its magnitude, a
        // component by NAME_x or NAME_K).
        const std::optional<ScalarField> vfield = scalar_field(g.vertex_properties, s.field);
        const std::optional<ScalarField> cfield = scalar_field(g.cell_properties, s.field);
        const auto how = [](const ScalarField& f) {
            return f.from == ScalarField::From::magnitude ? ", magnitude" : f.from == ScalarField::From::component ? ", component" : "";
        };
        if (!vfield && !cfield) {
            // Integer arrays are labels (iblank, tags, ids), named apart: they are not fields;
            // nor are tensors and other tuples by their own name (no one scalar stands for them).
            std::string names, labels, tuples;
            for (const auto* set : {&g.vertex_properties, &g.cell_properties})
                for (const auto& [n, array] : set->all()) {
                    std::string& to = std::holds_alternative<std::vector<std::int32_t>>(array) ? labels
                                      : std::holds_alternative<TupleArray>(array)              ? tuples
                                                                                               : names;
                    to += (to.empty() ? "" : ", ") + n + (set == &g.cell_properties ? " (cell)" : "");
                }
            throw Error("grid '" + g.name + "' has no field '" + s.field + "'; it has: " +
                        (names.empty() ? std::string("none") : names) +
                        (labels.empty() ? std::string() : "; integer labels, not fields: " + labels) +
                        (tuples.empty() ? std::string()
                                        : "; arrays of several components (tensors), one component a field as NAME_0, "
                                          "NAME_1, ...: " + tuples));
        }
        // A vertex field is used as it is; "constant per cell" applies to cell fields only.
        p.cell_constant = cell_constant && cfield;
        c.cell_value.emplace_back();
        if (p.cell_constant)
            for (double v : cfield->values) c.cell_value.back().push_back(static_cast<float>(v));
        std::vector<double> averaged;  // a cell field averaged to the vertices
        std::span<const double> vertex_values;
        if (vfield && !p.cell_constant) {
            vertex_values = vfield->values;
            c.association.push_back(std::string("vertex") + how(*vfield));
        } else {
            const std::span<const double> cv = cfield->values;
            averaged.assign(g.n_vertices(), 0.0);
            std::vector<Index> count(g.n_vertices(), 0);
            for (Index ci = 0; ci < t.n_cells(); ++ci)
                for (Index v : t.cell_vertices(CellHandle(ci))) averaged[v] += cv[ci], ++count[v];
            for (Index v = 0; v < g.n_vertices(); ++v)
                if (count[v]) averaged[v] /= count[v];
            vertex_values = averaged;
            c.association.push_back(std::string("cell") + how(*cfield) + ", " +
                                    (p.cell_constant ? "constant per cell" : "averaged to vertices"));
        }
        c.nonfinite.push_back(p.cell_constant ? check_values(g, s.field, cfield->values, "cell")
                                              : check_values(g, s.field, vertex_values, "vertex"));
        for (double v : vertex_values) c.vertex_value.push_back(static_cast<float>(v));

        const std::vector<std::uint8_t>* walls = gi < s.walls.size() && !s.walls[gi].empty() ? &s.walls[gi] : nullptr;
        if (walls && walls->size() != t.n_faces())
            throw Error("grid '" + g.name + "': " + std::to_string(walls->size()) + " wall flags for " +
                        std::to_string(t.n_faces()) + " faces");
        // A face is stored outward from its side-0 cell; when that cell is inverted (a
        // mirrored, left-handed grid) outward is the other way, and the renderer's tests of
        // which side a ray goes into (entry and exit of boundary faces, cell data, empty
        // cells) need it right.
        std::vector<std::uint8_t> inverted(t.n_cells());
        tbb::parallel_for(tbb::blocked_range<Index>(0, t.n_cells(), 4096), [&](const tbb::blocked_range<Index>& r) {
            for (Index ci = r.begin(); ci != r.end(); ++ci) inverted[ci] = is_inverted(g, CellHandle(ci));
        });
        for (Index f = 0; f < t.n_faces(); ++f) {
            c.tri_begin.push_back(static_cast<Index>(c.tris.size()));
            const CellHandle side0 = t.incident_cell(halfface(FaceHandle(f), 0));
            const bool reversed = side0.is_valid() && inverted[side0.idx()];
            split_face(t.face_vertices(FaceHandle(f)), vbase, reversed, c.tris);
            c.face_part.push_back(static_cast<std::uint16_t>(gi));
            std::uint8_t flags = t.is_boundary(FaceHandle(f)) ? face_boundary : 0;
            if (walls && (*walls)[f]) flags |= face_opaque;
            c.face_flags.push_back(flags);
            if (cell_constant && !p.cell_constant) {
                c.face_side_value.push_back({0.0f, 0.0f});
            } else if (cell_constant) {
                const std::span<const double> cv = cfield->values;
                const CellHandle c0 = t.incident_cell(halfface(FaceHandle(f), 0));
                const CellHandle c1 = t.incident_cell(halfface(FaceHandle(f), 1));
                const double v0 = c0.is_valid() ? cv[c0.idx()] : (c1.is_valid() ? cv[c1.idx()] : 0.0);
                const double v1 = c1.is_valid() ? cv[c1.idx()] : v0;
                c.face_side_value.push_back({static_cast<float>(v0), static_cast<float>(v1)});
            }
        }
        p.face_end = static_cast<Index>(c.face_part.size());
        // Empty-space skipping: each face's cells, each cell's value range as rendered.
        const Index cbase = static_cast<Index>(c.cell_range.size());
        for (Index f = 0; f < t.n_faces(); ++f) {
            std::array<Index, 2> cells;
            for (int side = 0; side < 2; ++side) {
                const CellHandle ch = t.incident_cell(halfface(FaceHandle(f), side));
                cells[side] = ch.is_valid() ? cbase + ch.idx() : invalid_index;
            }
            c.face_cells.push_back(cells);
        }
        for (Index ci = 0; ci < t.n_cells(); ++ci) {
            float lo = std::numeric_limits<float>::infinity(), hi = -lo;
            if (p.cell_constant) {
                lo = hi = c.cell_value.back()[ci];
            } else {
                for (Index v : t.cell_vertices(CellHandle(ci))) {
                    const float x = c.vertex_value[vbase + v];
                    lo = std::min(lo, x), hi = std::max(hi, x);
                    if (!std::isfinite(x)) lo = hi = std::numeric_limits<float>::quiet_NaN();
                    if (std::isnan(lo)) break;
                }
            }
            c.cell_range.push_back({lo, hi});
        }
        c.parts.push_back(p);
        vbase += g.n_vertices();
    }
    for (std::size_t si = 0; si < scene.surfaces().size(); ++si) {
        const Surface& sf = scene.surfaces()[si];
        Part p;
        p.positions = sf.positions;
        p.vertex_begin = vbase;
        p.face_begin = static_cast<Index>(c.face_part.size());
        p.surface = true;
        p.rgb = sf.rgb;
        for (const auto& tri : sf.triangles) {
            for (Index v : tri)
                if (v >= sf.positions.size())
                    throw Error("surface '" + sf.name + "': triangle vertex " + std::to_string(v) + " out of range");
            c.tri_begin.push_back(static_cast<Index>(c.tris.size()));
            c.tris.push_back({vbase + tri[0], vbase + tri[1], vbase + tri[2]});
            c.face_part.push_back(static_cast<std::uint16_t>(c.parts.size()));
            c.face_flags.push_back(face_opaque | face_boundary);
            c.face_cells.push_back({invalid_index, invalid_index});
            if (cell_constant) c.face_side_value.push_back({0.0f, 0.0f});
        }
        c.vertex_value.insert(c.vertex_value.end(), sf.positions.size(), 0.0f);
        p.face_end = static_cast<Index>(c.face_part.size());
        c.parts.push_back(p);
        vbase += static_cast<Index>(sf.positions.size());
    }
    if (c.tris.size() >= invalid_index)
        throw Error("scene too large to render: " + std::to_string(c.tris.size()) + " triangles");
    c.tri_begin.push_back(static_cast<Index>(c.tris.size()));
    // Faces with equal triangle counts need no offsets (SceneCache::first_tri).
    const std::size_t n_all = c.face_part.size();
    const Index k = n_all > 0 ? c.tri_begin[1] : 0;
    bool uniform = k > 0;
    for (std::size_t f = 0; f <= n_all && uniform; ++f) uniform = c.tri_begin[f] == f * k;
    if (uniform) {
        c.tris_per_face = k;
        std::vector<Index>().swap(c.tri_begin);
    }
    c.face_active.assign(c.face_part.size(), 1);
    c.setup_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

std::size_t Renderer::n_grids() const { return impl_->cache.n_grids; }
std::size_t Renderer::n_faces() const { return impl_->cache.face_part.size(); }
const std::string& Renderer::field_association(std::size_t grid) const {
    return impl_->cache.association.at(grid);
}
double Renderer::setup_seconds() const { return impl_->cache.setup_seconds; }
std::size_t Renderer::nonfinite_values(std::size_t grid) const { return impl_->cache.nonfinite.at(grid); }

void Renderer::set_face_active(std::size_t grid, std::span<const std::uint8_t> face_active) {
    SceneCache& c = impl_->cache;
    if (grid >= c.n_grids) throw Error("no grid " + std::to_string(grid) + " to mask");
    const Part& p = c.parts[grid];
    const std::size_t n = p.face_end - p.face_begin;
    auto dst = c.face_active.begin() + p.face_begin;
    if (!face_active.empty() && face_active.size() != n)
        throw Error("mask for grid " + std::to_string(grid) + " has " + std::to_string(face_active.size()) +
                    " flags for " + std::to_string(n) + " faces");
    // The version (what the empty-space regions are built for) moves only when a flag does:
    // showing the same level again, as a viewer does every frame, rebuilds nothing.
    bool changed = false;
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint8_t on = face_active.empty() || face_active[i] ? 1 : 0;
        changed |= dst[static_cast<std::ptrdiff_t>(i)] != on;
        dst[static_cast<std::ptrdiff_t>(i)] = on;
    }
    if (!changed) return;
    ++c.mask_version;
    c.n_inactive = static_cast<std::size_t>(std::count(c.face_active.begin(), c.face_active.end(), std::uint8_t{0}));
}

}  // namespace polyvol
