// SPDX-License-Identifier: MIT
#pragma once
/// Internal to convert/: every file format's cell type codes and vertex orders, in one place.
/// polyvol stores VTK's vertex order (see mesh/cell_types.hpp); the tables below say where
/// each VTK-order vertex sits in the other formats' element lists.
///
/// Wedges are where formats disagree. VTK numbers its wedge so that the triangle (0, 1, 2)
/// faces away from (3, 4, 5); Gmsh's prism has (0, 1, 2) counter-clockwise seen from the
/// opposite triangle's side (its normal points at it). Copying the vertex list
/// unchanged turns every wedge inside out (meshio did this for years), and a round trip
/// through one format cannot notice: the orientation tests check volumes geometrically.
#include <array>
#include <cstdint>
#include <optional>

#include "polyvol/mesh/cell_types.hpp"

namespace polyvol::detail {

struct FileCellType {
    CellType type;
    int n_nodes;    ///< nodes the file lists for the element
    bool quadratic; ///< higher order: the corners come first and are the only ones kept
};

// ---- VTK: codes 10, 12, 13, 14, 42; quadratic 24, 25, 26, 27 (and 29/32 hex27, wedge18).
constexpr int vtk_code(CellType t) {
    switch (t) {
        case CellType::tetrahedron: return 10;
        case CellType::hexahedron: return 12;
        case CellType::wedge: return 13;
        case CellType::pyramid: return 14;
        case CellType::polyhedron: return 42;
    }
    return 0;
}
/// n_nodes is 0 for a polyhedron (its length is in the file).
constexpr std::optional<FileCellType> from_vtk_code(long code) {
    switch (code) {
        case 10: return FileCellType{CellType::tetrahedron, 4, false};
        case 12: return FileCellType{CellType::hexahedron, 8, false};
        case 13: return FileCellType{CellType::wedge, 6, false};
        case 14: return FileCellType{CellType::pyramid, 5, false};
        case 42: return FileCellType{CellType::polyhedron, 0, false};
        case 24: return FileCellType{CellType::tetrahedron, 10, true};
        case 25: return FileCellType{CellType::hexahedron, 20, true};
        case 26: return FileCellType{CellType::wedge, 15, true};
        case 27: return FileCellType{CellType::pyramid, 13, true};
        case 29: return FileCellType{CellType::hexahedron, 27, true};
        case 32: return FileCellType{CellType::wedge, 18, true};
        default: return std::nullopt;
    }
}

// ---- Gmsh element types (MSH 2.2 and 4.1 share them).
constexpr int gmsh_code(CellType t) {
    switch (t) {
        case CellType::tetrahedron: return 4;
        case CellType::hexahedron: return 5;
        case CellType::wedge: return 6;
        case CellType::pyramid: return 7;
        case CellType::polyhedron: break;
    }
    return 0;
}
constexpr std::optional<FileCellType> from_gmsh_code(long code) {
    switch (code) {
        case 4: return FileCellType{CellType::tetrahedron, 4, false};
        case 5: return FileCellType{CellType::hexahedron, 8, false};
        case 6: return FileCellType{CellType::wedge, 6, false};
        case 7: return FileCellType{CellType::pyramid, 5, false};
        case 11: return FileCellType{CellType::tetrahedron, 10, true};
        case 12: return FileCellType{CellType::hexahedron, 27, true};
        case 13: return FileCellType{CellType::wedge, 18, true};
        case 14: return FileCellType{CellType::pyramid, 14, true};
        case 17: return FileCellType{CellType::hexahedron, 20, true};
        case 18: return FileCellType{CellType::wedge, 15, true};
        case 19: return FileCellType{CellType::pyramid, 13, true};
        case 29: return FileCellType{CellType::tetrahedron, 20, true};
        case 92: return FileCellType{CellType::hexahedron, 64, true};
        default: return std::nullopt;
    }
}
/// vtk_from_X[t][k]: the position in format X's corner list of VTK-order vertex k.
/// (Identity where the formats agree; only the wedge differs.)
inline constexpr std::array<std::array<int, 8>, 4> vtk_from_gmsh{{
    {0, 1, 2, 3, 0, 0, 0, 0},  // tetrahedron: both (1-0)x(2-0).(3-0) > 0
    {0, 1, 2, 3, 4, 5, 6, 7},  // hexahedron: bottom ccw seen from the top, then top
    {0, 2, 1, 3, 5, 4, 0, 0},  // wedge: Gmsh's bottom triangle runs the other way
    {0, 1, 2, 3, 4, 0, 0, 0},  // pyramid: base ccw seen from the apex in both
}};
/// Medit (libMeshb): the same local order as VTK for all four types, prisms included
/// (SALOME's reader maps Medit's prism and its own through inverse permutations whose product
/// is the identity; ultimaille and VTK-based readers copy them unchanged).
inline constexpr std::array<std::array<int, 8>, 4> vtk_from_medit{{
    {0, 1, 2, 3, 0, 0, 0, 0},
    {0, 1, 2, 3, 4, 5, 6, 7},
    {0, 1, 2, 3, 4, 5, 0, 0},
    {0, 1, 2, 3, 4, 0, 0, 0},
}};

/// CGNS (SIDS) and Exodus II: the finite-element reference elements Gmsh also uses (the
/// wedge's face N1 N3 N2 faces out, so N1 N2 N3 runs counter-clockwise seen from N4 N5 N6).
inline constexpr const std::array<std::array<int, 8>, 4>& vtk_from_cgns = vtk_from_gmsh;
inline constexpr const std::array<std::array<int, 8>, 4>& vtk_from_exodus = vtk_from_gmsh;

/// Copies corners from a format's element list into VTK order (out has n corners).
template <class In, class Out>
void to_vtk_order(const std::array<std::array<int, 8>, 4>& table, CellType t, const In* in, Out* out) {
    const auto& perm = table[static_cast<int>(t)];
    const int n = descriptor(t).n_vertices;
    for (int k = 0; k < n; ++k) out[k] = static_cast<Out>(in[perm[k]]);
}
/// The inverse: VTK order into the format's element list.
template <class In, class Out>
void from_vtk_order(const std::array<std::array<int, 8>, 4>& table, CellType t, const In* in, Out* out) {
    const auto& perm = table[static_cast<int>(t)];
    const int n = descriptor(t).n_vertices;
    for (int k = 0; k < n; ++k) out[perm[k]] = static_cast<Out>(in[k]);
}

}  // namespace polyvol::detail
