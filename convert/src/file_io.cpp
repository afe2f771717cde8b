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


}  // namespace polyvol
