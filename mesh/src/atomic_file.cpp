// SPDX-License-Identifier: MIT
#include "polyvol/mesh/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <random>

#include "polyvol/mesh/error.hpp"

namespace polyvol {

void write_file_atomically(const std::string& path, const std::function<void(std::FILE*)>& fill) {
    std::random_device rd;
    const std::string tmp = path + ".tmp-" + std::to_string(rd() % 1000000);
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw Error(std::string("cannot write: ") + std::strerror(errno), path);
    try {
        fill(f);
        if (std::fflush(f) != 0 || std::ferror(f)) throw Error("write error", path);
    } catch (...) {
        std::fclose(f);
        std::remove(tmp.c_str());
        throw;
    }
    if (std::fclose(f) != 0) {
        std::remove(tmp.c_str());
        throw Error("write error on close", path);
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::remove(tmp.c_str());
        throw Error("cannot rename the written file into place: " + ec.message(), path);
    }
}

}  // namespace polyvol
