// SPDX-License-Identifier: MIT
#pragma once
/// --max-memory SIZE: the memory guard's budget (polyvol/mesh/memory.hpp) for every command.
#include <string>

#include <CLI/CLI.hpp>

namespace polyvol::cli {

/// "500M", "2G", "1.5GB", "800000000", "80%" (of physical memory) -> bytes. Decimal units
/// (K = 1000); "KiB"/"MiB"/"GiB" are binary. Throws polyvol::Error naming --max-memory.
std::uint64_t parse_memory_size(const std::string& text);

/// Adds --max-memory to `app`; subcommands fall through to it, so it may come before or
/// after the command name.
void add_memory_option(CLI::App& app);

}  // namespace polyvol::cli
