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

}  // namespace polyvol
