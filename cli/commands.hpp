// SPDX-License-Identifier: MIT
#pragma once
/// Each polyvol command registers itself on the app; its callback does the work and throws
/// polyvol::Error on failure, which main() turns into one message and exit code 2.
#include <CLI/CLI.hpp>

namespace polyvol::cli {

void add_info_command(CLI::App& app);
void add_convert_command(CLI::App& app);
void add_decimate_command(CLI::App& app);
void add_render_command(CLI::App& app);
void add_error_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_tetrahedralize_command(CLI::App& app);
void add_serve_command(CLI::App& app);

}  // namespace polyvol::cli
