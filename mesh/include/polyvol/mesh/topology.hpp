// SPDX-License-Identifier: MIT
#pragma once
/// The half-face topology kernel: cells, faces stored once, two half-faces per face
/// (2f and 2f+1), vertex neighbours as CSR. No geometry lives here.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "polyvol/mesh/cell_types.hpp"
#include "polyvol/mesh/handles.hpp"
#include "polyvol/mesh/ragged_array.hpp"

namespace polyvol {

/// The cells of a mesh as flat arrays, as a reader produces them.
/// Fixed types list their vertices in VTK order. A polyhedron lists its distinct vertices
/// in `vertices` and its faces (outward, counter-clockwise seen from outside) as rows of
/// `polyhedron_faces`; `polyhedron_face_count[p]` rows belong to the p-th polyhedron.
struct CellArrays {
    std::vector<CellType> type;
    RaggedArray vertices;
    RaggedArray polyhedron_faces;
    std::vector<Index> polyhedron_face_count;

    std::size_t size() const { return type.size(); }
    void add(CellType t, std::span<const Index> cell_vertices) {
        type.push_back(t);
        vertices.push_back(cell_vertices);
    }
    void add(CellType t, std::initializer_list<Index> cell_vertices) {
        add(t, std::span<const Index>(cell_vertices.begin(), cell_vertices.size()));
    }
    /// A polyhedron from its faces; its vertex list is derived.
    void add_polyhedron(const std::vector<std::vector<Index>>& faces);
    std::size_t bytes() const;
};

class Topology {
public:
    Topology() = default;

    /// Builds faces and half-faces from cells. Throws polyvol::Error on a cell with a wrong
    /// vertex count, a repeated or out-of-range vertex, a face shared by more than two cells,
    /// or two cells using a face with the same orientation (an inverted or repeated cell).
    static Topology from_cells(Index n_vertices, CellArrays cells);

    Index n_vertices() const { return n_vertices_; }
    Index n_cells() const { return static_cast<Index>(cells_.size()); }
    Index n_faces() const { return static_cast<Index>(face_vertices_.size()); }
    Index n_halffaces() const { return 2 * n_faces(); }
    Index n_boundary_faces() const { return n_boundary_faces_; }

    CellType cell_type(CellHandle c) const { return cells_.type[c.idx()]; }
    std::span<const Index> cell_vertices(CellHandle c) const { return cells_.vertices[c.idx()]; }
    /// The cell's half-faces, in the order of its local faces (descriptor table order).
    std::span<const Index> cell_halffaces(CellHandle c) const {
        return cell_halffaces_[c.idx()];
    }
    /// Vertices of face f in the order of half-face 2f (outward from the cell on side 0).
    std::span<const Index> face_vertices(FaceHandle f) const { return face_vertices_[f.idx()]; }
    /// The cell on this side of a face, or an invalid handle on the boundary.
    CellHandle incident_cell(HalfFaceHandle h) const {
        return CellHandle(halfface_cell_[h.idx()]);
    }
    bool is_boundary(HalfFaceHandle h) const { return halfface_cell_[h.idx()] == invalid_index; }
    /// A boundary face has a cell on side 0 only: its outside is half-face 2f+1.
    bool is_boundary(FaceHandle f) const { return is_boundary(halfface(f, 1)); }
    /// A vertex on a boundary face (grid-exterior): decimation always keeps it.
    bool is_exterior(VertexHandle v) const { return vertex_exterior_[v.idx()] != 0; }
    const std::vector<std::uint8_t>& vertex_exterior() const { return vertex_exterior_; }

    /// Vertices sharing a cell with v, ascending, without v. Needs build_vertex_neighbours().
    std::span<const Index> vertex_neighbours(VertexHandle v) const {
        return {neighbour_indices_.data() + neighbour_offsets_[v.idx()],
                neighbour_offsets_[v.idx() + 1] - neighbour_offsets_[v.idx()]};
    }
    bool has_vertex_neighbours() const { return !neighbour_offsets_.empty(); }
    void build_vertex_neighbours();
    void drop_vertex_neighbours();
    const std::vector<Index>& neighbour_offsets() const { return neighbour_offsets_; }
    const std::vector<Index>& neighbour_indices() const { return neighbour_indices_; }

    const CellArrays& cells() const { return cells_; }
    const RaggedArray& face_vertex_array() const { return face_vertices_; }
    /// Rows of cell half-faces; without offsets (is_uniform) when every cell has one face count.
    const RaggedArray& cell_halfface_array() const { return cell_halffaces_; }
    const std::vector<Index>& halfface_cells() const { return halfface_cell_; }

    /// Cells of each type, indexed by CellType.
    std::array<std::size_t, n_cell_types> cell_type_counts() const;
    /// Bytes held by cells, faces, half-faces, exterior flags and neighbour lists.
    std::size_t bytes() const;

private:
    Index n_vertices_ = 0;
    Index n_boundary_faces_ = 0;
    CellArrays cells_;
    RaggedArray cell_halffaces_;
    RaggedArray face_vertices_;
    std::vector<Index> halfface_cell_;
    std::vector<std::uint8_t> vertex_exterior_;
    std::vector<Index> neighbour_offsets_;
    std::vector<Index> neighbour_indices_;
};

}  // namespace polyvol
