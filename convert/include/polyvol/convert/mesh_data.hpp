// SPDX-License-Identifier: MIT
#pragma once
/// A grid as files hold it: points, cells and fields, without faces. `polyvol convert`
/// passes meshes through in this form, so it never builds the face topology (about 84 bytes
/// and most of the reading time a tetrahedron) that it would not use. Everything else reads
/// Grids, which readers make from MeshData with to_grid.
#include <array>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "polyvol/mesh/grid.hpp"

namespace polyvol {

/// The cells a volume file lists beside its volume cells, which no grid holds: Gmsh and
/// meshio write a mesh's boundary triangles, quads, edges and points into the same .msh,
/// .vtk or .vtu. Readers fill it; load_scene makes the 2D cells an opaque surface of the
/// scene and counts the rest in read_counts (both with a note on stderr).
struct SetAsideCells {
    /// The 2D cells (triangles, quads, pixels, polygons, triangle strips) as triangles over
    /// the mesh's positions, in each cell's own orientation (higher-order ones by corners).
    std::vector<std::array<Index, 3>> triangles;
    std::size_t faces = 0;   ///< 2D cells
    std::size_t lines = 0;   ///< 1D cells (lines, polylines, higher-order edges): dropped
    std::size_t points = 0;  ///< 0D cells (vertices, poly-vertices, Gmsh points): dropped
    /// Linear volume cells that list more points than their corners (the mid-edge nodes of
    /// a 20-point VTK_HEXAHEDRON): (cell type, points listed) -> cells. They are read by
    /// their corners; the points only they use stay in the mesh, unused by any cell (so
    /// vertex fields keep their indices).
    std::map<std::pair<CellType, int>, std::size_t> by_corners;
    /// Whether the file had cell fields: their values on set-aside cells are not kept.
    bool cell_fields = false;

    bool empty() const { return faces == 0 && lines == 0 && points == 0 && by_corners.empty(); }
};

struct MeshData {
    std::string name;
    GridKind kind = GridKind::unstructured;
    std::array<Index, 3> dims{0, 0, 0};  ///< points (ni, nj, nk) of a curvilinear block
    /// positions: n_vertices x 3, in the file's units.
    std::vector<glm::dvec3> positions;
    CellArrays cells;  ///< checked by the reader: vertex counts, indices in range
    PropertySet vertex_properties{"vertex", "vertices"};
    PropertySet cell_properties{"cell", "cells"};
    std::map<std::string, double, std::less<>> attributes;
    std::vector<DatasetArray> dataset_arrays;  ///< as Grid::dataset_arrays
    SetAsideCells set_aside;  ///< what the reader kept apart; emptied by load_scene/load_meshes
    ReadCounts read_counts;   ///< what reading set aside or changed (see read_counts.hpp)
};

/// The Grid of a MeshData: builds its faces; topology errors are raised naming `file`.
Grid to_grid(MeshData mesh, const std::string& file);

/// make_curvilinear_grid's block as a MeshData: the same cells and "iblank" property, no
/// faces. Throws polyvol::Error as make_curvilinear_grid does.
MeshData make_curvilinear_mesh(std::string name, std::array<Index, 3> dims, std::vector<glm::dvec3> positions,
                               std::vector<std::int32_t> iblank = {});

/// A MeshData from a Grid (for readers that make Grids): positions and properties are
/// moved, the cells copied.
MeshData to_mesh_data(Grid grid);

/// What a writer reads of a grid, from a Grid or a MeshData alike (no copies).
struct MeshView {
    MeshView(const Grid& g)
        : name(g.name), kind(g.kind), dims(g.dims), positions(g.positions), cells(g.topology.cells()),
          vertex_properties(g.vertex_properties), cell_properties(g.cell_properties), attributes(g.attributes),
          dataset_arrays(g.dataset_arrays), read_counts(g.read_counts) {}
    MeshView(const MeshData& m)
        : name(m.name), kind(m.kind), dims(m.dims), positions(m.positions), cells(m.cells),
          vertex_properties(m.vertex_properties), cell_properties(m.cell_properties), attributes(m.attributes),
          dataset_arrays(m.dataset_arrays), read_counts(m.read_counts) {}

    const std::string& name;
    GridKind kind;
    std::array<Index, 3> dims;
    std::span<const glm::dvec3> positions;
    const CellArrays& cells;
    const PropertySet& vertex_properties;
    const PropertySet& cell_properties;
    const std::map<std::string, double, std::less<>>& attributes;
    const std::vector<DatasetArray>& dataset_arrays;
    const ReadCounts& read_counts;

    std::size_t n_cells() const { return cells.size(); }
    /// A curvilinear block that still has all its (ni-1)(nj-1)(nk-1) cells.
    bool is_complete_block() const {
        const auto [ni, nj, nk] = dims;
        return kind == GridKind::curvilinear && ni >= 2 && nj >= 2 && nk >= 2 &&
               cells.size() == std::size_t(ni - 1) * (nj - 1) * (nk - 1);
    }
    Bounds bounds() const;
};

}  // namespace polyvol
