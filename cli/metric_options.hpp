// SPDX-License-Identifier: MIT
#pragma once
/// The error metric's options that `error` and `bench` share (each registers them with its
/// own help text), read into the pipeline's MetricRequest.
#include <string>

#include <CLI/CLI.hpp>

#include "polyvol/pipeline.hpp"

namespace polyvol::cli {

struct MetricOptions {
    double free_stream = 0.0;  ///< --free-stream, when given
    int views = max_error_views;
    int size = 500;
    std::string overlap = "average";

    /// The request of the options given on `cmd`; `gamma` is the scene's --gamma.
    pipeline::MetricRequest request(const CLI::App& cmd, double gamma) const {
        pipeline::MetricRequest r;
        if (cmd.count("--free-stream") > 0) r.free_stream = free_stream;
        r.gamma = gamma;
        r.views = views;
        r.size = size;
        r.render.overlap = parse_overlap_rule(overlap);
        return r;
    }
};

}  // namespace polyvol::cli
