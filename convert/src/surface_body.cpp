// SPDX-License-Identifier: MIT
#include "surface_body.hpp"

#include <array>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "polyvol/convert/file_io.hpp"
#include "polyvol/mesh/error.hpp"
#include "text_cursor.hpp"

namespace polyvol::detail {

namespace {

std::string counted(std::size_t n, const char* one, const char* many) {
    return std::to_string(n) + " " + (n == 1 ? one : many);
}

/// Whether an STL file is ASCII: it starts with "solid" and its next line starts a facet or
/// ends the solid (a binary header may start with "solid" too).
bool stl_is_ascii(std::span<const std::uint8_t> bytes) {
    std::string_view text(reinterpret_cast<const char*>(bytes.data()), std::min<std::size_t>(bytes.size(), 1024));
    const std::size_t start = text.find_first_not_of(" \t\r\n");
    if (start == std::string_view::npos || text.substr(start, 5) != "solid") return false;
    const std::size_t nl = text.find('\n', start);
    if (nl == std::string_view::npos) return bytes.size() < 84;  // one line: no binary file is this short
    const std::size_t word = text.find_first_not_of(" \t\r\n", nl);
    return word == std::string_view::npos ? bytes.size() < 84
                                          : text.substr(word, 5) == "facet" || text.substr(word, 8) == "endsolid";
}

void check_ascii_stl(std::span<const std::uint8_t> bytes, const std::string& path) {
    TextCursor tc(bytes, path);
    std::size_t facets = 0;
    const auto expect = [&](std::string_view word, const std::string& where) {
        if (tc.at_end()) tc.fail_at_token("file ends inside " + where + ", before its '" + std::string(word) + "'");
        const std::string_view t = tc.token();
        if (t != word) tc.fail_at_token("expected '" + std::string(word) + "' in " + where + ", found '" + std::string(t.substr(0, 40)) + "'");
    };
    const auto numbers = [&](int n, const std::string& where) {
        for (int k = 0; k < n; ++k) {
            if (tc.at_end()) tc.fail_at_token("file ends inside " + where);
            tc.number<double>("a coordinate");
        }
    };
    tc.token();  // solid
    tc.rest_of_line();  // its name
    while (true) {
        if (tc.at_end()) tc.fail_at_token("file ends after " + counted(facets, "facet", "facets") + ", before 'endsolid'");
        const std::string_view t = tc.token();
        if (t == "endsolid") return;
        if (t != "facet") tc.fail_at_token("expected 'facet' or 'endsolid', found '" + std::string(t.substr(0, 40)) + "'");
        const std::string where = "facet " + std::to_string(facets);
        expect("normal", where);
        numbers(3, where);
        expect("outer", where);
        expect("loop", where);
        for (int v = 0; v < 3; ++v) {
            expect("vertex", where);
            numbers(3, where);
        }
        expect("endloop", where);
        expect("endfacet", where);
        ++facets;
    }
}

void check_binary_stl(std::span<const std::uint8_t> bytes, const std::string& path) {
    if (bytes.size() < 84)
        throw Error::at_byte("a binary STL file has an 80-byte header and a triangle count; the file ends first", path,
                             bytes.size());
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (native_endian == Endian::big) n = byteswap_value(n);
    const std::uint64_t need = 84 + 50 * std::uint64_t(n);
    if (bytes.size() < need) {
        const std::uint64_t whole = (bytes.size() - 84) / 50;
        throw Error::at_byte("file ends inside triangle " + std::to_string(whole) + " of the " + std::to_string(n) +
                                 " its header counts (50 bytes each: " + std::to_string(need) + " bytes, the file has " +
                                 std::to_string(bytes.size()) + ")",
                             path, 84 + 50 * whole);
    }
}

struct PlyProperty {
    bool list = false;
    int count_bytes = 0;  ///< a list's count type
    int item_bytes = 0;   ///< a list's items, or the scalar
};
struct PlyElement {
    std::string name;
    std::uint64_t count = 0;
    std::vector<PlyProperty> properties;
};

int ply_type_bytes(const std::string& t) {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "double" || t == "float64") return 8;
    return 4;  // int, uint, float and their sized names (check_ply_header allows no other)
}

}  // namespace

