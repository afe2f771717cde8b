// SPDX-License-Identifier: MIT
#pragma once
/// PLOT3D grid (xyz), solution (q) and function files.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "polyvol/convert/file_io.hpp"
#include "polyvol/mesh/grid.hpp"

namespace polyvol {

/// What to assume about a PLOT3D file's layout. Every field left empty is detected from
/// the file itself (record markers, dimensions against the file size); a layout the file
/// does not fit is an error naming the file.
struct Plot3dOptions {
    std::optional<Endian> endian;
    std::optional<bool> fortran_records;  ///< int32 record markers around each record
    std::optional<bool> multi_grid;       ///< a grid-count header comes first
    std::optional<int> real_bytes;        ///< 4 (float32) or 8 (float64)
    std::optional<bool> iblank;           ///< an int32 IBLANK array follows the coordinates
    std::optional<bool> ascii;            ///< whitespace-separated text
    double gamma = 1.4;                   ///< ratio of specific heats for derived fields
    /// Names of a function file's variables; default "f0", "f1", ...
    std::vector<std::string> function_names;
};

/// Reads a grid file, its optional Q file (q_path may be empty) and function files, as one
/// curvilinear Grid per block named "<stem>" (single block) or "<stem>/<n>" (n from 1).
std::vector<Grid> read_plot3d(const std::string& grid_path, const std::string& q_path,
                              std::span<const std::string> function_paths,
                              const Plot3dOptions& options = {});

}  // namespace polyvol
