// SPDX-License-Identifier: MIT
#pragma once
/// The one way polyvol writes a file: into PATH.tmp-XXXXXX beside `path`, then renamed over
/// `path`, so a failed write never leaves a half-written output. Shared by every writer
/// (meshes in convert/, images in render/), which is why it lives in the base module.
#include <cstdio>
#include <functional>
#include <string>

namespace polyvol {

/// Writes through `fill`; if `fill` throws or any write fails, the temporary file is
/// removed, `path` is left untouched and polyvol::Error (naming `path`) propagates.
void write_file_atomically(const std::string& path, const std::function<void(std::FILE*)>& fill);

/// Before any work: throws polyvol::Error (naming `path` and `option`) unless a file can be
/// written at `path`: its directory exists and is writable, and `path` is not a directory.
/// Commands check every output so that a long run does not fail at its end.
void check_output_file(const std::string& path, const std::string& option);

/// The same for a directory a command will create (or fill): it is a writable directory, or
/// its nearest existing ancestor is, with no file in the way.
void check_output_directory(const std::string& path, const std::string& option);

}  // namespace polyvol