void check_stl(const std::string& path) {
    const MappedFile bytes(path);
    if (stl_is_ascii(bytes)) check_ascii_stl(bytes, path);
    else check_binary_stl(bytes, path);
}

void check_ply_body(const std::string& path) {
    const MappedFile bytes(path);
    const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    const std::size_t end = text.find("end_header");
    if (end == std::string_view::npos) return;  // check_ply_header said so
    const std::size_t body = text.find('\n', end);
    if (body == std::string_view::npos) return;
    std::vector<PlyElement> elements;
    std::string format;
    std::uint64_t header_lines = 0;
    std::istringstream header{std::string(text.substr(0, body))};
    for (std::string line; std::getline(header, line);) {
        ++header_lines;
        std::istringstream words(line);
        std::string keyword;
        words >> keyword;
        if (keyword == "format") words >> format;
        if (keyword == "element") {
            PlyElement e;
            words >> e.name >> e.count;
            elements.push_back(e);
        }
        if (keyword == "property" && !elements.empty()) {
            std::vector<std::string> w;
            for (std::string t; words >> t;) w.push_back(t);
            PlyProperty p;
            p.list = !w.empty() && w[0] == "list";
            if (p.list && w.size() >= 3) p.count_bytes = ply_type_bytes(w[1]), p.item_bytes = ply_type_bytes(w[2]);
            else if (!w.empty()) p.item_bytes = ply_type_bytes(w[0]);
            elements.back().properties.push_back(p);
        }
    }
    const auto where = [](const PlyElement& e, std::uint64_t i) {
        return e.name + " " + std::to_string(i) + " of " + std::to_string(e.count);
    };
    if (format == "ascii") {
        TextCursor tc(std::span<const std::uint8_t>(bytes).subspan(body + 1), path);
        std::uint64_t last_line = header_lines;  // the last line with a value: where a cut file ends
        for (const PlyElement& e : elements)
            for (std::uint64_t i = 0; i < e.count; ++i)
                for (const PlyProperty& p : e.properties) {
                    const auto next = [&]() {
                        if (tc.at_end()) throw Error::at_line("file ends inside " + where(e, i), path, last_line);
                        const std::string_view t = tc.token();
                        last_line = header_lines + tc.line();
                        return t;
                    };
                    const std::string_view first = next();
                    if (!p.list) continue;
                    std::uint64_t n = 0;
                    if (!TextCursor::parse(first, n))
                        throw Error::at_line("bad list count '" + std::string(first.substr(0, 20)) + "' in " + where(e, i), path,
                                             header_lines + tc.line());
                    for (std::uint64_t k = 0; k < n; ++k) next();
                }
        return;
    }
    const bool big = format == "binary_big_endian";
    std::uint64_t at = body + 1;
    for (const PlyElement& e : elements)
        for (std::uint64_t i = 0; i < e.count; ++i) {
            const std::uint64_t start = at;
            for (const PlyProperty& p : e.properties) {
                if (!p.list) {
                    at += std::uint64_t(p.item_bytes);
                    continue;
                }
                if (at + std::uint64_t(p.count_bytes) > bytes.size())
                    throw Error::at_byte("file ends inside " + where(e, i), path, start);
                std::uint64_t n = 0;
                std::array<std::uint8_t, 8> c{};
                std::memcpy(c.data(), bytes.data() + at, std::size_t(p.count_bytes));
                for (int k = 0; k < p.count_bytes; ++k)
                    n |= std::uint64_t(c[std::size_t(big ? p.count_bytes - 1 - k : k)]) << (8 * k);
                at += std::uint64_t(p.count_bytes) + n * std::uint64_t(p.item_bytes);
            }
            if (at > bytes.size()) throw Error::at_byte("file ends inside " + where(e, i), path, start);
        }
}

}  // namespace polyvol::detail
