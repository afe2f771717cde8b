// SPDX-License-Identifier: MIT
#pragma once
/// PLOT3D grid (xyz), solution (q) and function files, 3D, single or multi-grid.
///
/// Layout detection (each aspect not forced through Plot3dOptions):
///  - ASCII when the file's first 4 KiB are printable text, binary otherwise.
///  - Fortran records when, in one endianness and marker size (int32, or int64), the
///    markers chain from the first byte exactly to the last, each leading marker equal to
///    its trailing one. The records' payloads are then read as one stream.
///  - Every remaining combination (endianness, single or multi-grid, float32 or float64,
///    IBLANK or not) is tried: its header must give sane dimensions and its data must fit
///    the file. Exact fits win; otherwise, for a whole binary file, the fit with the fewest
///    trailing bytes, if they are zero and fewer than 512 (a disk block) and than one array
///    of the largest block: that is padding (the blunt fin Q file has 484 zero bytes of it),
///    reported in Plot3dFileReport. Anything else left over is an error (the dimensions
///    disagree with the file size). Two equal fits are an error that names the candidate
///    layouts and the option that tells them apart.
///    Whole files cannot always be told apart: a float64 file cut short just past where a
///    float32 reading of it ends, on zero values, reads as padded float32. Force
///    Plot3dOptions::real_bytes when that matters.
///  - A file that fits only as 2D is rejected: "2D PLOT3D is not supported".
///
/// Q files: per block 4 reals (free-stream Mach, alpha, Reynolds number, time), stored in
/// Grid::attributes as "mach", "alpha", "reynolds", "time"; then density, x/y/z momentum
/// and stagnation energy per unit volume, stored as vertex properties "density",
/// "momentum" (dvec3) and "energy". Derived vertex properties, with gamma from
/// Plot3dOptions::gamma:
///   "velocity"           = momentum / density                         (dvec3)
///   "velocity_magnitude" = |velocity|
///   "pressure"           = (gamma - 1) (energy - 0.5 |momentum|^2 / density)
///   "mach"               = |velocity| / sqrt(gamma pressure / density)
/// Non-physical values are computed as they come, so negative density or pressure stays
/// visible; a derived value is NaN only where its formula is undefined: velocity,
/// velocity_magnitude and pressure where density == 0, mach where
/// gamma pressure / density <= 0 (no real, positive speed of sound) or is not finite.
///
/// Function files: per block dims (ni, nj, nk, nvar), then nvar arrays, stored as scalar
/// vertex properties named by Plot3dOptions::function_names, else by the names file beside
/// the function file (its stem with ".nam", one name a line, as write_plot3d_function writes
/// it), else "f0", "f1", ... numbered on across several function files.
///
/// Every failure is a polyvol::Error naming the file and the byte offset (binary) or line
/// (ASCII).
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "polyvol/convert/file_io.hpp"
#include "polyvol/convert/mesh_data.hpp"
#include "polyvol/mesh/grid.hpp"

