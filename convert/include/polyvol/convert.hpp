// SPDX-License-Identifier: MIT
#pragma once
/// polyvol::convert — files in and out.
/// - file_io: whole-file reads with byte-offset errors, atomic writes (temp file + rename).
/// - plot3d: PLOT3D grid, Q and function files in every layout.
/// - scene_io: input specs ("grid.xyz+grid.q") to a Scene.
/// - tetrahedralize: curvilinear blocks split into conforming tetrahedra.
#include "polyvol/convert/file_io.hpp"
#include "polyvol/convert/plot3d.hpp"
#include "polyvol/convert/scene_io.hpp"
#include "polyvol/convert/tetrahedralize.hpp"
