// SPDX-License-Identifier: MIT
#pragma once
/// One constexpr descriptor per fixed cell type, in VTK's local vertex order.
/// Every local face lists its vertices counter-clockwise seen from outside a cell of
/// positive volume (so its Newell normal points out of the cell). Readers, writers,
/// face extraction, tetrahedral splitting and the renderer all use these tables.
#include <array>
#include <cstdint>
#include <string_view>

namespace polyvol {

enum class CellType : std::uint8_t { tetrahedron, hexahedron, wedge, pyramid, polyhedron };
inline constexpr int n_cell_types = 5;

struct CellDescriptor {
    std::string_view name;  ///< short name used in `info` and JSON: "tet", "hex", ...
    int n_vertices;
    int n_faces;
    int n_edges;
    std::array<int, 6> face_size;
    std::array<std::array<int, 4>, 6> faces;
    std::array<std::array<int, 2>, 12> edges;
};

inline constexpr CellDescriptor tetrahedron_descriptor{
    "tet", 4, 4, 6,
    {3, 3, 3, 3, 0, 0},
    {{{0, 1, 3, -1}, {1, 2, 3, -1}, {2, 0, 3, -1}, {0, 2, 1, -1}}},
    {{{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}}}};

inline constexpr CellDescriptor hexahedron_descriptor{
    "hex", 8, 6, 12,
    {4, 4, 4, 4, 4, 4},
    {{{0, 4, 7, 3}, {1, 2, 6, 5}, {0, 1, 5, 4}, {3, 7, 6, 2}, {0, 3, 2, 1}, {4, 5, 6, 7}}},
    {{{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6}, {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6},
      {3, 7}}}};

/// VTK's wedge: the triangle (0, 1, 2) has its normal pointing away from (3, 4, 5).
inline constexpr CellDescriptor wedge_descriptor{
    "wedge", 6, 5, 9,
    {3, 3, 4, 4, 4, 0},
    {{{0, 1, 2, -1}, {3, 5, 4, -1}, {0, 3, 4, 1}, {1, 4, 5, 2}, {2, 5, 3, 0}}},
    {{{0, 1}, {1, 2}, {2, 0}, {3, 4}, {4, 5}, {5, 3}, {0, 3}, {1, 4}, {2, 5}}}};

/// VTK's pyramid: base (0, 1, 2, 3) counter-clockwise seen from the apex 4.
inline constexpr CellDescriptor pyramid_descriptor{
    "pyramid", 5, 5, 8,
    {4, 3, 3, 3, 3, 0},
    {{{0, 3, 2, 1}, {0, 1, 4, -1}, {1, 2, 4, -1}, {2, 3, 4, -1}, {3, 0, 4, -1}}},
    {{{0, 1}, {1, 2}, {2, 3}, {3, 0}, {0, 4}, {1, 4}, {2, 4}, {3, 4}}}};

/// A polyhedron has no fixed table: its faces are given with the cell.
inline constexpr CellDescriptor polyhedron_descriptor{"polyhedron", 0, 0, 0, {}, {}, {}};

constexpr const CellDescriptor& descriptor(CellType t) {
    switch (t) {
        case CellType::tetrahedron: return tetrahedron_descriptor;
        case CellType::hexahedron: return hexahedron_descriptor;
        case CellType::wedge: return wedge_descriptor;
        case CellType::pyramid: return pyramid_descriptor;
        case CellType::polyhedron: break;
    }
    return polyhedron_descriptor;
}

constexpr std::string_view cell_type_name(CellType t) { return descriptor(t).name; }

}  // namespace polyvol
