// SPDX-License-Identifier: MIT
#include "polyvol/mesh/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <unistd.h>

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

namespace {
bool writable_directory(const std::filesystem::path& dir) {
    std::error_code ec;
    return std::filesystem::is_directory(dir, ec) && ::access(dir.c_str(), W_OK) == 0;
}
std::filesystem::path directory_of(const std::string& path) {
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    return parent.empty() ? std::filesystem::path(".") : parent;
}
}  // namespace

void check_output_file(const std::string& path, const std::string& option) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw Error(option + ": is a directory, not a file", path);
    const std::filesystem::path dir = directory_of(path);
    if (!std::filesystem::is_directory(dir, ec))
        throw Error(option + ": cannot write here: directory '" + dir.string() + "' does not exist", path);
    if (!writable_directory(dir))
        throw Error(option + ": cannot write here: directory '" + dir.string() + "' is not writable", path);
}

void check_output_directory(const std::string& path, const std::string& option) {
    std::error_code ec;
    std::filesystem::path p = std::filesystem::absolute(path, ec);
    if (ec) p = path;
    if (std::filesystem::exists(p, ec)) {
        if (!writable_directory(p)) throw Error(option + ": not a writable directory", path);
        return;
    }
    // The nearest ancestor that exists must be a writable directory (then every missing
    // level below it can be made).
    for (std::filesystem::path a = p.parent_path(); !a.empty(); a = a.parent_path()) {
        if (std::filesystem::exists(a, ec)) {
            if (!writable_directory(a))
                throw Error(option + ": cannot create the directory: '" + a.string() + "' is not a writable directory",
                            path);
            return;
        }
        if (a == a.parent_path()) break;
    }
    throw Error(option + ": cannot create the directory", path);
}

}  // namespace polyvol
