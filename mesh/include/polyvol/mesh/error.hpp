// SPDX-License-Identifier: MIT
#pragma once
/// The one error type of polyvol: what failed, in which file, and where in it.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

namespace polyvol {

class Error : public std::runtime_error {
public:
    enum class Where { none, byte, line };

    explicit Error(const std::string& what) : std::runtime_error(what), message_(what) {}

    /// `file` may be empty (an in-memory mesh); `position` is a byte offset or line number.
    Error(const std::string& what, std::string file, Where where = Where::none,
          std::uint64_t position = 0)
        : std::runtime_error(format(what, file, where, position)),
          message_(what),
          file_(std::move(file)),
          where_(where),
          position_(position) {}

    static Error at_byte(const std::string& what, const std::string& file, std::uint64_t offset) {
        return Error(what, file, Where::byte, offset);
    }
    static Error at_line(const std::string& what, const std::string& file, std::uint64_t line) {
        return Error(what, file, Where::line, line);
    }

    const std::string& message() const { return message_; }
    const std::string& file() const { return file_; }
    Where where() const { return where_; }
    std::uint64_t position() const { return position_; }

private:
    static std::string format(const std::string& what, const std::string& file, Where where,
                              std::uint64_t position) {
        std::string s;
        if (!file.empty()) {
            s += file;
            if (where == Where::byte) s += ": byte " + std::to_string(position);
            if (where == Where::line) s += ": line " + std::to_string(position);
            s += ": ";
        }
        return s + what;
    }

    std::string message_;
    std::string file_;
    Where where_ = Where::none;
    std::uint64_t position_ = 0;
};

/// Checks deep in the library do not know which option a value came from; this puts the
/// option's name in front of their message ("--size: image size must be WxH ..."), unless the
/// error is about a file (it says where already) or names the option already.
template <class F>
decltype(auto) naming_option(const std::string& option, F&& f) {
    try {
        return std::forward<F>(f)();
    } catch (const Error& e) {
        if (!e.file().empty()) throw;
        if (e.message().rfind(option, 0) == 0) throw;
        throw Error(option + ": " + e.message());
    }
}

}  // namespace polyvol
