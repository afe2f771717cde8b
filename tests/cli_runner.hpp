// SPDX-License-Identifier: MIT
#pragma once
/// Runs the built polyvol binary and captures its exit code, stdout and stderr.
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace polyvol::testing {

struct CliResult {
    int code = -1;
    std::string out;
    std::string err;
};

inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
}

/// args are passed through the shell as given (quote them yourself where needed).
inline CliResult run_cli(const std::string& args) {
    const auto dir = std::filesystem::temp_directory_path();
    const std::string tag = std::to_string(::getpid()) + "-" + std::to_string(std::rand());
    const auto out = dir / ("polyvol-cli-" + tag + ".out");
    const auto err = dir / ("polyvol-cli-" + tag + ".err");
    const std::string cmd = std::string(POLYVOL_CLI) + " " + args + " >" + out.string() + " 2>" + err.string() + " </dev/null";
    const int status = std::system(cmd.c_str());
    CliResult r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = slurp(out);
    r.err = slurp(err);
    std::filesystem::remove(out);
    std::filesystem::remove(err);
    return r;
}

inline std::string data(const std::string& name) { return std::string(POLYVOL_DATA_DIR) + "/" + name; }
inline std::string bluntfin_spec() { return data("bluntfinxyz.bin") + "+" + data("bluntfinq.bin"); }

}  // namespace polyvol::testing
