// SPDX-License-Identifier: MIT
#pragma once
/// Progress of long work on a terminal: "what 3/8" rewritten in place on stderr. Silent when
/// stderr is not a terminal (scripts, CI, --json consumers), so output stays clean there.
#include <unistd.h>

#include <cstdio>
#include <string>

namespace polyvol::cli {

class Progress {
public:
    Progress(std::string what, std::size_t total)
        : what_(std::move(what)), total_(total), on_(total > 1 && ::isatty(STDERR_FILENO) == 1) {}
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;
    ~Progress() {
        if (on_ && shown_) std::fprintf(stderr, "\r%*s\r", int(what_.size()) + 24, "");
    }
    void step(std::size_t done) {
        if (!on_) return;
        std::fprintf(stderr, "\r%s %zu/%zu", what_.c_str(), done, total_);
        std::fflush(stderr);
        shown_ = true;
    }

private:
    std::string what_;
    std::size_t total_;
    bool on_;
    bool shown_ = false;
};

}  // namespace polyvol::cli
