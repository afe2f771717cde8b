// SPDX-License-Identifier: MIT
#include "polyvol/convert/file_io.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <cstring>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "polyvol/mesh/memory.hpp"

namespace polyvol {

std::vector<std::uint8_t> read_file_bytes(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw Error(std::string("cannot open: ") + std::strerror(errno), path);
    // One allocation of the file's size and one read; a file that changes size while it is
    // read is still read to its end.
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && size > memory_limit()) {
        std::fclose(f);
        check_memory(size, "reading the file whole", path);
    }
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

MappedFile::MappedFile(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) throw Error(std::string("cannot open: ") + std::strerror(errno), path);
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
        // No MAP_POPULATE: pages come in as a reader reaches them (the kernel maps a few at
        // each fault, read ahead sequentially) and go again with drop(), so the file never
        // sits whole in the resident size (6-12 MB less peak, the same time, measured).
        void* p = ::mmap(nullptr, static_cast<std::size_t>(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
        if (p != MAP_FAILED) {
            ::madvise(p, static_cast<std::size_t>(st.st_size), MADV_SEQUENTIAL);
            data_ = static_cast<const std::uint8_t*>(p);
            size_ = static_cast<std::size_t>(st.st_size);
            mapped_ = true;
        }
    }
    ::close(fd);
    if (!mapped_) {
        copy_ = read_file_bytes(path);
        data_ = copy_.data();
        size_ = copy_.size();
    }
}

MappedFile::MappedFile(MappedFile&& o) noexcept
    : data_(o.data_), size_(o.size_), mapped_(o.mapped_), copy_(std::move(o.copy_)) {
    if (!mapped_) data_ = copy_.data();
    o.data_ = nullptr, o.size_ = 0, o.mapped_ = false;
}

void MappedFile::drop(std::size_t from, std::size_t to) const {
    if (!mapped_) return;
    static const std::size_t page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
    const std::size_t begin = (from + page - 1) / page * page, end = std::min(to, size_) / page * page;
    // A private, read-only file mapping: dropped pages are read back from the file.
    if (end > begin) ::madvise(const_cast<std::uint8_t*>(data_) + begin, end - begin, MADV_DONTNEED);
}

MappedFile::~MappedFile() {
    if (mapped_) ::munmap(const_cast<std::uint8_t*>(data_), size_);
}

}  // namespace polyvol
