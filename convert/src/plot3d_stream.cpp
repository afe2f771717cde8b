// SPDX-License-Identifier: MIT
#include "plot3d_stream.hpp"

#include <algorithm>
#include <charconv>
#include <limits>

namespace polyvol::plot3d {

namespace {

bool is_separator(std::uint8_t c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v' || c == ',';
}

std::int64_t read_marker(std::span<const std::uint8_t> bytes, std::size_t at, Endian endian,
                         int marker_bytes) {
    ByteCursor c(bytes, "", endian);
    c.seek(at);
    return marker_bytes == 8 ? c.read<std::int64_t>() : c.read<std::int32_t>();
}

}  // namespace

RecordScan scan_records(std::span<const std::uint8_t> bytes, Endian endian, int marker_bytes) {
    RecordScan scan;
    const std::size_t m = std::size_t(marker_bytes);
    std::size_t at = 0;
    std::uint64_t logical = 0;
    auto broken = [&](std::string what) {
        scan.problem = std::move(what);
        scan.problem_offset = at;
        return scan;
    };
    while (at < bytes.size()) {
        const std::size_t left = bytes.size() - at;
        if (left < 2 * m)
            return broken("Fortran record marker cut off: " + std::to_string(left) +
                          " bytes left after the last record");
        const std::int64_t lead = read_marker(bytes, at, endian, marker_bytes);
        if (lead < 0) return broken("negative Fortran record length " + std::to_string(lead));
        if (std::uint64_t(lead) > left - 2 * m)
            return broken("Fortran record of " + std::to_string(lead) + " bytes runs past the end" +
                          " of the file (" + std::to_string(left - 2 * m) + " bytes left)");
        const std::size_t size = std::size_t(lead);
        const std::int64_t trail = read_marker(bytes, at + m + size, endian, marker_bytes);
        if (scan.segments.empty())
            scan.plausible = trail == lead && size > 0 && size % 4 == 0 && size <= (1u << 20);
        if (trail != lead)
            return broken("Fortran record markers disagree: the leading one says " + std::to_string(lead) +
                          " bytes, the trailing one (byte " + std::to_string(at + m + size) + ") says " +
                          std::to_string(trail));
        scan.segments.push_back({at + m, size, logical});
        logical += size;
        at += 2 * m + size;
    }
    scan.complete = !scan.segments.empty();
    return scan;
}

std::uint64_t count_tokens(std::span<const std::uint8_t> bytes) {
    std::uint64_t n = 0;
    bool in_token = false;
    for (std::uint8_t c : bytes) {
        const bool sep = is_separator(c);
        n += !sep && !in_token;
        in_token = !sep;
    }
    return n;
}

ValueStream::ValueStream(std::span<const std::uint8_t> bytes, std::string file, std::vector<Segment> segments,
                         Endian endian, int real_bytes)
    : bytes_(bytes),
      file_(std::move(file)),
      segments_(std::move(segments)),
      endian_(endian),
      real_bytes_(real_bytes) {
    for (const Segment& s : segments_) total_ += s.size;
}

ValueStream::ValueStream(std::span<const std::uint8_t> bytes, std::string file, std::uint64_t n_tokens)
    : bytes_(bytes), file_(std::move(file)), ascii_(true), total_(n_tokens) {}

void ValueStream::rewind() {
    position_ = 0;
    segment_ = 0;
    in_segment_ = 0;
    cursor_ = 0;
}

void ValueStream::require(std::size_t n, std::uint64_t unit_size, const char* what) const {
    if (n > remaining() / unit_size) {
        const std::string unit = ascii_ ? " values, " : " bytes, ";
        throw error_at(total_, std::string("file ends early: ") + what + " needs " +
                                   std::to_string(std::uint64_t(n) * unit_size) + unit +
                                   std::to_string(remaining()) + " left");
    }
}

template <class T, class U>
void ValueStream::read_binary(std::size_t n, U* out, const char* what) {
    require(n, sizeof(T), what);
    while (n > 0) {
        const Segment& s = segments_[segment_];
        const std::size_t left = s.size - in_segment_;
        if (left == 0) {
            ++segment_;
            in_segment_ = 0;
            continue;
        }
        const std::size_t k = std::min(n, left / sizeof(T));
        if (k == 0)
            throw error_at(position_,
                           std::string("a value of ") + what + " straddles a Fortran record boundary");
        ByteCursor c(bytes_.subspan(s.file_begin + in_segment_, k * sizeof(T)), file_, endian_);
        c.read_array<T>(k, out, what);
        out += k;
        n -= k;
        in_segment_ += k * sizeof(T);
        position_ += k * sizeof(T);
    }
}

template <class U>
void ValueStream::read_ascii(std::size_t n, U* out, const char* what) {
    require(n, 1, what);
    char buf[64];
    for (std::size_t i = 0; i < n; ++i) {
        while (is_separator(bytes_[cursor_])) ++cursor_;
        std::size_t end = cursor_;
        while (end < bytes_.size() && !is_separator(bytes_[end])) ++end;
        const char* first = reinterpret_cast<const char*>(bytes_.data()) + cursor_;
        const char* last = reinterpret_cast<const char*>(bytes_.data()) + end;
        auto bad = [&](const char* expected) {
            return error_at(position_, std::string("expected ") + expected + " for " + what + ", found '" +
                                           std::string(first, last) + "'");
        };
        if (*first == '+') ++first;
        if constexpr (std::is_same_v<U, double>) {
            // Fortran writes exponents as 1.0D+00; from_chars wants an 'e'.
            const std::size_t len = std::size_t(last - first);
            if (len == 0 || len >= sizeof buf) throw bad("a number");
            std::copy(first, last, buf);
            for (std::size_t c = 0; c < len; ++c)
                if (buf[c] == 'd' || buf[c] == 'D') buf[c] = 'e';
            const auto r = std::from_chars(buf, buf + len, out[i]);
            if (r.ec != std::errc() || r.ptr != buf + len) throw bad("a number");
        } else {
            std::int64_t v = 0;
            const auto r = std::from_chars(first, last, v);
            if (r.ec != std::errc() || r.ptr != last || v < std::numeric_limits<std::int32_t>::min() ||
                v > std::numeric_limits<std::int32_t>::max())
                throw bad("an integer");
            out[i] = static_cast<U>(v);
        }
        cursor_ = end;
        ++position_;
    }
}

void ValueStream::read_ints(std::size_t n, std::int32_t* out, const char* what) {
    if (ascii_)
        read_ascii(n, out, what);
    else
        read_binary<std::int32_t>(n, out, what);
}

void ValueStream::read_reals(std::size_t n, double* out, const char* what) {
    if (ascii_)
        read_ascii(n, out, what);
    else if (real_bytes_ == 8)
        read_binary<double>(n, out, what);
    else
        read_binary<float>(n, out, what);
}

Error ValueStream::error_at(std::uint64_t unit, const std::string& what) const {
    if (ascii_) {
        // Lines are only counted on the way to an error.
        std::uint64_t line = 1, token = 0;
        bool in_token = false;
        for (std::uint8_t c : bytes_) {
            const bool sep = is_separator(c);
            if (!sep && !in_token) {
                if (token == unit) break;
                ++token;
            }
            in_token = !sep;
            line += c == '\n';
        }
        return Error::at_line(what, file_, line);
    }
    std::size_t offset = bytes_.size();
    if (!segments_.empty()) {
        auto it = std::upper_bound(segments_.begin(), segments_.end(), unit,
                                   [](std::uint64_t u, const Segment& s) { return u < s.logical_begin; });
        const Segment& s = *(it - 1);
        offset = s.file_begin + std::size_t(std::min<std::uint64_t>(unit - s.logical_begin, s.size));
    }
    return Error::at_byte(what, file_, offset);
}

}  // namespace polyvol::plot3d
