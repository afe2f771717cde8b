// SPDX-License-Identifier: MIT
#pragma once
/// The options every command that reads a scene shares: the input specs and how to read them.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "polyvol/pipeline.hpp"

namespace polyvol::cli {

struct SceneOptions {
    std::vector<std::string> inputs;
    std::string format;          ///< input format, --from; "" = by extension
    std::string endian;          ///< "", "little", "big"
    std::string records;         ///< "", "yes", "no"
    int real_bytes = 0;          ///< 0 = detect
    std::string iblank;          ///< "", "yes", "no"
    std::string multi_grid;      ///< "", "yes", "no"
    bool ascii = false;
    double gamma = 1.4;
    std::string time;            ///< --time: "latest" or a value (OpenFOAM, Exodus)

    /// with_inputs = false: the command takes the input specs itself (convert's last
    /// positional is its output).
    void add_to(CLI::App& cmd, bool with_inputs = true);
    LoadOptions load_options() const;
    /// The pipeline's request for these specs; `tetrahedra` is the command's --tetrahedra.
    pipeline::SceneRequest request(bool tetrahedra = false) const;
};

}  // namespace polyvol::cli
