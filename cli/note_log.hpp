// SPDX-License-Identifier: MIT
#pragma once
/// The notes a command gives (its readers', its writers' and its own): each is printed on
/// stderr as it comes, and kept for the command's --json ("notes": [{"file", "text"}]).
#include <nlohmann/json.hpp>

namespace polyvol::cli {

/// Installs the handler that prints and keeps every note; main() calls it once.
void start_note_log();

/// The notes kept so far, in the order they came.
nlohmann::json notes_json();

}  // namespace polyvol::cli
