// SPDX-License-Identifier: MIT
#pragma once
/// Internal to the PLOT3D reader: the values of a file as one stream, whatever its layout.
/// Binary payloads (a whole file, or the payloads of its Fortran records in order) and
/// ASCII tokens are both read in bulk, an array at a time. Positions are counted in
/// "units": bytes of payload for binary, tokens for ASCII.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "polyvol/convert/file_io.hpp"

namespace polyvol::plot3d {

/// A run of payload bytes in the file; logical_begin is its offset in the payload.
struct Segment {
    std::size_t file_begin = 0;
    std::size_t size = 0;
    std::uint64_t logical_begin = 0;
};

/// The result of walking a file's Fortran record markers.
struct RecordScan {
    std::vector<Segment> segments;
    bool complete = false;   ///< the markers chain from the first byte exactly to the end
    bool plausible = false;  ///< the first record looks like a header record
    std::string problem;     ///< why the chain broke, when it did
    std::uint64_t problem_offset = 0;
};

RecordScan scan_records(std::span<const std::uint8_t> bytes, Endian endian, int marker_bytes);

/// Whitespace (or comma) separated tokens in `bytes`.
std::uint64_t count_tokens(std::span<const std::uint8_t> bytes);

class ValueStream {
public:
    /// Binary payload made of `segments` of `bytes`.
    ValueStream(std::span<const std::uint8_t> bytes, std::string file, std::vector<Segment> segments,
                Endian endian, int real_bytes);
    /// ASCII tokens; n_tokens from count_tokens(bytes).
    ValueStream(std::span<const std::uint8_t> bytes, std::string file, std::uint64_t n_tokens);

    bool ascii() const { return ascii_; }
    std::uint64_t int_units() const { return ascii_ ? 1 : 4; }
    std::uint64_t real_units() const { return ascii_ ? 1 : std::uint64_t(real_bytes_); }
    std::uint64_t total() const { return total_; }
    std::uint64_t position() const { return position_; }
    std::uint64_t remaining() const { return total_ - position_; }
    const std::string& file() const { return file_; }

    void rewind();
    void set_real_bytes(int real_bytes) { real_bytes_ = real_bytes; }
    void read_ints(std::size_t n, std::int32_t* out, const char* what);
    void read_reals(std::size_t n, double* out, const char* what);

    /// An error at a unit of the payload: its byte offset in the file, or its line.
    Error error_at(std::uint64_t unit, const std::string& what) const;

private:
    void require(std::size_t n, std::uint64_t unit_size, const char* what) const;
    template <class T, class U>
    void read_binary(std::size_t n, U* out, const char* what);
    template <class U>
    void read_ascii(std::size_t n, U* out, const char* what);

    std::span<const std::uint8_t> bytes_;
    std::string file_;
    bool ascii_ = false;
    std::vector<Segment> segments_;
    Endian endian_ = Endian::big;
    int real_bytes_ = 4;
    std::uint64_t total_ = 0;
    std::uint64_t position_ = 0;
    std::size_t segment_ = 0;     ///< binary: current segment
    std::size_t in_segment_ = 0;  ///< binary: bytes consumed of it
    std::size_t cursor_ = 0;      ///< ASCII: byte offset of the next token search
};

}  // namespace polyvol::plot3d
