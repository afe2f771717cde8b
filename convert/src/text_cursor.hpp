// SPDX-License-Identifier: MIT
#pragma once
/// Internal to convert/: a whitespace tokenizer over a whole-file buffer that knows the line
/// and byte offset of every token, for the ASCII parts of mesh formats. Numbers are parsed
/// with std::from_chars (no locale, no allocation). Binary formats with text headers (VTK
/// legacy, Gmsh) switch it to report byte offsets and read raw blocks with ByteCursor.
#include <cctype>
#include <charconv>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>

#include "polyvol/mesh/error.hpp"

namespace polyvol::detail {

inline bool iequals(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (std::toupper(static_cast<unsigned char>(a[i])) != std::toupper(static_cast<unsigned char>(b[i])))
            return false;
    return true;
}

class TextCursor {
public:
    TextCursor(std::span<const std::uint8_t> bytes, std::string file, char comment = '\0')
        : p_(reinterpret_cast<const char*>(bytes.data())), n_(bytes.size()), file_(std::move(file)),
          comment_(comment) {}

    const std::string& file() const { return file_; }
    std::size_t offset() const { return pos_; }
    std::uint64_t line() const { return line_; }
    std::size_t size() const { return n_; }
    const char* data() const { return p_; }
    /// Report byte offsets instead of lines (once binary data has been met, lines mean nothing).
    void report_bytes(bool on) { bytes_ = on; }

    /// Skips whitespace (and comments); true when nothing but whitespace is left.
    bool at_end() {
        skip_space();
        return pos_ >= n_;
    }

    /// The next whitespace-separated token; an error at the end of the file.
    std::string_view token(const char* what = "a token") {
        skip_space();
        if (pos_ >= n_) {
            // In a text file the place worth naming is the last line that had something on it.
            const std::string msg = std::string("file ends early: expected ") + what;
            if (bytes_) fail(msg);
            throw Error::at_line(msg, file_, tok_line_);
        }
        tok_pos_ = pos_;
        tok_line_ = line_;
        const std::size_t b = pos_;
        while (pos_ < n_ && !is_space(p_[pos_])) ++pos_;
        return {p_ + b, pos_ - b};
    }
    std::string_view peek() {
        skip_space();
        const std::size_t b = pos_;
        std::size_t e = b;
        while (e < n_ && !is_space(p_[e])) ++e;
        return {p_ + b, e - b};
    }

    /// The next token as a number of type T; an error naming `what` when it is not one.
    template <class T>
    T number(const char* what = "a number") {
        std::string_view t = token(what);
        T v{};
        if (!parse(t, v))
            fail_at_token(std::string("expected ") + what + ", found '" + std::string(t.substr(0, 40)) + "'");
        return v;
    }

    /// Rest of the current line (without the newline), consuming it and the newline.
    std::string_view rest_of_line() {
        const std::size_t b = pos_;
        while (pos_ < n_ && p_[pos_] != '\n') ++pos_;
        std::size_t e = pos_;
        if (pos_ < n_) ++pos_, ++line_;
        if (e > b && p_[e - 1] == '\r') --e;
        return {p_ + b, e - b};
    }
    /// Skips spaces and tabs, then exactly one line end: where binary data starts.
    void end_line() {
        while (pos_ < n_ && (p_[pos_] == ' ' || p_[pos_] == '\t' || p_[pos_] == '\r')) ++pos_;
        if (pos_ < n_ && p_[pos_] == '\n') ++pos_, ++line_;
    }
    void seek(std::size_t offset) { pos_ = offset; }
    /// Skips spaces and tabs; true when another token follows on the same line.
    bool more_on_line() {
        while (pos_ < n_ && (p_[pos_] == ' ' || p_[pos_] == '\t' || p_[pos_] == '\r')) ++pos_;
        return pos_ < n_ && p_[pos_] != '\n' && p_[pos_] != comment_;
    }
    /// Whether the bytes at the cursor (no whitespace skipped) start with `word`, ignoring case.
    bool at_word(std::string_view word) const {
        if (n_ - pos_ < word.size()) return false;
        for (std::size_t i = 0; i < word.size(); ++i)
            if (std::toupper(static_cast<unsigned char>(p_[pos_ + i])) != std::toupper(static_cast<unsigned char>(word[i])))
                return false;
        return true;
    }

    template <class T>
    static bool parse(std::string_view t, T& v) {
        if (!t.empty() && t.front() == '+') t.remove_prefix(1);
        const char* b = t.data();
        const char* e = b + t.size();
        std::from_chars_result r;
        if constexpr (std::is_floating_point_v<T>) {
            r = std::from_chars(b, e, v, std::chars_format::general);
            // Fortran-style exponents (1.0D+00) appear in some writers' files.
            if (r.ec == std::errc() && r.ptr != e && (*r.ptr == 'd' || *r.ptr == 'D')) {
                std::string s(t);
                s[static_cast<std::size_t>(r.ptr - b)] = 'e';
                r = std::from_chars(s.data(), s.data() + s.size(), v, std::chars_format::general);
                return r.ec == std::errc() && r.ptr == s.data() + s.size();
            }
        } else {
            r = std::from_chars(b, e, v);
        }
        return r.ec == std::errc() && r.ptr == e;
    }

    [[noreturn]] void fail(const std::string& what) const {
        if (bytes_) throw Error::at_byte(what, file_, pos_);
        throw Error::at_line(what, file_, line_);
    }
    /// An error at the start of the last token read.
    [[noreturn]] void fail_at_token(const std::string& what) const {
        if (bytes_) throw Error::at_byte(what, file_, tok_pos_);
        throw Error::at_line(what, file_, tok_line_);
    }

private:
    static bool is_space(char c) { return c == ' ' || c == '\n' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
    void skip_space() {
        while (pos_ < n_) {
            const char c = p_[pos_];
            if (c == '\n') {
                ++line_;
                ++pos_;
            } else if (is_space(c)) {
                ++pos_;
            } else if (comment_ != '\0' && c == comment_) {
                while (pos_ < n_ && p_[pos_] != '\n') ++pos_;
            } else {
                break;
            }
        }
    }

    const char* p_;
    std::size_t n_;
    std::string file_;
    char comment_;
    std::size_t pos_ = 0;
    std::uint64_t line_ = 1;
    std::size_t tok_pos_ = 0;
    std::uint64_t tok_line_ = 1;
    bool bytes_ = false;
};

}  // namespace polyvol::detail