namespace polyvol {

/// What to assume about a PLOT3D file's layout. Every field left empty is detected from
/// the file itself (record markers, dimensions against the file size); a layout the file
/// does not fit is an error naming the file.
struct Plot3dOptions {
    std::optional<Endian> endian;
    std::optional<bool> fortran_records;     ///< record markers around each record
    std::optional<int> record_marker_bytes;  ///< 4 (int32, usual) or 8, with fortran_records
    std::optional<bool> multi_grid;          ///< a grid-count header comes first
    std::optional<int> real_bytes;           ///< 4 (float32) or 8 (float64)
    std::optional<bool> iblank;              ///< an int32 IBLANK array follows the coordinates
    std::optional<bool> ascii;               ///< whitespace-separated text
    double gamma = 1.4;                      ///< ratio of specific heats for derived fields
    /// Names of the function files' variables, in file then variable order;
    /// default "f0", "f1", ...
    std::vector<std::string> function_names;
};

enum class Plot3dFileKind { grid, q, function };

/// One concrete layout: what the reader found or what the writer writes.
struct Plot3dLayout {
    bool ascii = false;
    Endian endian = Endian::big;  ///< binary only
    int record_marker_bytes = 0;  ///< 0: whole file (no markers); 4 or 8: Fortran records
    bool multi_grid = false;
    int real_bytes = 4;   ///< binary only: 4 or 8; ASCII writes float64 digits when 8
    bool iblank = false;  ///< grid files only
    bool operator==(const Plot3dLayout&) const = default;
};

/// E.g. "big-endian, whole file, single grid, float32, no IBLANK".
std::string describe(const Plot3dLayout& layout, Plot3dFileKind kind = Plot3dFileKind::grid);

/// What the reader made of one file.
struct Plot3dFileReport {
    std::string path;
    Plot3dFileKind kind = Plot3dFileKind::grid;
    Plot3dLayout layout;
    std::uint64_t trailing = 0;  ///< zero padding bytes after the data, ignored (whole binary files)
    std::string note;            ///< the layout in words, and the trailing bytes if any
};

struct Plot3dData {
    std::vector<Grid> grids;
    std::vector<Plot3dFileReport> files;  ///< grid file, then Q, then function files
};

/// The layout of one file as the reader would choose it. Throws polyvol::Error.
Plot3dFileReport detect_plot3d_layout(const std::string& path, Plot3dFileKind kind,
                                      const Plot3dOptions& options = {});

/// Reads a grid file, its optional Q file (q_path may be empty) and function files, as one
/// curvilinear Grid per block named "<stem>" (single block) or "<stem>/<n>" (n from 1),
/// stem being the grid file's name without extension. IBLANK, when present, is passed to
/// make_curvilinear_grid (hexahedra with a blanked corner are left out).
Plot3dData read_plot3d_data(const std::string& grid_path, const std::string& q_path,
                            std::span<const std::string> function_paths, const Plot3dOptions& options = {});

/// The blocks as MeshData, without faces (for `polyvol convert`), and without the reports.
std::vector<MeshData> read_plot3d_meshes(const std::string& grid_path, const std::string& q_path,
                                         std::span<const std::string> function_paths,
                                         const Plot3dOptions& options = {});

/// read_plot3d_data without the reports.
std::vector<Grid> read_plot3d(const std::string& grid_path, const std::string& q_path,
                              std::span<const std::string> function_paths, const Plot3dOptions& options = {});

/// The free-stream value of a Q-file field in PLOT3D's non-dimensionalisation (free-stream
/// density and speed of sound 1, flow speed = the Mach number of the grid's "mach"
/// attribute): density and its aliases 1; "pressure" 1 / gamma; "velocity_magnitude",
/// "momentum" (as its magnitude) and "mach" M; "energy" 1 / (gamma (gamma - 1)) + M^2 / 2.
/// Empty for another field, or for a grid without the "mach" attribute (no Q file).
std::optional<double> plot3d_free_stream(const Grid& grid, std::string_view field, double gamma = 1.4);

/// Writes curvilinear grids as a PLOT3D grid file and, when q_path is not empty, a Q file
/// from their "density", "momentum", "energy" vertex properties and "mach", "alpha",
/// "reynolds", "time" attributes (a missing attribute is written as 0). With
/// layout.iblank the "iblank" vertex property is written (1 everywhere when missing).
/// Several grids need layout.multi_grid. Files are written atomically; throws
/// polyvol::Error naming the file.
void write_plot3d(const std::string& xyz_path, const std::string& q_path, std::span<const Grid> grids,
                  const Plot3dLayout& layout);

/// Writes the named vertex properties of curvilinear grids as a function file: a scalar as one
/// variable, a vector as three (NAME_x, NAME_y, NAME_z), and their names one a line in a names
/// file beside it (the function file's stem with ".nam"), which read_plot3d_meshes reads back
/// when no function names are given.
void write_plot3d_function(const std::string& path, std::span<const Grid> grids,
                           std::span<const std::string> fields, const Plot3dLayout& layout);
/// The variable names write_plot3d_function gives `fields` (vectors as three).
std::vector<std::string> plot3d_function_variables(std::span<const Grid> grids, std::span<const std::string> fields);

}  // namespace polyvol
