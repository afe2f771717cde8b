// SPDX-License-Identifier: MIT
#include "polyvol/convert/file_io.hpp"

#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <cstring>

namespace polyvol {

std::vector<std::uint8_t> read_file_bytes(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw Error(std::string("cannot open: ") + std::strerror(errno), path);
    // One allocation of the file's size and one read; a file that changes size while it is
    // read is still read to its end.
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    std::vector<std::uint8_t> bytes(ec ? 0 : static_cast<std::size_t>(size));
    std::size_t n = bytes.empty() ? 0 : std::fread(bytes.data(), 1, bytes.size(), f);
    bytes.resize(n);
    std::uint8_t buf[1 << 16];
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) bytes.insert(bytes.end(), buf, buf + n);
    const bool failed = std::ferror(f) != 0;
    std::fclose(f);
    if (failed) throw Error("read error", path, Error::Where::byte, bytes.size());
    return bytes;
}


}  // namespace polyvol
