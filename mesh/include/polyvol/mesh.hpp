// SPDX-License-Identifier: MIT
#pragma once
/// polyvol::mesh — the face form every grid lives in.
/// - Error: the project's one exception type (file and byte or line position).
/// - VertexHandle, FaceHandle, HalfFaceHandle, CellHandle: typed 32-bit indices.
/// - CellType and its descriptor tables (VTK vertex order, outward local faces).
/// - Topology: faces stored once, half-faces 2f / 2f+1, boundary, vertex-neighbour CSR.
/// - PropertySet: named typed arrays per vertex, face and cell.
/// - Grid (unstructured or curvilinear block), make_curvilinear_grid, Surface, Scene.
/// - cell_volume, check_cell_volumes: signed volumes, flat and inverted cells.
#include "polyvol/mesh/cell_types.hpp"
#include "polyvol/mesh/cell_volume.hpp"
#include "polyvol/mesh/error.hpp"
#include "polyvol/mesh/grid.hpp"
#include "polyvol/mesh/handles.hpp"
#include "polyvol/mesh/properties.hpp"
#include "polyvol/mesh/ragged_array.hpp"
#include "polyvol/mesh/read_counts.hpp"
#include "polyvol/mesh/scene.hpp"
#include "polyvol/mesh/surface.hpp"
#include "polyvol/mesh/topology.hpp"
