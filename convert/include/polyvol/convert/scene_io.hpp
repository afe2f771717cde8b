// SPDX-License-Identifier: MIT
#pragma once
/// Reading a scene from the command line's input specs.
///
/// A spec is one mesh file, optionally followed by '+' and the files that carry its data:
///   bluntfinxyz.bin+bluntfinq.bin        PLOT3D grid with its Q file
///   wing.xyz+wing.q+wing.f               ... and a function file (.f, .fun, .func)
/// Several specs form one scene, whose grids may overlap.
#include <span>
#include <string>

#include "polyvol/convert/plot3d.hpp"
#include "polyvol/mesh/scene.hpp"

namespace polyvol {

enum class FileFormat { plot3d };

struct LoadOptions {
    /// Forces the format of every spec's main file; detected from the extension otherwise.
    std::optional<FileFormat> format;
    Plot3dOptions plot3d;
};

/// The format a path's extension names, or std::nullopt.
std::optional<FileFormat> format_from_extension(const std::string& path);

/// Reads every spec into one scene. Throws polyvol::Error naming the file at fault.
Scene load_scene(std::span<const std::string> specs, const LoadOptions& options = {});

}  // namespace polyvol
