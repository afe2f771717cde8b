// SPDX-License-Identifier: MIT
#pragma once
/// Reading a scene from the command line's input specs, and writing grids and scenes.
///
/// A spec is one mesh file, optionally followed by '+' and the files that carry its data:
///   bluntfinxyz.bin+bluntfinq.bin        PLOT3D grid with its Q file
///   wing.xyz+wing.q+wing.f               ... and a function file (.f, .fun, .func)
///   box.mesh+box.sol                     Medit mesh with its solution file
///   box.1.node+box.1.ele                 TetGen nodes and tetrahedra (either names the pair)
/// Several specs form one scene, whose grids may overlap.
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "polyvol/convert/mesh_data.hpp"
#include "polyvol/convert/plot3d.hpp"
#include "polyvol/convert/write_options.hpp"
#include "polyvol/mesh/scene.hpp"

namespace polyvol {

enum class FileFormat {
    plot3d,      ///< .xyz .x .g .grd .p3d .bin (+ .q, .f)
    vtk_legacy,  ///< .vtk
    vtu,         ///< .vtu
    vts,         ///< .vts
    vtm,         ///< .vtm (a scene: one file per grid)
    gmsh,        ///< .msh
    tetgen,      ///< .node + .ele (+ .face)
    off,         ///< .off tetrahedra (read only)
    medit,       ///< .mesh .meshb (+ .sol .solb)
    surface,     ///< .obj .ply .stl, and .off with three counts (or not there yet, to write): an opaque surface of the scene
                 ///< (read), a grid's boundary surface (write); through OpenMesh
    openfoam,    ///< a case directory, its system/controlDict or a .foam file (read only)
    cgns,        ///< .cgns (HDF5 or ADF): every base and zone, structured and unstructured
    exodus,      ///< .exo .e .ex2 Exodus II (read only; one time step, LoadOptions::time)
};

/// Lower-case name used by --from, --format and in messages: "plot3d", "vtk", "vtu", ...
std::string_view format_name(FileFormat f);
/// The format of a --format name, or std::nullopt.
std::optional<FileFormat> format_from_name(std::string_view name);
/// The names format_from_name takes.
std::span<const std::string_view> format_names();

struct LoadOptions {
    /// Forces the format of every spec's main file; detected from the extension otherwise.
    std::optional<FileFormat> format;
    Plot3dOptions plot3d;
    /// The time to read from formats that hold several (OpenFOAM cases, Exodus files):
    /// "latest" (also when empty) or a value that names one. Refused by the others.
    std::string time;
};

/// The format a path's extension names, or std::nullopt.
std::optional<FileFormat> format_from_extension(const std::string& path);

/// Whether a format holds several times, one of which LoadOptions::time chooses.
bool takes_time(FileFormat format);

/// Throws polyvol::Error (naming the file, at byte 0) when the file's first bytes cannot be
/// those of `format` (formats without a signature, such as PLOT3D, always pass).
void check_magic(const std::string& path, FileFormat format);

/// Reads every spec into one scene. Throws polyvol::Error naming the file at fault.
Scene load_scene(std::span<const std::string> specs, const LoadOptions& options = {});

/// Reads every spec as meshes without faces (what `polyvol convert` passes through), named
/// as load_scene names its grids; surfaces (a surface file among the specs, 2D cells beside
/// a volume, a .vtm's PolyData blocks) go to `surfaces` when given. TetGen files are read as a Grid (their
/// .face markers are face properties) that gives up its faces afterwards.
std::vector<MeshData> load_meshes(std::span<const std::string> specs, const LoadOptions& options = {},
                                  std::vector<Surface>* surfaces = nullptr);

/// A surface of the scene that the output format has no place for.
struct SurfaceLeftOut {
    std::string name;
    std::size_t points = 0, triangles = 0;
};

/// What a write put in its file where that differs from the scene it was given.
struct WriteSummary {
    /// A surface file: the points and triangles of the grids' outer boundary, or of the
    /// scene's surfaces joined. Zero for the other formats.
    std::size_t surface_points = 0;
    std::size_t surface_triangles = 0;
    /// The scene's surfaces the file does not hold, each also named in a note: every one
    /// for a volume format but .vtm, and for a surface file written as the grids' boundary.
    std::vector<SurfaceLeftOut> surfaces_not_written;
};

/// Writes meshes: several into one .vtm (with `surfaces` as PolyData blocks), one into any
/// volume format but PLOT3D and surfaces (they need Grids: use write_scene); several in a
/// one-grid format are an error. Surfaces a format cannot hold are noted and listed.
WriteSummary write_meshes(std::span<const MeshView> meshes, const std::string& path, FileFormat format,
                          const WriteOptions& options = {}, std::span<const Surface> surfaces = {});

/// Writes one grid in `format` (see each format's writer for what it carries).
WriteSummary write_grid(const Grid& grid, const std::string& path, FileFormat format, const WriteOptions& options = {});

/// Writes a scene: every grid and surface into one .vtm, or a one-grid scene into any volume
/// format (its surfaces noted as not written);
/// several grids in a one-grid format are an error that suggests .vtm. A surface format
/// takes the grids' outer boundary (boundary_surface: coincident points merged; the scene's
/// surfaces are then left out, with a note), or the scene's surfaces joined into one when it
/// has no grid.
WriteSummary write_scene(const Scene& scene, const std::string& path, FileFormat format, const WriteOptions& options = {});

}  // namespace polyvol
