// SPDX-License-Identifier: MIT
#include "polyvol/convert/file_io.hpp"

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <random>

namespace polyvol {

std::vector<std::uint8_t> read_file_bytes(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw Error(std::string("cannot open: ") + std::strerror(errno), path);
    std::vector<std::uint8_t> bytes;
    std::uint8_t buf[1 << 16];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) bytes.insert(bytes.end(), buf, buf + n);
    const bool failed = std::ferror(f) != 0;
    std::fclose(f);
    if (failed) throw Error("read error", path, Error::Where::byte, bytes.size());
    return bytes;
}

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
