// SPDX-License-Identifier: MIT
#include "polyvol/convert/openfoam.hpp"
#include "polyvol/convert/notes.hpp"
#include "polyvol/mesh/huge_pages.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <system_error>
#include <variant>

#include <libdeflate.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_group.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "byte_buffer.hpp"

namespace polyvol {

namespace {

namespace fs = std::filesystem;

bool is_space(char c) { return c == ' ' || c == '\n' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
bool is_punct(char c) { return c == '(' || c == ')' || c == '{' || c == '}' || c == ';' || c == '[' || c == ']'; }

/// One OpenFOAM file's bytes: mapped, or gunzipped from name.gz.
class FoamBytes {
public:
    explicit FoamBytes(const std::string& path) {
        if (fs::exists(path) || !fs::exists(path + ".gz")) {
            map_ = std::make_unique<MappedFile>(path);
            data_ = map_->data(), size_ = map_->size();
            file_ = path;
            return;
        }
        file_ = path + ".gz";
        const std::vector<std::uint8_t> gz = read_file_bytes(file_);
        if (gz.size() < 18) throw Error::at_byte("file ends early: not a gzip file", file_, gz.size());
        // ISIZE, the last 4 bytes, is the size modulo 2^32; a larger file takes a bigger buffer.
        std::size_t out = std::size_t(gz[gz.size() - 4]) | std::size_t(gz[gz.size() - 3]) << 8 |
                          std::size_t(gz[gz.size() - 2]) << 16 | std::size_t(gz[gz.size() - 1]) << 24;
        std::unique_ptr<libdeflate_decompressor, void (*)(libdeflate_decompressor*)> d(
            libdeflate_alloc_decompressor(), libdeflate_free_decompressor);
        for (;;) {
            copy_.resize(out);
            std::size_t got = 0;
            const auto r = libdeflate_gzip_decompress(d.get(), gz.data(), gz.size(), copy_.data(), copy_.size(), &got);
            if (r == LIBDEFLATE_SUCCESS) {
                copy_.resize(got);
                break;
            }
            if (r != LIBDEFLATE_INSUFFICIENT_SPACE || out > (std::size_t(1) << 40))
                throw Error::at_byte("not a valid gzip stream", file_, 0);
            out += std::size_t(1) << 32;
        }
        data_ = copy_.data(), size_ = copy_.size();
    }
    const std::uint8_t* data() const { return data_; }
    std::size_t size() const { return size_; }
    /// The file named in messages (name.gz when gunzipped).
    const std::string& file() const { return file_; }
    void drop(std::size_t from, std::size_t to) const {
        if (map_) map_->drop(from, to);
    }

private:
    std::unique_ptr<MappedFile> map_;
    std::vector<std::uint8_t> copy_;
    const std::uint8_t* data_ = nullptr;
    std::size_t size_ = 0;
    std::string file_;
};

/// The FoamFile dictionary at the top of every file.
struct FoamHeader {
    std::string cls, object, note;
    bool binary = false;
    int label_bytes = 4;
    int scalar_bytes = 8;
    Endian endian = Endian::little;
    std::uint64_t line = 1;  ///< where the header starts
};

/// Tokens of OpenFOAM's dictionary syntax ('//' and '/* */' comments, punctuation as
/// tokens, quoted strings) over a whole file, with the line of every token; in binary blocks
/// it reads raw values and reports byte offsets.
class FoamCursor {
public:
    explicit FoamCursor(const FoamBytes& b)
        : bytes_(b), p_(reinterpret_cast<const char*>(b.data())), n_(b.size()), file_(b.file()) {}

    const std::string& file() const { return file_; }
    std::size_t offset() const { return pos_; }
    std::size_t bytes_left() const { return n_ - pos_; }
    std::uint64_t line() const { return line_; }

    void skip() {
        while (pos_ < n_) {
            const char c = p_[pos_];
            if (c == '\n') ++line_, ++pos_;
            else if (is_space(c)) ++pos_;
            else if (c == '/' && pos_ + 1 < n_ && p_[pos_ + 1] == '/') {
                while (pos_ < n_ && p_[pos_] != '\n') ++pos_;
            } else if (c == '/' && pos_ + 1 < n_ && p_[pos_ + 1] == '*') {
                const std::uint64_t start = line_;
                pos_ += 2;
                while (pos_ + 1 < n_ && !(p_[pos_] == '*' && p_[pos_ + 1] == '/')) line_ += p_[pos_++] == '\n';
                if (pos_ + 1 >= n_) throw Error::at_line("a '/*' comment is not closed", file_, start);
                pos_ += 2;
            } else break;
        }
    }
    bool at_end() {
        skip();
        return pos_ >= n_;
    }
    char peek() {
        skip();
        return pos_ < n_ ? p_[pos_] : '\0';
    }
    void expect(char c, std::string_view what) {  // a view: no string built per token
        skip();
        if (pos_ >= n_) fail_end(std::string(what));
        if (p_[pos_] != c) fail("expected '" + std::string(1, c) + "' " + std::string(what) + ", found '" + snippet() + "'");
        ++pos_;
    }
    /// A word, a quoted string (without its quotes) or one punctuation character.
    std::string_view word(const std::string& what) {
        skip();
        if (pos_ >= n_) fail_end(what);
        const std::size_t b = pos_;
        if (is_punct(p_[pos_])) return {p_ + pos_++, 1};
        if (p_[pos_] == '"') {
            const std::size_t e = std::string_view(p_, n_).find('"', pos_ + 1);
            if (e == std::string_view::npos) fail("a quoted string is not closed");
            for (std::size_t i = pos_; i < e; ++i) line_ += p_[i] == '\n';
            pos_ = e + 1;
            return {p_ + b + 1, e - b - 1};
        }
        while (pos_ < n_ && !is_space(p_[pos_]) && !is_punct(p_[pos_])) ++pos_;
        return {p_ + b, pos_ - b};
    }
    /// The plain scanners' pieces: spaces, tabs and line ends from p (counting lines), and
    /// 1 to 9 digits at p (false, p anywhere, for none or more).
    void plain_space(std::size_t& p, std::uint64_t& line) const {
        while (p < n_ && (p_[p] == ' ' || p_[p] == '\n' || p_[p] == '\r' || p_[p] == '\t')) line += p_[p++] == '\n';
    }
    bool plain_digits(std::size_t& p, std::uint64_t& v) const {
        const std::size_t b = p;
        v = 0;
        while (p < n_ && p - b < 10 && unsigned(p_[p] - '0') < 10) v = 10 * v + unsigned(p_[p++] - '0');
        return p > b && p - b < 10;
    }

    /// The common form of a label in a list: 1 to 9 digits after white space, then white
    /// space or ')'. Anything else returns false with nothing moved, for number() to read.
    bool plain_label(std::uint64_t& v) {
        std::size_t p = pos_;
        std::uint64_t line = line_;
        plain_space(p, line);
        if (!plain_digits(p, v) || p >= n_ || !(is_space(p_[p]) || p_[p] == ')')) return false;
        pos_ = p;
        line_ = line;
        return true;
    }

    /// The common form of a face, `k(a b ...)`: its labels appended to `out` (k of them), the
    /// cursor past it; text files are mostly this. Anything else (a comment, a sign, a line
    /// break inside, a label of 10 digits or more, one past n_points, k < 3) returns false
    /// with nothing moved or kept, for the general parser to read or name the fault.
    bool plain_face(std::vector<Index>& out, Index n_points) {
        std::size_t p = pos_;
        std::uint64_t line = line_;
        plain_space(p, line);
        std::uint64_t k = 0;
        if (!plain_digits(p, k) || k < 3 || p >= n_ || p_[p] != '(') return false;
        ++p;
        const std::size_t base = out.size();
        for (std::uint64_t i = 0; i < k; ++i) {
            if (i > 0) {
                if (p >= n_ || p_[p] != ' ') break;
                while (p < n_ && p_[p] == ' ') ++p;
            }
            std::uint64_t v = 0;
            if (!plain_digits(p, v) || v >= n_points) break;
            out.push_back(static_cast<Index>(v));
        }
        if (out.size() - base != k || p >= n_ || p_[p] != ')') {
            out.resize(base);
            return false;
        }
        pos_ = p + 1;
        line_ = line;
        return true;
    }

    template <class T>
    T number(const char* what) {
        skip();
        if (pos_ >= n_) fail_end(what);
        const char* b = p_ + pos_;
        const char* e = p_ + n_;
        if (*b == '+' && b + 1 < e) ++b;
        T v{};
        std::from_chars_result r;
        if constexpr (std::is_floating_point_v<T>) r = std::from_chars(b, e, v, std::chars_format::general);
        else if (const char* q = b + (*b == '-'); q < e && unsigned(*q - '0') < 10 && e - q > 18) {
            // Labels are most of a mesh's text: a plain digit loop (up to 18 digits, no overflow)
            // beats the general from_chars.
            std::int64_t x = 0;
            const char* d = q;
            while (d - q < 18 && unsigned(*d - '0') < 10) x = 10 * x + (*d++ - '0');
            if (unsigned(*d - '0') < 10) r = std::from_chars(b, e, v);  // longer: let it say overflow
            else v = static_cast<T>(*b == '-' ? -x : x), r = {d, std::errc()};
        } else r = std::from_chars(b, e, v);
        if (r.ec != std::errc() || (r.ptr < e && !is_space(*r.ptr) && !is_punct(*r.ptr)))
            fail(std::string("expected ") + what + ", found '" + snippet() + "'");
        pos_ = static_cast<std::size_t>(r.ptr - p_);
        return v;
    }
    /// n raw values of type T (in `endian`) at the cursor, converted to U.
    template <class T, class U>
    void raw(std::size_t n, Endian endian, U* out, const char* what) {
        ByteCursor bc({bytes_.data(), n_}, file_, endian);
        bc.seek(pos_);
        bytes_mode_ = true;  // lines mean nothing past binary data
        if (n > bc.remaining() / sizeof(T)) bc.read_array<T>(n, out, what);  // the error, at the list's start
        constexpr std::size_t chunk = std::size_t(1) << 20;
        for (std::size_t at = 0; at < n; at += chunk) {
            bc.read_array<T>(std::min(chunk, n - at), out + at, what);
            pos_ = bc.offset();
            release();
        }
    }
    /// Lets the pages parsed so far go from memory (every few MB: a mapped file's pages count
    /// in the process's resident size).
    void release() {
        if (pos_ - released_ < (std::size_t(4) << 20)) return;
        bytes_.drop(released_, pos_);
        released_ = pos_;
    }

    /// Skips one dictionary entry after its keyword: a {...} block or values up to ';'.
    void skip_entry(const std::string& keyword) {
        int depth = 0;
        for (;;) {
            const std::string_view t = word("the end of entry '" + keyword + "'");
            if (t == "{" || t == "(" || t == "[") ++depth;
            else if (t == "}" || t == ")" || t == "]") {
                if (--depth < 0) fail("unbalanced '" + std::string(t) + "' in entry '" + keyword + "'");
                if (depth == 0 && t == "}") return;
            } else if (t == ";" && depth == 0) return;
        }
    }

    [[noreturn]] void fail(const std::string& what) const {
        if (bytes_mode_) throw Error::at_byte(what, file_, pos_);
        throw Error::at_line(what, file_, line_);
    }
    [[noreturn]] void fail_at_byte(const std::string& what, std::size_t at) const {
        throw Error::at_byte(what, file_, at);
    }
    [[noreturn]] void fail_end(const std::string& what) const {
        if (bytes_mode_) throw Error::at_byte("file ends early: expected " + what, file_, pos_);
        throw Error::at_line("file ends early: expected " + what, file_, line_);
    }

private:
    std::string snippet() const {
        std::size_t e = pos_;
        while (e < n_ && e - pos_ < 30 && p_[e] != '\n') ++e;
        return std::string(p_ + pos_, e - pos_);
    }

    const FoamBytes& bytes_;
    const char* p_;
    std::size_t n_;
    std::string file_;
    std::size_t pos_ = 0;
    std::uint64_t line_ = 1;
    bool bytes_mode_ = false;
    std::size_t released_ = 0;
};

FoamHeader read_header(FoamCursor& c) {
    FoamHeader h;
    c.skip();
    h.line = c.line();
    if (c.word("the FoamFile header") != "FoamFile") c.fail("expected the FoamFile header");
    c.expect('{', "after FoamFile");
    while (c.peek() != '}') {
        const std::string key(c.word("a FoamFile entry or '}'"));
        if (key.size() == 1 && is_punct(key[0])) c.fail(std::string("unexpected '").append(key).append("' in the FoamFile header"));
        std::string value;
        for (std::string_view t = c.word("';' after " + key); t != ";"; t = c.word("';' after " + key))
            value.append(value.empty() ? "" : " ").append(t);
        if (key == "format") {
            if (value == "binary") h.binary = true;
            else if (value != "ascii") c.fail("format '" + value + "' is neither ascii nor binary");
        } else if (key == "class") {
            h.cls = value;
        } else if (key == "object") {
            h.object = value;
        } else if (key == "note") {
            h.note = value;
        } else if (key == "arch") {
            std::size_t at = 0;
            while (at <= value.size()) {
                const std::size_t e = std::min(value.find(';', at), value.size());
                const std::string part = value.substr(at, e - at);
                if (part == "LSB") h.endian = Endian::little;
                else if (part == "MSB") h.endian = Endian::big;
                else if (part.rfind("label=", 0) == 0 || part.rfind("scalar=", 0) == 0) {
                    const bool label = part[0] == 'l';
                    const std::string bits = part.substr(label ? 6 : 7);
                    if (bits != "32" && bits != "64") c.fail("arch " + part + ": only 32 and 64 bits are read");
                    (label ? h.label_bytes : h.scalar_bytes) = bits == "32" ? 4 : 8;
                }
                at = e + 1;
            }
        }
    }
    c.expect('}', "to close FoamFile");
    return h;
}

/// The count and the opening of a list: "N (" (returns false) or "N {" (returns true: one
/// value for all N follows, then '}').
std::pair<std::size_t, bool> list_head(FoamCursor& c, const char* what) {
    const auto n = c.number<std::int64_t>(what);
    if (n < 0) c.fail(std::string(what) + " is negative");
    const char open = c.peek();
    if (open != '(' && open != '{') c.expect('(', std::string("after ") + what);
    c.expect(open, "");
    // Each entry of a listed (not uniform) list takes a byte of the file at least: a count
    // beyond what is left is a wrong count or a truncated file, said here rather than as the
    // allocation of that many entries failing.
    if (open == '(' && static_cast<std::uint64_t>(n) > c.bytes_left())
        c.fail(std::string(what) + " says " + std::to_string(n) + " entries, but only " +
               std::to_string(c.bytes_left()) + " bytes follow");
    return {static_cast<std::size_t>(n), open == '{'};
}

/// Closes a list of `n` items: anything but ')' where it should be is a count that does not
/// match the list.
void list_end(FoamCursor& c, std::size_t n, const char* items, bool uniform) {
    c.skip();
    const char close = uniform ? '}' : ')';
    if (c.peek() != close) {
        if (c.at_end()) c.fail_end(std::string("')' after ") + std::to_string(n) + " " + items);
        c.fail(std::string("the list says ") + std::to_string(n) + " " + items + " but holds more (expected '" + close +
               "')");
    }
    c.expect(close, "");
}

/// An ASCII item where the list should close early: the count promised more.
[[noreturn]] void fail_short(FoamCursor& c, std::size_t n, std::size_t i, const char* items) {
    c.fail(std::string("the list says ") + std::to_string(n) + " " + items + " but holds " + std::to_string(i));
}

/// A list of labels (owner, neighbour, a zone's cells, a compact face list's parts). Values
/// below `min` or at or above `limit` are errors at their line or byte; -1 (when min is -1)
/// is stored as invalid_index. `at` receives the line (ASCII) or byte (binary) of value i on
/// request.
std::vector<Index> read_labels(FoamCursor& c, const FoamHeader& h, const char* what, std::int64_t min,
                               std::int64_t limit, const char* limit_what, std::size_t* data_at = nullptr) {
    const auto [n, uniform] = list_head(c, what);
    if (data_at) *data_at = c.offset();  // where a binary list's values start
    std::vector<Index> out;
    reserve_huge(out, n);
    if (uniform) out.resize(n);
    auto check = [&](std::int64_t v, auto&& fail) {
        if (v < min || v >= limit)
            fail(std::string(what) + " value " + std::to_string(v) + " is out of range (" + limit_what + " " +
                 std::to_string(limit) + ")");
        return v < 0 ? invalid_index : static_cast<Index>(v);
    };
    if (uniform) {
        const Index v = check(c.number<std::int64_t>("a label"), [&](const std::string& m) { c.fail(m); });
        std::fill(out.begin(), out.end(), v);
        list_end(c, n, "labels", true);
        return out;
    }
    if (h.binary) {
        const std::size_t start = c.offset();
        out.resize(n);
        // A chunk at a time through a small buffer: no second copy of the list at the labels' width.
        constexpr std::size_t chunk = 4096;
        std::int64_t v[chunk];
        for (std::size_t at = 0; at < n; at += chunk) {
            const std::size_t k = std::min(chunk, n - at);
            if (h.label_bytes == 4) c.raw<std::int32_t>(k, h.endian, v, what);
            else c.raw<std::int64_t>(k, h.endian, v, what);
            for (std::size_t i = 0; i < k; ++i)
                out[at + i] = check(v[i], [&](const std::string& m) {
                    c.fail_at_byte(m, start + (at + i) * std::size_t(h.label_bytes));
                });
        }
        const std::size_t end = c.offset();
        if (c.peek() != ')') c.fail_at_byte(std::string("expected ')' after the ") + std::to_string(n) + " binary labels of the list", end);
        c.expect(')', "");
        return out;
    }
    for (std::size_t i = 0; i < n; ++i) {
        if ((i & 0xffff) == 0xffff) c.release();
        std::int64_t v = 0;
        if (std::uint64_t u = 0; c.plain_label(u)) {
            v = static_cast<std::int64_t>(u);
        } else {
            if (c.peek() == ')') fail_short(c, n, i, "labels");
            v = c.number<std::int64_t>("a label");
        }
        out.push_back(check(v, [&](const std::string& m) { c.fail(m); }));
    }
    list_end(c, n, "labels", false);
    return out;
}

/// Scalars (one per item) or vectors (three), ASCII "(x y z)" items or binary.
template <int K>
std::vector<std::conditional_t<K == 1, double, glm::dvec3>> read_values(FoamCursor& c, const FoamHeader& h,
                                                                        const char* what) {
    using V = std::conditional_t<K == 1, double, glm::dvec3>;
    const auto [n, uniform] = list_head(c, what);
    auto item = [&]() {
        V v{};
        if constexpr (K == 1) v = c.number<double>("a scalar");
        else {
            c.expect('(', "to open a vector");
            for (int k = 0; k < 3; ++k) v[k] = c.number<double>("a vector component");
            c.expect(')', "to close a vector");
        }
        return v;
    };
    std::vector<V> out;
    if (uniform) {
        out.assign(n, item());
        list_end(c, n, "values", true);
        return out;
    }
    reserve_huge(out, n);  // (huge pages: a page fault per 4 KiB costs a tenth of the read)
    out.resize(n);
    if (h.binary) {
        double* d = reinterpret_cast<double*>(out.data());
        static_assert(sizeof(glm::dvec3) == 3 * sizeof(double));
        if (h.scalar_bytes == 8) c.raw<double>(n * K, h.endian, d, what);
        else c.raw<float>(n * K, h.endian, d, what);
        const std::size_t end = c.offset();
        if (c.peek() != ')') c.fail_at_byte(std::string("expected ')' after the ") + std::to_string(n) + " binary values of the list", end);
        c.expect(')', "");
        return out;
    }
    for (std::size_t i = 0; i < n; ++i) {
        if (c.peek() == ')') fail_short(c, n, i, K == 1 ? "values" : "vectors");
        out[i] = item();
        if ((i & 0xffff) == 0xffff) c.release();
    }
    list_end(c, n, K == 1 ? "values" : "vectors", false);
    return out;
}

/// The faces file: every face's vertices (offsets into labels).
struct FaceList {
    std::vector<Index> offsets;  ///< n_faces + 1; empty when every face has `stride` vertices
    std::vector<Index> labels;
    std::size_t stride = 0;
    std::size_t size() const { return offsets.empty() ? (stride ? labels.size() / stride : 0) : offsets.size() - 1; }
    std::span<const Index> operator[](std::size_t f) const {
        if (offsets.empty()) return {labels.data() + f * stride, stride};
        return {labels.data() + offsets[f], offsets[f + 1] - offsets[f]};
    }
    /// Drops the offsets when all faces have one size (all quads: 4 bytes a face less).
    void compact() {
        if (offsets.size() < 2) return;
        const Index k = offsets[1] - offsets[0];
        for (std::size_t f = 1; f + 1 < offsets.size(); ++f)
            if (offsets[f + 1] - offsets[f] != k) return;
        stride = k;
        std::vector<Index>().swap(offsets);  // (`offsets = {}` would keep the capacity)
    }
};

/// The first vertex a face lists twice, or invalid_index (a face uses each vertex once).
Index repeated_vertex(std::span<const Index> f) {
    for (std::size_t i = 1; i < f.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (f[i] == f[j]) return f[i];
    return invalid_index;
}

/// Reads the faces file: `faceList` ("n(a b c ...)" per face) or `faceCompactList` (the
/// offsets, then all labels). `stop_at` (a face index) makes it return early with the line
/// or byte where that face starts in `*where` (for errors found after reading).
FaceList read_faces(FoamCursor& c, const FoamHeader& h, Index n_points, std::size_t stop_at = SIZE_MAX,
                    std::uint64_t* where = nullptr) {
    FaceList fl;
    if (h.cls == "faceCompactList") {
        fl.offsets = read_labels(c, h, "faceCompactList offsets", 0, std::numeric_limits<Index>::max(), "at most");
        if (fl.offsets.empty()) c.fail("a faceCompactList has at least one offset (0)");
        if (fl.offsets[0] != 0) c.fail("a faceCompactList's first offset is 0, not " + std::to_string(fl.offsets[0]));
        for (std::size_t f = 0; f + 1 < fl.offsets.size(); ++f)
            if (fl.offsets[f + 1] < fl.offsets[f] + 3)
                c.fail("face " + std::to_string(f) + " has " +
                       std::to_string(std::int64_t(fl.offsets[f + 1]) - std::int64_t(fl.offsets[f])) +
                       " vertices (offsets " + std::to_string(fl.offsets[f]) + ", " + std::to_string(fl.offsets[f + 1]) +
                       "); a face has at least 3");
        if (stop_at != SIZE_MAX) {
            // Where the labels of face stop_at start: the byte is computed, the line counted.
            list_head(c, "faceCompactList labels");
            if (h.binary) {
                *where = c.offset() + std::size_t(fl.offsets[stop_at]) * std::size_t(h.label_bytes);
                return fl;
            }
            for (std::size_t i = 0; i < fl.offsets[stop_at]; ++i) c.number<std::int64_t>("a label");
            c.skip();
            *where = c.line();
            return fl;
        }
        std::size_t labels_at = 0;
        fl.labels = read_labels(c, h, "faceCompactList labels", 0, n_points, "points", &labels_at);
        if (fl.labels.size() != fl.offsets.back())
            c.fail("a faceCompactList's last offset is " + std::to_string(fl.offsets.back()) + " but it lists " +
                   std::to_string(fl.labels.size()) + " labels");
        // The first face listing a point twice, on every core (3 million faces a million cells).
        const std::size_t n_faces = fl.offsets.size() - 1;
        const std::size_t bad = tbb::parallel_reduce(
            tbb::blocked_range<std::size_t>(0, n_faces, 1 << 16), n_faces,
            [&](const tbb::blocked_range<std::size_t>& r, std::size_t first) {
                for (std::size_t f = r.begin(); f < r.end() && f < first; ++f)
                    if (repeated_vertex(fl[f]) != invalid_index) return f;
                return first;
            },
            [](std::size_t a, std::size_t b) { return std::min(a, b); });
        for (std::size_t f = bad; f < n_faces; ++f)
            if (const Index v = repeated_vertex(fl[f]); v != invalid_index) {
                const std::string what = "face " + std::to_string(f) + " lists point " + std::to_string(v) + " twice";
                if (!h.binary) c.fail(what);  // (the line of the list's end: ASCII compact lists are rare)
                c.fail_at_byte(what, labels_at + std::size_t(fl.offsets[f]) * std::size_t(h.label_bytes));
            }
        fl.compact();
        return fl;
    }
    if (h.cls != "faceList") c.fail("class '" + h.cls + "' is neither faceList nor faceCompactList");
    if (h.binary) c.fail("a binary faces file is a faceCompactList (class faceList cannot be binary)");
    const auto [n, uniform] = list_head(c, "the face count");
    if (uniform) c.fail("a face list of one repeated face cannot be a mesh");
    reserve_huge(fl.offsets, n + 1);
    fl.offsets.push_back(0);
    reserve_huge(fl.labels, 4 * n);
    for (std::size_t f = 0; f < n; ++f) {
        if ((f & 0xffff) == 0xffff) c.release();
        if (f != stop_at && c.plain_face(fl.labels, n_points)) {
            const Index k = static_cast<Index>(fl.labels.size() - fl.offsets.back());
            if (const Index v = repeated_vertex({fl.labels.data() + fl.offsets.back(), k}); v != invalid_index)
                c.fail("face " + std::to_string(f) + " lists point " + std::to_string(v) + " twice");
            fl.offsets.push_back(static_cast<Index>(fl.labels.size()));
            continue;
        }
        if (c.peek() == ')') fail_short(c, n, f, "faces");
        if (f == stop_at) {
            c.skip();
            *where = c.line();
            return fl;
        }
        const auto k = c.number<std::int64_t>("a face's vertex count");
        if (k < 3) c.fail("face " + std::to_string(f) + " has " + std::to_string(k) + " vertices; a face has at least 3");
        if (c.peek() != '(') c.expect('(', "to open face " + std::to_string(f));
        c.expect('(', "");
        for (std::int64_t i = 0; i < k; ++i) {
            if (c.peek() == ')')
                c.fail("face " + std::to_string(f) + " says " + std::to_string(k) + " vertices but lists " + std::to_string(i));
            const auto v = c.number<std::int64_t>("a face vertex");
            if (v < 0 || v >= std::int64_t(n_points))
                c.fail("face " + std::to_string(f) + " uses point " + std::to_string(v) + " of only " +
                       std::to_string(n_points));
            fl.labels.push_back(static_cast<Index>(v));
        }
        if (c.peek() != ')') c.fail("face " + std::to_string(f) + " lists more than its " + std::to_string(k) + " vertices");
        c.expect(')', "");
        const std::span<const Index> face(fl.labels.data() + fl.offsets.back(), std::size_t(k));
        if (const Index v = repeated_vertex(face); v != invalid_index)
            c.fail("face " + std::to_string(f) + " lists point " + std::to_string(v) + " twice");
        fl.offsets.push_back(static_cast<Index>(fl.labels.size()));
    }
    list_end(c, n, "faces", false);
    fl.compact();
    return fl;
}

/// "nCells:1000" in the owner file's note, or -1.
std::int64_t note_value(const std::string& note, const std::string& key) {
    const std::size_t at = note.find(key + ":");
    if (at == std::string::npos) return -1;
    std::int64_t v = -1;
    const char* b = note.data() + at + key.size() + 1;
    std::from_chars(b, note.data() + note.size(), v);
    return v;
}

struct PolyMesh {
    std::vector<glm::dvec3> points;
    FaceList faces;
    std::vector<Index> owner, neighbour;
    Index n_cells = 0;
    std::string faces_file;
    std::uint64_t owner_header_line = 1;
    std::string owner_file;
    bool text = false;  ///< the faces file is ASCII
};

/// Opens a file of the case and reads its header; the cursor then stands at the body.
struct FoamInput {
    explicit FoamInput(const std::string& path) : bytes(path), cursor(bytes), header(read_header(cursor)) {}
    FoamBytes bytes;
    FoamCursor cursor;
    FoamHeader header;
};

std::uint64_t face_position(const std::string& path, std::size_t face, Index n_points) {
    FoamInput in(path);
    std::uint64_t where = 0;
    read_faces(in.cursor, in.header, n_points, face, &where);
    return where;
}

PolyMesh read_poly_mesh(const std::string& dir) {
    PolyMesh m;
    // The four files are independent until the cells are built: each is parsed on a core of
    // its own. What a serial read would report comes out the same: the files' errors and the
    // checks between them in the order points, faces, owner, neighbour. The faces are read
    // without the point count and checked against it after (read again for the error's place).
    std::array<std::exception_ptr, 4> error;
    std::optional<FoamInput> owner_in;  // its header's nCells bounds neighbour too
    try {
        owner_in.emplace(dir + "/owner");
    } catch (...) {
        error[2] = std::current_exception();
    }
    std::int64_t n_cells = owner_in ? note_value(owner_in->header.note, "nCells") : -1;
    if (owner_in) m.owner_file = owner_in->bytes.file(), m.owner_header_line = owner_in->header.line;
    const std::int64_t cell_limit = n_cells >= 0 ? n_cells : std::int64_t(invalid_index);
    const char* cell_limit_what = n_cells >= 0 ? "nCells" : "at most";
    std::string neighbour_file;
    std::uint64_t neighbour_header_line = 1;
    const auto guarded = [&error](std::size_t k, auto read) {
        return [&error, k, read] {
            try {
                read();
            } catch (...) {
                error[k] = std::current_exception();
            }
        };
    };
    tbb::task_group parse;
    parse.run(guarded(0, [&] {
        FoamInput in(dir + "/points");
        m.points = read_values<3>(in.cursor, in.header, "the point count");
        if (m.points.size() >= invalid_index) in.cursor.fail("too many points");
    }));
    if (owner_in) parse.run(guarded(2, [&] {
        m.owner = read_labels(owner_in->cursor, owner_in->header, "owner", 0, cell_limit, cell_limit_what);
        owner_in.reset();  // its pages go as soon as it is read
    }));
    parse.run(guarded(3, [&] {
        FoamInput in(dir + "/neighbour");
        neighbour_file = in.bytes.file();
        neighbour_header_line = in.header.line;
        // Older files pad neighbour with -1 to the face count.
        m.neighbour = read_labels(in.cursor, in.header, "neighbour", -1, cell_limit, cell_limit_what);
    }));
    // The faces, the longest, last: the calling thread takes the last task first at wait()
    // (the others go to the worker in the order given), so it starts at once.
    parse.run(guarded(1, [&] {
        FoamInput in(dir + "/faces");
        m.faces_file = in.bytes.file();
        m.text = !in.header.binary;
        m.faces = read_faces(in.cursor, in.header, invalid_index);
    }));
    parse.wait();
    if (error[0]) std::rethrow_exception(error[0]);
    const Index n_points = static_cast<Index>(m.points.size());
    if (error[1]) std::rethrow_exception(error[1]);
    if (std::any_of(m.faces.labels.begin(), m.faces.labels.end(), [n_points](Index v) { return v >= n_points; })) {
        FoamInput again(dir + "/faces");
        read_faces(again.cursor, again.header, n_points);  // throws where the first one stands
    }
    const std::size_t n_faces = m.faces.size();
    if (error[2]) std::rethrow_exception(error[2]);
    if (m.owner.size() != n_faces)
        throw Error::at_line("owner has " + std::to_string(m.owner.size()) + " entries for the " +
                                 std::to_string(n_faces) + " faces of " + m.faces_file,
                             m.owner_file, m.owner_header_line);
    if (error[3]) std::rethrow_exception(error[3]);
    if (m.neighbour.size() > n_faces)
        throw Error::at_line("neighbour has " + std::to_string(m.neighbour.size()) + " entries for only " +
                                 std::to_string(n_faces) + " faces",
                             neighbour_file, neighbour_header_line);
    while (!m.neighbour.empty() && m.neighbour.back() == invalid_index) m.neighbour.pop_back();
    for (std::size_t f = 0; f < m.neighbour.size(); ++f) {
        if (m.neighbour[f] == invalid_index || m.neighbour[f] == m.owner[f]) {
            // Rare: find the entry's place to name it.
            FoamInput again(dir + "/neighbour");
            const auto [n, uniform] = list_head(again.cursor, "neighbour");
            (void)n, (void)uniform;
            std::uint64_t where = 0;
            if (again.header.binary) where = again.cursor.offset() + f * std::size_t(again.header.label_bytes);
            else {
                for (std::size_t i = 0; i < f; ++i) again.cursor.number<std::int64_t>("a label");
                again.cursor.skip();
                where = again.cursor.line();
            }
            const std::string what = "neighbour of internal face " + std::to_string(f) + " is " +
                                     (m.neighbour[f] == invalid_index ? std::string("-1")
                                                                      : "its owner, cell " + std::to_string(m.owner[f]));
            if (again.header.binary) throw Error::at_byte(what, neighbour_file, where);
            throw Error::at_line(what, neighbour_file, where);
        }
    }
    if (n_cells < 0) {
        Index max = 0;
        bool any = false;
        for (Index o : m.owner) max = std::max(max, o), any = true;
        for (Index o : m.neighbour) max = std::max(max, o);
        n_cells = any ? std::int64_t(max) + 1 : 0;
    }
    m.n_cells = static_cast<Index>(n_cells);
    return m;
}

/// Returns the pages of freed blocks to the system: glibc keeps blocks of a few MB in its heap
/// once it has freed a large one, and the owner and neighbour lists would then stay resident
/// while the cells are built (24 MB of a million-cell case's peak).
void give_back_freed_memory() {
#ifdef __GLIBC__
    malloc_trim(0);
#endif
}

/// The fixed shape whose face count and sizes a cell has (4 triangles; 4 triangles and a
/// quad; 2 triangles and 3 quads; 6 quads), or none. A closed cell of those faces has the
/// shape's vertex count, which the shaper checks and the row layout counts on.
std::optional<CellType> shape_by_faces(std::size_t n_faces, int tris, int quads) {
    if (n_faces == 4 && tris == 4) return CellType::tetrahedron;
    if (n_faces == 5 && tris == 4 && quads == 1) return CellType::pyramid;
    if (n_faces == 5 && tris == 2 && quads == 3) return CellType::wedge;
    if (n_faces == 6 && quads == 6) return CellType::hexahedron;
    return std::nullopt;
}

/// One thread's share of the cell build: the closed-cell check, shape recognition, VTK
/// vertex order, with scratch of its own.
class CellShaper {
public:
    CellShaper(const PolyMesh& m, const std::string& poly_dir) : m_(m), dir_(poly_dir) {}
    const std::vector<Index>& row() const { return row_; }

private:
    static std::uint64_t key(Index a, Index b) { return std::uint64_t(a) << 32 | b; }
    static Index from(std::uint64_t e) { return static_cast<Index>(e >> 32); }
    static Index to(std::uint64_t e) { return static_cast<Index>(e); }

public:
    /// The face of side s, outward from the cell.
    void oriented(Index s, std::vector<Index>& out) const {
        const auto fv = m_.faces[s >> 1];
        out.assign(fv.begin(), fv.end());
        if (s & 1) std::reverse(out.begin() + 1, out.end());
    }
private:
    /// The cell's local number of vertex v (of at most 8), added when new; -1 past 8.
    int local(Index v) {
        for (int i = 0; i < n_local_; ++i)
            if (local_[std::size_t(i)] == v) return i;
        if (n_local_ == 8) return -1;
        local_[std::size_t(n_local_)] = v;
        return n_local_++;
    }
    /// The one vertex joined to v by an edge and not in `base` (edges_small_ holds the
    /// cell's edges); invalid_index when none or several.
    Index partner(Index v, std::span<const Index> base) {
        const int lv = local(v);
        std::uint64_t row = (edges_small_ >> (8 * lv)) & 0xff;
        for (Index b : base) row &= ~(std::uint64_t(1) << local(b));
        if (row == 0 || (row & (row - 1)) != 0) return invalid_index;  // not one bit (std::popcount is a call without -mpopcnt)
        return local_[std::size_t(std::countr_zero(row))];
    }

public:
    /// Fills row_ with the cell's vertices (VTK order, or the polyhedron's distinct vertices).
    CellType classify(Index c, std::span<const Index> cs) {
        // Cells of at most 8 vertices (every fixed shape): the directed edges as bits of an
        // 8 x 8 matrix over local vertex numbers; closed when no edge comes twice and the
        // matrix is its own transpose. Larger cells, and cells that fail, take the sorted
        // edge list (which names the open edge).
        int tris = 0, quads = 0;
        n_local_ = 0;
        std::uint64_t mask = 0;
        bool small = true;
        for (Index side : cs) {
            const auto fv = m_.faces[side >> 1];
            const std::size_t k = fv.size();
            tris += k == 3;
            quads += k == 4;
            // Each vertex's local number once, then the face's edges from them.
            int lv[8];
            if (k > 8) small = false;
            for (std::size_t i = 0; small && i < k; ++i) small = (lv[i] = local(fv[i])) >= 0;
            for (std::size_t i = 0; small && i < k; ++i) {
                int la = lv[i], lb = lv[i + 1 == k ? 0 : i + 1];
                if (side & 1) std::swap(la, lb);  // the neighbour sees the face reversed
                const std::uint64_t bit = std::uint64_t(1) << (8 * la + lb);
                if (mask & bit) small = false;
                mask |= bit;
            }
        }
        // The 8 x 8 bit matrix transposed by three exchanges of its off-diagonal blocks
        // (bit 8 r + c to 8 c + r; Hacker's Delight, 7-3).
        std::uint64_t transposed = mask, t;
        t = (transposed ^ (transposed >> 7)) & 0x00AA00AA00AA00AAull;
        transposed ^= t ^ (t << 7);
        t = (transposed ^ (transposed >> 14)) & 0x0000CCCC0000CCCCull;
        transposed ^= t ^ (t << 14);
        t = (transposed ^ (transposed >> 28)) & 0x00000000F0F0F0F0ull;
        transposed ^= t ^ (t << 28);
        if (!small || transposed != mask) {
            check_closed(c, cs);  // throws unless the cell is closed (then it has over 8 vertices)
            return polyhedron(cs);
        }
        edges_small_ = mask;
        const std::size_t nf = cs.size(), nv = std::size_t(n_local_);
        auto base_face = [&](std::size_t size) {
            for (Index side : cs)
                if (m_.faces[side >> 1].size() == size) return oriented(side, face_);
        };
        row_.clear();
        const std::optional<CellType> shape = shape_by_faces(nf, tris, quads);
        if (!shape || nv != std::size_t(descriptor(*shape).n_vertices)) return polyhedron(cs);
        switch (*shape) {
            case CellType::tetrahedron: {
                base_face(3);
                const Index apex = partner(face_[0], face_);
                if (apex == invalid_index) break;
                row_ = {face_[0], face_[2], face_[1], apex};
                return CellType::tetrahedron;
            }
            case CellType::pyramid: {
                base_face(4);
                const Index apex = partner(face_[0], face_);
                if (apex == invalid_index) break;
                row_ = {face_[0], face_[3], face_[2], face_[1], apex};
                return CellType::pyramid;
            }
            case CellType::wedge:
                base_face(3);
                row_ = {face_[0], face_[1], face_[2]};
                if (fill_partners(3)) return CellType::wedge;
                break;
            case CellType::hexahedron:
                base_face(4);
                row_ = {face_[0], face_[3], face_[2], face_[1]};
                if (fill_partners(4)) return CellType::hexahedron;
                break;
            case CellType::polyhedron: break;
        }
        return polyhedron(cs);
    }
private:
    /// A polyhedron: row_ gets its distinct vertices in the order its outward faces meet them.
    CellType polyhedron(std::span<const Index> cs) {
        row_.clear();
        for (Index side : cs) {
            oriented(side, face_);
            for (Index v : face_)
                if (std::find(row_.begin(), row_.end(), v) == row_.end()) row_.push_back(v);
        }
        return CellType::polyhedron;
    }
    /// The closed-cell check on the sorted directed edges; throws naming the open edge.
    void check_closed(Index c, std::span<const Index> cs) {
        edges_.clear();
        for (Index side : cs) {
            const auto fv = m_.faces[side >> 1];
            const std::size_t k = fv.size();
            for (std::size_t i = 0; i < k; ++i) {
                const Index a = fv[i], b = fv[i + 1 == k ? 0 : i + 1];
                edges_.push_back(side & 1 ? key(b, a) : key(a, b));
            }
        }
        std::sort(edges_.begin(), edges_.end());
        for (std::size_t i = 0; i < edges_.size(); ++i) {
            const std::uint64_t e = edges_[i];
            const bool twice = i + 1 < edges_.size() && edges_[i + 1] == e;
            if (twice || !std::binary_search(edges_.begin(), edges_.end(), key(to(e), from(e))))
                not_closed(c, cs, from(e), to(e), twice);
        }
    }
    /// Appends the vertex across the side edge from each of the first n of row_ (the base).
    bool fill_partners(std::size_t n) {
        std::array<Index, 4> base{};
        std::copy(row_.begin(), row_.begin() + std::ptrdiff_t(n), base.begin());
        for (std::size_t i = 0; i < n; ++i) {
            const Index p = partner(base[i], std::span<const Index>(base.data(), n));
            if (p == invalid_index || std::find(row_.begin(), row_.end(), p) != row_.end()) return false;
            row_.push_back(p);
        }
        return true;
    }

    [[noreturn]] void not_closed(Index c, std::span<const Index> cs, Index a, Index b, bool twice) const {
        std::size_t face = 0;
        for (Index s : cs) {
            std::vector<Index> fv;
            oriented(s, fv);
            for (std::size_t i = 0; i < fv.size(); ++i)
                if (fv[i] == a && fv[(i + 1) % fv.size()] == b) face = s >> 1;
        }
        const std::string what = "the faces of cell " + std::to_string(c) + " do not close it: its edge " +
                                 std::to_string(a) + "-" + std::to_string(b) + " (in face " + std::to_string(face) + ") is " +
                                 (twice ? "met twice the same way" : "met by no other of its faces the other way");
        const std::uint64_t where = face_position(dir_ + "/faces", face, static_cast<Index>(m_.points.size()));
        FoamInput in(dir_ + "/faces");
        if (in.header.binary) throw Error::at_byte(what, m_.faces_file, where);
        throw Error::at_line(what, m_.faces_file, where);
    }

    const PolyMesh& m_;
    const std::string& dir_;
    std::vector<std::uint64_t> edges_;
    std::array<Index, 8> local_{};
    int n_local_ = 0;
    std::uint64_t edges_small_ = 0;
    std::vector<Index> face_;
    std::vector<Index> row_;
};

/// The row length a cell's faces promise: the vertex count of the shape they match
/// (shape_by_faces), else its distinct vertices (a polyhedron). Only a degenerate cell
/// breaks it.
Index promised_row_length(const PolyMesh& m, std::span<const Index> cs, std::vector<Index>& seen) {
    int tris = 0, quads = 0;
    for (Index side : cs) {
        const std::size_t k = m.faces[side >> 1].size();
        tris += k == 3, quads += k == 4;
    }
    if (const std::optional<CellType> shape = shape_by_faces(cs.size(), tris, quads))
        return static_cast<Index>(descriptor(*shape).n_vertices);
    seen.clear();
    for (Index side : cs)
        for (Index v : m.faces[side >> 1])
            if (std::find(seen.begin(), seen.end(), v) == seen.end()) seen.push_back(v);
    return static_cast<Index>(seen.size());
}

/// Cells from the faces, in chunks on every core: each cell's row is written where the row
/// lengths its faces promise put it, so the chunks need no joining (nor the memory of a
/// second copy). A cell that breaks its promise makes a second pass with the lengths found.
/// The first error in cell order is thrown, as a serial build would.
class CellBuilder {
public:
    CellBuilder(PolyMesh& m, const std::string& poly_dir) : m_(m), dir_(poly_dir) {}

    /// The cells; lets go of the owner and neighbour lists once the cells' faces are known.
    CellArrays build() {
        const std::size_t n_faces = m_.faces.size();
        const std::size_t n_cells = m_.n_cells;
        // Cell -> its faces, each as 2f (owner side, as listed) or 2f+1 (neighbour side, reversed).
        reserve_huge(start_, n_cells + 1);
        start_.assign(n_cells + 1, 0);
        for (std::size_t f = 0; f < n_faces; ++f) ++start_[m_.owner[f] + 1];
        for (std::size_t f = 0; f < m_.neighbour.size(); ++f) ++start_[m_.neighbour[f] + 1];
        for (std::size_t c = 0; c < n_cells; ++c) start_[c + 1] += start_[c];
        reserve_huge(sides_, start_.back());
        sides_.resize(start_.back());
        for (std::size_t f = 0; f < n_faces; ++f) sides_[start_[m_.owner[f]]++] = static_cast<Index>(2 * f);
        for (std::size_t f = 0; f < m_.neighbour.size(); ++f)
            sides_[start_[m_.neighbour[f]]++] = static_cast<Index>(2 * f + 1);
        // start_[c] now ends cell c: shift back by one cell.
        for (std::size_t c = n_cells; c > 0; --c) start_[c] = start_[c - 1];
        start_[0] = 0;
        std::vector<Index>().swap(m_.owner);  // the sides hold what is left to know
        std::vector<Index>().swap(m_.neighbour);
        give_back_freed_memory();

        std::vector<Index> length(n_cells);
        for_chunks([&](std::size_t begin, std::size_t end) {
            std::vector<Index> seen;
            for (std::size_t c = begin; c < end; ++c) length[c] = promised_row_length(m_, sides_of(c), seen);
        });
        CellArrays cells;
        while (!shape(length, cells)) {}  // a second pass only after a broken promise
        std::vector<Index>().swap(start_);
        std::vector<Index>().swap(sides_);
        return cells;
    }

private:
    static constexpr std::size_t chunk = 1 << 15;

    std::span<const Index> sides_of(std::size_t c) const {
        return {sides_.data() + start_[c], start_[c + 1] - start_[c]};
    }

    template <class Fn>
    void for_chunks(Fn&& fn) const {
        const std::size_t n = m_.n_cells, n_chunks = (n + chunk - 1) / chunk;
        tbb::parallel_for(std::size_t(0), n_chunks, [&](std::size_t k) { fn(k * chunk, std::min(n, (k + 1) * chunk)); });
    }

    /// What one chunk found: its polyhedra's faces, and its first error.
    struct Chunk {
        std::vector<Index> face_values, face_sizes, face_count;
        std::exception_ptr error;
        bool broken = false;  // a row longer or shorter than promised
    };

    /// Shapes every cell into `cells` by the row lengths; false (with `length` corrected)
    /// when a cell's row is not the length promised.
    bool shape(std::vector<Index>& length, CellArrays& cells) {
        const std::size_t n_cells = m_.n_cells;
        std::vector<Index> offsets(n_cells + 1, 0);
        bool uniform = true;
        for (std::size_t c = 0; c < n_cells; ++c) {
            if (std::uint64_t(offsets[c]) + length[c] >= invalid_index)
                throw Error::at_line("the cells list more than 2^32 vertices", m_.owner_file, m_.owner_header_line);
            offsets[c + 1] = offsets[c] + length[c];
            uniform = uniform && length[c] == length[0];
        }
        std::vector<Index> values;
        reserve_huge(values, offsets.back());
        values.resize(offsets.back());
        cells.type.assign(n_cells, CellType::polyhedron);
        std::vector<Chunk> chunks((n_cells + chunk - 1) / chunk);
        for_chunks([&](std::size_t begin, std::size_t end) {
            Chunk& out = chunks[begin / chunk];
            CellShaper shaper(m_, dir_);
            std::vector<Index> face;
            try {
                for (std::size_t c = begin; c < end; ++c) {
                    const std::span<const Index> cs = sides_of(c);
                    if (cs.empty())
                        throw Error::at_line("cell " + std::to_string(c) + " of the nCells " + std::to_string(m_.n_cells) +
                                                 " in the header's note has no faces: no owner or neighbour entry names it",
                                             m_.owner_file, m_.owner_header_line);
                    const CellType t = shaper.classify(static_cast<Index>(c), cs);
                    const std::vector<Index>& row = shaper.row();
                    if (row.size() != length[c]) {
                        length[c] = static_cast<Index>(row.size());
                        out.broken = true;
                        continue;
                    }
                    cells.type[c] = t;
                    std::copy(row.begin(), row.end(), values.begin() + std::ptrdiff_t(offsets[c]));
                    if (t == CellType::polyhedron) {
                        for (Index side : cs) {
                            shaper.oriented(side, face);
                            out.face_values.insert(out.face_values.end(), face.begin(), face.end());
                            out.face_sizes.push_back(static_cast<Index>(face.size()));
                        }
                        out.face_count.push_back(static_cast<Index>(cs.size()));
                    }
                }
            } catch (...) {
                out.error = std::current_exception();
            }
        });
        for (const Chunk& k : chunks) {
            if (k.error) std::rethrow_exception(k.error);  // the first cell in error
            if (k.broken) return false;  // before any later error: the second pass meets it in order
        }
        cells.vertices = uniform && n_cells ? RaggedArray::uniform(length[0], std::move(values))
                                            : RaggedArray::from_offsets(std::move(offsets), std::move(values));
        cells.polyhedron_faces = RaggedArray();
        cells.polyhedron_face_count.clear();
        for (const Chunk& k : chunks) {
            std::size_t at = 0;
            for (Index size : k.face_sizes) {
                cells.polyhedron_faces.push_back(std::span<const Index>(k.face_values.data() + at, size));
                at += size;
            }
            cells.polyhedron_face_count.insert(cells.polyhedron_face_count.end(), k.face_count.begin(), k.face_count.end());
        }
        return true;
    }

    PolyMesh& m_;
    std::string dir_;
    std::vector<Index> start_, sides_;
};

/// Reads one field file's internalField, or returns std::monostate for a class not read.
using FieldValues = std::variant<std::monostate, std::vector<double>, std::vector<glm::dvec3>>;

FieldValues read_field(FoamInput& in, Index n_cells) {
    FoamCursor& c = in.cursor;
    const FoamHeader& h = in.header;
    const bool vec = h.cls == "volVectorField";
    while (!c.at_end()) {
        const std::string key(c.word("an entry"));
        if (key != "internalField") {
            c.skip_entry(key);
            continue;
        }
        const std::string kind(c.word("uniform or nonuniform"));
        FieldValues out;
        if (kind == "uniform") {
            if (vec) {
                glm::dvec3 v;
                c.expect('(', "to open the uniform vector");
                for (int k = 0; k < 3; ++k) v[k] = c.number<double>("a vector component");
                c.expect(')', "to close the uniform vector");
                out = std::vector<glm::dvec3>(n_cells, v);
            } else {
                out = std::vector<double>(n_cells, c.number<double>("the uniform value"));
            }
        } else if (kind == "nonuniform") {
            const std::string list(c.word("List<scalar> or List<vector>"));
            const char* want = vec ? "List<vector>" : "List<scalar>";
            if (list != want) c.fail("a " + h.cls + "'s values are a " + want + ", not '" + list + "'");
            c.skip();
            const std::uint64_t line = c.line();
            const std::size_t at = c.offset();
            std::size_t n = 0;
            if (vec) {
                auto v = read_values<3>(c, h, "the value count");
                n = v.size();
                out = std::move(v);
            } else {
                auto v = read_values<1>(c, h, "the value count");
                n = v.size();
                out = std::move(v);
            }
            if (n != n_cells) {
                const std::string what = "internalField has " + std::to_string(n) + " values for " +
                                         std::to_string(n_cells) + " cells";
                if (h.binary) throw Error::at_byte(what, c.file(), at);
                throw Error::at_line(what, c.file(), line);
            }
        } else {
            c.fail("internalField is 'uniform' or 'nonuniform', not '" + kind + "'");
        }
        c.expect(';', "after internalField");
        return out;
    }
    c.fail_end("internalField");
}

bool parse_time(const std::string& s, double& v) {
    const char* e = s.data() + s.size();
    const auto r = std::from_chars(s.data(), e, v, std::chars_format::general);
    return r.ec == std::errc() && r.ptr == e && std::isfinite(v);
}


}  // namespace

std::optional<std::string> openfoam_case_directory(const std::string& path) {
    std::error_code ec;
    const fs::path p(path);
    auto is_case = [&](const fs::path& d) { return fs::is_directory(d / "constant" / "polyMesh", ec); };
    if (fs::is_directory(p, ec)) {
        if (is_case(p)) return p.string();
        return std::nullopt;
    }
    const std::string ext = p.extension().string();
    if (ext == ".foam" || ext == ".OpenFOAM" || ext == ".openfoam") {
        const fs::path d = p.has_parent_path() ? p.parent_path() : fs::path(".");
        return d.string();
    }
    if (p.filename() == "controlDict" && p.parent_path().filename() == "system") {
        const fs::path d = p.parent_path().has_parent_path() ? p.parent_path().parent_path() : fs::path(".");
        return d.string();
    }
    return std::nullopt;
}

std::vector<std::string> openfoam_times(const std::string& case_dir) {
    std::vector<std::pair<double, std::string>> times;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(case_dir, ec)) {
        if (!e.is_directory(ec)) continue;
        const std::string name = e.path().filename().string();
        double v = 0;
        if (parse_time(name, v)) times.push_back({v, name});
    }
    std::sort(times.begin(), times.end());
    std::vector<std::string> out;
    for (auto& [v, n] : times) out.push_back(std::move(n));
    return out;
}

/// The volume fields of a time directory, by file name, and the files that are none.
struct TimeFields {
    std::vector<std::pair<std::string, FieldValues>> values;
    std::size_t not_read = 0;
    std::string not_read_names;
};

TimeFields read_time_fields(const fs::path& tdir, Index n_cells) {
    TimeFields out;
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(tdir))
        if (e.is_regular_file()) files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
        std::string file = f.string();
        if (f.extension() == ".gz") {
            if (fs::exists(f.parent_path() / f.stem())) continue;  // both: the plain file is read
            file = (f.parent_path() / f.stem()).string();
        }
        std::unique_ptr<FoamInput> in;
        try {
            in = std::make_unique<FoamInput>(file);
        } catch (const Error&) {
            ++out.not_read;  // no FoamFile header: not an OpenFOAM field
            out.not_read_names.append(out.not_read_names.empty() ? "" : ", ").append(f.filename().string());
            continue;
        }
        if (in->header.cls != "volScalarField" && in->header.cls != "volVectorField") {
            ++out.not_read;
            out.not_read_names.append(out.not_read_names.empty() ? "" : ", ")
                .append(f.filename().string() + " (" + in->header.cls + ")");
            continue;
        }
        // Named by the file, as OpenFOAM names its fields (a p.orig beside p has object p too).
        out.values.emplace_back(fs::path(file).filename().string(), read_field(*in, n_cells));
    }
    return out;
}

