// SPDX-License-Identifier: MIT
#pragma once
/// File discipline shared by every reader and writer: whole-file reads with a cursor that
/// reports the byte offset of what went wrong, endianness, and writes that go to a temporary
/// file renamed into place, so a failed write leaves no half-written output.
#include <bit>
#include <cstdint>
#include <cstring>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "polyvol/mesh/atomic_file.hpp"
#include "polyvol/mesh/error.hpp"

namespace polyvol {

/// The whole file's bytes. Throws polyvol::Error naming the file when it cannot be read.
std::vector<std::uint8_t> read_file_bytes(const std::string& path);

/// The whole file's bytes, mapped read-only rather than copied: readers of large meshes
/// parse the page cache in place (no fresh buffer to fault in, no copy). Reads the file
/// into memory where it cannot be mapped (a pipe, an empty file). Throws polyvol::Error
/// naming the file when it cannot be read.
class MappedFile {
public:
    explicit MappedFile(const std::string& path);
    MappedFile(MappedFile&& o) noexcept;
    MappedFile& operator=(MappedFile&&) = delete;
    MappedFile(const MappedFile&) = delete;
    ~MappedFile();

    const std::uint8_t* data() const { return data_; }
    std::size_t size() const { return size_; }
    const std::uint8_t* begin() const { return data_; }
    const std::uint8_t* end() const { return data_ + size_; }
    /// Lets the pages before `offset` go from the process's memory (a reader that has
    /// parsed them); reading them again maps them again from the file, so nothing changes
    /// but the resident size.
    void drop_before(std::size_t offset) const { drop(0, offset); }
    /// The same for the whole pages inside [from, to).
    void drop(std::size_t from, std::size_t to) const;

private:
    const std::uint8_t* data_ = nullptr;
    std::size_t size_ = 0;
    bool mapped_ = false;
    std::vector<std::uint8_t> copy_;  ///< when not mapped
};


enum class Endian { little, big };
inline constexpr Endian native_endian =
    std::endian::native == std::endian::little ? Endian::little : Endian::big;

template <class T>
T byteswap_value(T v) {
    static_assert(std::is_trivially_copyable_v<T>);
    // Through the same-width unsigned integer and the compiler's byte swap (one instruction;
    // the byte loop was 8 % of reading a big-endian VTK file). C++23 has std::byteswap.
    const auto swap = [&]<class U>(U u) {
        std::memcpy(&u, &v, sizeof(T));
        if constexpr (sizeof(U) == 2) u = __builtin_bswap16(u);
        else if constexpr (sizeof(U) == 4) u = __builtin_bswap32(u);
        else u = __builtin_bswap64(u);
        std::memcpy(&v, &u, sizeof(T));
        return v;
    };
    if constexpr (sizeof(T) == 1) return v;
    else if constexpr (sizeof(T) == 2) return swap(std::uint16_t{});
    else if constexpr (sizeof(T) == 4) return swap(std::uint32_t{});
    else if constexpr (sizeof(T) == 8) return swap(std::uint64_t{});
    else {
        unsigned char b[sizeof(T)];
        std::memcpy(b, &v, sizeof(T));
        for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
        std::memcpy(&v, b, sizeof(T));
        return v;
    }
}

/// Reads typed values out of a byte buffer; every failure names the file and byte offset.
class ByteCursor {
public:
    ByteCursor(std::span<const std::uint8_t> bytes, std::string file, Endian endian = native_endian)
        : bytes_(bytes), file_(std::move(file)), endian_(endian) {}

    std::size_t offset() const { return offset_; }
    std::size_t remaining() const { return bytes_.size() - offset_; }
    std::size_t size() const { return bytes_.size(); }
    void seek(std::size_t offset) {
        if (offset > bytes_.size()) fail("seek past the end of the file", offset);
        offset_ = offset;
    }
    void skip(std::size_t n) { require(n, "bytes"); offset_ += n; }
    Endian endian() const { return endian_; }
    void set_endian(Endian e) { endian_ = e; }
    const std::string& file() const { return file_; }

    template <class T>
    T read(const char* what = "value") {
        require(sizeof(T), what);
        T v;
        std::memcpy(&v, bytes_.data() + offset_, sizeof(T));
        offset_ += sizeof(T);
        return endian_ == native_endian ? v : byteswap_value(v);
    }
    /// Reads `n` values of type T into out (converted to U).
    template <class T, class U>
    void read_array(std::size_t n, U* out, const char* what = "array") {
        if (n > remaining() / sizeof(T)) require(n * sizeof(T), what);
        const std::uint8_t* p = bytes_.data() + offset_;
        const bool swap = endian_ != native_endian;
        for (std::size_t i = 0; i < n; ++i) {
            T v;
            std::memcpy(&v, p + i * sizeof(T), sizeof(T));
            out[i] = static_cast<U>(swap ? byteswap_value(v) : v);
        }
        offset_ += n * sizeof(T);
    }

    [[noreturn]] void fail(const std::string& what) const { fail(what, offset_); }
    [[noreturn]] void fail(const std::string& what, std::size_t at) const {
        throw Error::at_byte(what, file_, at);
    }

private:
    void require(std::size_t n, const char* what) const {
        if (n > remaining())
            fail(std::string("file ends early: reading ") + what + " needs " + std::to_string(n) +
                 " bytes, " + std::to_string(remaining()) + " left");
    }

    std::span<const std::uint8_t> bytes_;
    std::string file_;
    Endian endian_;
    std::size_t offset_ = 0;
};

}  // namespace polyvol
