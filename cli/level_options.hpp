// SPDX-License-Identifier: MIT
#pragma once
/// The decimation options `decimate`, `render --decimate` and `error` share, registered on a
/// command and read into the pipeline's LevelRequest.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "polyvol/pipeline.hpp"

namespace polyvol::cli {

struct LevelOptions {
    std::string strategy;  ///< the command's own option: --strategy or --decimate; "" = none
    int buckets = 0;
    std::vector<double> boundaries;
    std::vector<int> use;
    double target = 0.0;
    double max_error = 0.0;
    std::vector<std::string> keep;
    double tolerance = 0.01;
    double linear = 0.0;
    bool isolated = false;

    /// Registers --buckets, --boundaries, --use, --target, --max-error, --keep, --tolerance, --linear and --isolated.
    void add_to(CLI::App& cmd);
    /// The request of the options given on `cmd` (call in its callback); parses --keep.
    pipeline::LevelRequest request(const CLI::App& cmd) const;
};

}  // namespace polyvol::cli