MeshData read_openfoam_data(const std::string& path, const std::string& time) {
    const auto case_dir = openfoam_case_directory(path);
    if (!case_dir) throw Error("not an OpenFOAM case (a directory with constant/polyMesh, its system/controlDict, or a .foam file in it)", path);
    const std::string poly = *case_dir + "/constant/polyMesh";
    if (!fs::is_directory(poly)) throw Error("the case has no constant/polyMesh directory", *case_dir);

    // The time first: a wrong --time fails before the mesh is read.
    const std::vector<std::string> times = openfoam_times(*case_dir);
    std::string time_dir;
    double time_value = 0;
    if (time.empty() || time == "latest") {
        if (!times.empty()) time_dir = times.back();
    } else {
        double want = 0;
        const bool numeric = parse_time(time, want);
        for (const std::string& t : times) {
            double v = 0;
            if (t == time || (numeric && parse_time(t, v) && v == want)) time_dir = t;
        }
        if (time_dir.empty()) {
            std::string list;
            for (const std::string& t : times) list.append(list.empty() ? "" : ", ").append(t);
            throw Error("--time " + time + ": no such time directory; the case has " +
                            (times.empty() ? std::string("none") : list),
                        *case_dir);
        }
    }
    if (!time_dir.empty()) parse_time(time_dir, time_value);

    PolyMesh pm = read_poly_mesh(poly);
    const Index n_cells = pm.n_cells;
    // A text case's fields are parsed beside the cell build (they need only the cell count):
    // 15 % off a million ASCII cells, for the fields' memory held beside the faces' (32 MB
    // there). A binary case's fields are read after, once the faces are gone: reading them
    // takes no time worth their memory. What they say comes after the mesh's notes, and an
    // error of the build comes first.
    const fs::path tdir = time_dir.empty() ? fs::path() : fs::path(*case_dir) / time_dir;
    TimeFields fields;
    std::exception_ptr fields_error;
    CellArrays cells;
    const bool fields_beside = !time_dir.empty() && pm.text;
    {
        tbb::task_group parse;
        if (fields_beside)
            parse.run([&] {
                try {
                    fields = read_time_fields(tdir, n_cells);
                } catch (...) {
                    fields_error = std::current_exception();
                }
            });
        try {
            cells = CellBuilder(pm, poly).build();
        } catch (...) {
            parse.wait();
            throw;
        }
        parse.wait();
    }
    std::vector<glm::dvec3> points = std::move(pm.points);
    pm = PolyMesh{};
    if (!time_dir.empty() && !fields_beside) {
        try {
            fields = read_time_fields(tdir, n_cells);
        } catch (...) {
            fields_error = std::current_exception();
        }
    }

    fs::path name_path = fs::path(*case_dir);
    if (name_path.filename().empty() || name_path.filename() == ".") name_path = fs::absolute(name_path).lexically_normal();
    std::string name = name_path.filename().string();
    if (name.empty()) name = name_path.parent_path().filename().string();
    MeshData m = detail::make_mesh_data(name.empty() ? "openfoam" : name, std::move(points), std::move(cells));

    // Cell zones.
    if (fs::exists(poly + "/cellZones") || fs::exists(poly + "/cellZones.gz")) {
        FoamInput in(poly + "/cellZones");
        FoamCursor& c = in.cursor;
        const auto [n, uniform] = list_head(c, "the zone count");
        if (uniform) c.fail("expected '(' to open the zone list");
        std::vector<std::int32_t> zone(n_cells, -1);
        std::size_t overlapping = 0;
        for (std::size_t z = 0; z < n; ++z) {
            if (c.peek() == ')') fail_short(c, n, z, "zones");
            const std::string zname(c.word("a zone name"));
            c.expect('{', "to open zone " + zname);
            bool labels = false;
            while (c.peek() != '}') {
                const std::string key(c.word("an entry of zone " + zname));
                if (key != "cellLabels") {
                    c.skip_entry(key);
                    continue;
                }
                const std::string list(c.word("List<label>"));
                if (list != "List<label>") c.fail("cellLabels is a List<label>, not '" + list + "'");
                for (Index cell : read_labels(c, in.header, "cellLabels", 0, n_cells, "cells")) {
                    if (zone[cell] >= 0) ++overlapping;
                    else zone[cell] = static_cast<std::int32_t>(z);
                }
                c.expect(';', "after cellLabels");
                labels = true;
            }
            c.expect('}', "");
            if (!labels) c.fail("zone " + zname + " has no cellLabels");
            m.attributes["cellZone:" + zname] = double(z);
        }
        list_end(c, n, "zones", false);
        if (overlapping) note(in.bytes.file(), std::to_string(overlapping) + " cells in several zones keep the first");
        m.cell_properties.add<std::int32_t>("cellZone", std::move(zone));
    }

    // Boundary patches: counted and noted, not read (their faces are the grid's exterior).
    if (fs::exists(poly + "/boundary") || fs::exists(poly + "/boundary.gz")) {
        FoamInput in(poly + "/boundary");
        const auto [n, uniform] = list_head(in.cursor, "the patch count");
        (void)uniform;
        m.attributes["openfoam:boundary_patches"] = double(n);
        if (n)
            note(in.bytes.file(), std::to_string(n) +
                                      " boundary patches not read (nor the fields' boundary values): the grid's "
                                      "boundary faces are its exterior");
    }

    if (time_dir.empty()) {
        note(*case_dir, "no time directory: the mesh only, no fields");
        return m;
    }
    m.attributes["time"] = time_value;
    if (fs::exists(tdir / "polyMesh")) note(tdir.string(), "this time's polyMesh is not read; constant/polyMesh is");
    if (fields_error) std::rethrow_exception(fields_error);
    for (auto& [field, v] : fields.values) {
        if (auto* sv = std::get_if<std::vector<double>>(&v)) m.cell_properties.add<double>(field, std::move(*sv));
        else if (auto* w = std::get_if<std::vector<glm::dvec3>>(&v)) m.cell_properties.add<glm::dvec3>(field, std::move(*w));
    }
    m.attributes["openfoam:fields_not_read"] = double(fields.not_read);
    if (fields.not_read)
        note(tdir.string(), std::to_string(fields.not_read) +
                                " files not read (only volScalarField and volVectorField are): " + fields.not_read_names);
    return m;
}

}  // namespace polyvol
