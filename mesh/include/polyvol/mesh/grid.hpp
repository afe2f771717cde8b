// SPDX-License-Identifier: MIT
#pragma once
/// A Grid is one volume mesh: topology kernel, positions on top of it, and named fields.
/// Unstructured grids and curvilinear blocks share this one type and one code path; a
/// curvilinear block also remembers its (ni, nj, nk) point dimensions.
#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "polyvol/mesh/properties.hpp"
#include "polyvol/mesh/read_counts.hpp"
#include "polyvol/mesh/topology.hpp"

namespace polyvol {

enum class GridKind { unstructured, curvilinear };

struct Bounds {
    glm::dvec3 min{0.0};
    glm::dvec3 max{0.0};
    bool overlaps(const Bounds& o) const {
        return min.x <= o.max.x && o.min.x <= max.x && min.y <= o.max.y && o.min.y <= max.y &&
               min.z <= o.max.z && o.min.z <= max.z;
    }
};

/// The axis-aligned box of `positions` (a zero box when there are none).
Bounds bounds_of(std::span<const glm::dvec3> positions);

struct ValueRange {
    double min = 0.0;
    double max = 0.0;
};

class Grid {
public:
    Grid() = default;
    /// Takes the cells and positions; builds the faces (throws polyvol::Error on bad cells).
    Grid(std::string name, std::vector<glm::dvec3> positions, CellArrays cells);

    std::string name;
    GridKind kind = GridKind::unstructured;
    /// Point dimensions (ni, nj, nk) of a curvilinear block; zeros otherwise.
    std::array<Index, 3> dims{0, 0, 0};
    Topology topology;
    /// positions: n_vertices x 3, in the file's units.
    std::vector<glm::dvec3> positions;
    PropertySet vertex_properties{"vertex", "vertices"};
    PropertySet face_properties{"face", "faces"};
    PropertySet cell_properties{"cell", "cells"};
    /// Scalars that describe the whole grid, e.g. PLOT3D's free-stream "mach", "alpha",
    /// "reynolds", "time".
    std::map<std::string, double, std::less<>> attributes;
    /// The other whole-grid arrays its file held (VTK FieldData: series, strings).
    std::vector<DatasetArray> dataset_arrays;
    /// What its file held beside the grid or listed differently (see read_counts.hpp).
    ReadCounts read_counts;

    Index n_vertices() const { return topology.n_vertices(); }
    Bounds bounds() const;
    /// Vertex index of (i, j, k) on a curvilinear block.
    Index vertex_at(Index i, Index j, Index k) const { return i + dims[0] * (j + dims[1] * k); }
    /// Total bytes of topology, positions and properties.
    std::size_t bytes() const;
};

/// Min and max of a scalar field; of the magnitude for a vector field. Non-finite values are
/// skipped; std::nullopt when no value is finite.
std::optional<ValueRange> value_range(std::span<const double> values);
std::optional<ValueRange> magnitude_range(std::span<const glm::dvec3> values);

/// The corners, in VTK hexahedron order, of hexahedron (i, j, k) of a block of dims points
/// (i fastest): the one place that orders a block's cells.
constexpr std::array<Index, 8> block_hexahedron(std::array<Index, 3> dims, Index i, Index j, Index k) {
    const auto at = [&](Index a, Index b, Index c) { return a + dims[0] * (b + dims[1] * c); };
    return {at(i, j, k),     at(i + 1, j, k),     at(i + 1, j + 1, k),     at(i, j + 1, k),
            at(i, j, k + 1), at(i + 1, j, k + 1), at(i + 1, j + 1, k + 1), at(i, j + 1, k + 1)};
}

/// A curvilinear block of dims (ni, nj, nk) points, i fastest, as hexahedra in VTK order.
/// iblank (empty, or one per point): 0 blanks a point; a hexahedron with a blanked corner is
/// left out of the grid, so its faces next to the hole become boundary faces. Every other
/// value (1, negative fringe/interface numbers) keeps the point. The iblank array is kept as
/// the vertex property "iblank".
Grid make_curvilinear_grid(std::string name, std::array<Index, 3> dims,
                           std::vector<glm::dvec3> positions, std::vector<std::int32_t> iblank = {});

/// The cells make_curvilinear_grid gives the block, after the same checks (at least 2 points
/// each way, n_positions and the iblank count matching dims), without building its faces:
/// for readers that pass a block on as cells (`polyvol convert`).
CellArrays curvilinear_cells(const std::string& name, std::array<Index, 3> dims, std::size_t n_positions,
                             std::span<const std::int32_t> iblank = {});

}  // namespace polyvol
