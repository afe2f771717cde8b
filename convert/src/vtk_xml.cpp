// SPDX-License-Identifier: MIT
#include "polyvol/convert/vtk_xml.hpp"
#include "polyvol/convert/notes.hpp"
#include "polyvol/convert/polydata.hpp"
#include "polyvol/mesh/memory.hpp"

#include <tbb/parallel_for.h>

#include <expat.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>

#include "cell_codes.hpp"
#include "fields.hpp"
#include "polyvol/convert/vtk_legacy.hpp"
#include "set_aside.hpp"
#include "text_cursor.hpp"
#include "vtk_xml_codec.hpp"

namespace polyvol {

namespace {

using detail::FileField;
using detail::TextCursor;

// ---- a small DOM over expat; the appended raw section never goes through the parser

struct XmlNode {
    std::string name;
    std::vector<std::pair<std::string, std::string>> attrs;
    /// A DataArray's character data: bytes [text_begin, text_end) of the file when they are
    /// exactly the text (no entity, CDATA section, comment or \r in it), read from there,
    /// never copied; otherwise the text itself, in `text` (text_copied).
    std::size_t text_begin = 0, text_end = 0;
    bool text_copied = false;
    std::string text;
    std::vector<std::size_t> children;
    std::uint64_t line = 0;

    const std::string* attr(std::string_view key) const {
        for (const auto& [k, v] : attrs)
            if (k == key) return &v;
        return nullptr;
    }
};

class XmlDoc {
public:
    XmlDoc(std::span<const std::uint8_t> bytes, const std::string& file)
        : file_(file), bytes_(reinterpret_cast<const char*>(bytes.data()), bytes.size()) {
        const std::string_view sv = bytes_;
        std::size_t xml_end = sv.size();
        const std::size_t ad = sv.find("<AppendedData");
        if (ad != std::string_view::npos) {
            const std::size_t gt = sv.find('>', ad);
            if (gt == std::string_view::npos) throw Error::at_byte("unterminated <AppendedData> tag", file, ad);
            if (sv[gt - 1] != '/') {
                const std::size_t us = sv.find('_', gt);
                if (us == std::string_view::npos)
                    throw Error::at_byte("<AppendedData> without the '_' that starts its data", file, gt);
                appended_start = us + 1;
                const std::size_t close = sv.rfind("</AppendedData>");
                appended_end = close != std::string_view::npos && close >= appended_start ? close : sv.size();
                xml_end = gt + 1;
            }
        }
        XML_Parser p = XML_ParserCreate(nullptr);
        if (!p) throw Error("out of memory creating an XML parser", file);
        XML_SetUserData(p, this);
        XML_SetElementHandler(p, &XmlDoc::on_start, &XmlDoc::on_end);
        XML_SetCharacterDataHandler(p, &XmlDoc::on_text);
        parser_ = p;
        bool ok = XML_Parse(p, sv.data(), static_cast<int>(std::min<std::size_t>(xml_end, INT32_MAX)),
                            xml_end == sv.size()) != XML_STATUS_ERROR;
        if (ok && xml_end != sv.size()) {
            static constexpr std::string_view tail = "</AppendedData></VTKFile>";
            ok = XML_Parse(p, tail.data(), static_cast<int>(tail.size()), 1) != XML_STATUS_ERROR;
        }
        if (!ok) {
            const std::string msg = std::string("XML error: ") + XML_ErrorString(XML_GetErrorCode(p));
            const auto line = static_cast<std::uint64_t>(XML_GetCurrentLineNumber(p));
            XML_ParserFree(p);
            throw Error::at_line(msg, file, line);
        }
        XML_ParserFree(p);
        if (nodes.empty()) throw Error("no XML elements", file);
    }

    std::vector<XmlNode> nodes;  ///< nodes[0] is the root element
    std::size_t appended_start = std::string::npos;
    std::size_t appended_end = 0;

    const XmlNode& root() const { return nodes[0]; }
    std::vector<const XmlNode*> children(const XmlNode& n, std::string_view name) const {
        std::vector<const XmlNode*> out;
        for (std::size_t c : n.children)
            if (nodes[c].name == name) out.push_back(&nodes[c]);
        return out;
    }
    const XmlNode* child(const XmlNode& n, std::string_view name) const {
        for (std::size_t c : n.children)
            if (nodes[c].name == name) return &nodes[c];
        return nullptr;
    }
    /// A DataArray's character data (a view into the file while its bytes are mapped).
    std::string_view text(const XmlNode& n) const {
        if (n.text_copied) return n.text;
        return bytes_.substr(n.text_begin, n.text_end - n.text_begin);
    }

private:
    static void XMLCALL on_start(void* ud, const XML_Char* name, const XML_Char** atts) {
        auto* d = static_cast<XmlDoc*>(ud);
        XmlNode n;
        n.name = name;
        for (int i = 0; atts[i]; i += 2) n.attrs.emplace_back(atts[i], atts[i + 1]);
        n.line = static_cast<std::uint64_t>(XML_GetCurrentLineNumber(d->parser_));
        const std::size_t id = d->nodes.size();
        if (!d->stack_.empty()) d->nodes[d->stack_.back()].children.push_back(id);
        d->nodes.push_back(std::move(n));
        d->stack_.push_back(id);
    }
    static void XMLCALL on_end(void* ud, const XML_Char*) { static_cast<XmlDoc*>(ud)->stack_.pop_back(); }
    static void XMLCALL on_text(void* ud, const XML_Char* s, int len) {
        auto* d = static_cast<XmlDoc*>(ud);
        if (d->stack_.empty()) return;
        XmlNode& n = d->nodes[d->stack_.back()];
        if (n.name != "DataArray" && n.name != "Array") return;  // Array: VTK's string arrays
        const auto at = static_cast<std::size_t>(XML_GetCurrentByteIndex(d->parser_));
        const auto count = static_cast<std::size_t>(XML_GetCurrentByteCount(d->parser_));
        const auto n_chars = static_cast<std::size_t>(len);
        if (!n.text_copied) {
            if (n.text_end == 0) n.text_begin = n.text_end = at;
            // Still the file's own bytes, continued: only the range grows.
            if (at == n.text_end && count == n_chars && at + count <= d->bytes_.size()) {
                n.text_end += count;
                return;
            }
            n.text.assign(d->bytes_.substr(n.text_begin, n.text_end - n.text_begin));
            n.text_copied = true;
        }
        n.text.append(s, n_chars);
    }

    std::string file_;
    std::string_view bytes_;  ///< the whole file
    XML_Parser parser_ = nullptr;
    std::vector<std::size_t> stack_;
};

// ---- data arrays

enum class XType { i8, u8, i16, u16, i32, u32, i64, u64, f32, f64 };

std::optional<XType> parse_xtype(std::string_view t) {
    struct Name { const char* name; XType type; };
    static constexpr Name names[] = {{"Int8", XType::i8},     {"UInt8", XType::u8},     {"Int16", XType::i16},
                                     {"UInt16", XType::u16},  {"Int32", XType::i32},    {"UInt32", XType::u32},
                                     {"Int64", XType::i64},   {"UInt64", XType::u64},   {"Float32", XType::f32},
                                     {"Float64", XType::f64}, {"Char", XType::i8},      {"UChar", XType::u8},
                                     {"Int", XType::i32},     {"Float", XType::f32},    {"Double", XType::f64},
                                     {"IdType", XType::i64}};
    for (const Name& n : names)
        if (t == n.name) return n.type;
    return std::nullopt;
}
std::size_t xtype_size(XType t) {
    switch (t) {
        case XType::i8: case XType::u8: return 1;
        case XType::i16: case XType::u16: return 2;
        case XType::i32: case XType::u32: case XType::f32: return 4;
        default: return 8;
    }
}
bool xtype_integer(XType t) { return t != XType::f32 && t != XType::f64; }
/// Whether a file array of type t (in native byte order) already holds T's bits as
/// static_cast would make them: the same type, or an integer of the same width (Int32 read
/// as unsigned indices, a negative one then too large for any range check).
template <class T>
bool xtype_is(XType t) {
    if constexpr (std::is_integral_v<T>) return xtype_integer(t) && xtype_size(t) == sizeof(T);
    else return (t == XType::f64 && std::is_same_v<T, double>) || (t == XType::f32 && std::is_same_v<T, float>);
}

template <class T>
void convert_raw(XType t, const std::uint8_t* p, std::size_t n, Endian e, T* out) {
    ByteCursor c(std::span<const std::uint8_t>(p, n * xtype_size(t)), "", e);
    switch (t) {
        case XType::i8: c.read_array<std::int8_t>(n, out); break;
        case XType::u8: c.read_array<std::uint8_t>(n, out); break;
        case XType::i16: c.read_array<std::int16_t>(n, out); break;
        case XType::u16: c.read_array<std::uint16_t>(n, out); break;
        case XType::i32: c.read_array<std::int32_t>(n, out); break;
        case XType::u32: c.read_array<std::uint32_t>(n, out); break;
        case XType::i64: c.read_array<std::int64_t>(n, out); break;
        case XType::u64: c.read_array<std::uint64_t>(n, out); break;
        case XType::f32: c.read_array<float>(n, out); break;
        case XType::f64: c.read_array<double>(n, out); break;
    }
}

std::uint64_t parse_count(const XmlNode& n, const char* key, const std::string& file, bool required = true) {
    const std::string* v = n.attr(key);
    if (!v) {
        if (!required) return 0;
        throw Error::at_line("<" + n.name + "> has no " + key + " attribute", file, n.line);
    }
    std::uint64_t x = 0;
    if (!TextCursor::parse(std::string_view(*v), x))
        throw Error::at_line("<" + n.name + "> " + key + "=\"" + *v + "\" is not a count", file, n.line);
    return x;
}

class XmlReader {
public:
    XmlReader(MappedFile bytes, std::string file)
        : bytes_(std::move(bytes)), file_(std::move(file)), doc_(bytes_, file_) {
        const XmlNode& r = doc_.root();
        if (r.name != "VTKFile") throw Error::at_line("not a VTK XML file (the root is <" + r.name + ">)", file_, r.line);
        if (const auto* bo = r.attr("byte_order")) endian_ = *bo == "BigEndian" ? Endian::big : Endian::little;
        if (const auto* ht = r.attr("header_type")) {
            if (*ht == "UInt64") header_bytes_ = 8;
            else if (*ht != "UInt32") throw Error::at_line("unknown header_type " + *ht, file_, r.line);
        }
        if (const auto* c = r.attr("compressor")) {
            if (*c == "vtkZLibDataCompressor") compressed_ = true;
            else if (!c->empty())
                throw Error::at_line("compressor " + *c + " is not supported (only vtkZLibDataCompressor)", file_, r.line);
        }
        // The document holds the XML now; inline data is read from the file where it stands
        // (and let go there once decoded), appended data from its section.
        std::size_t keep = doc_.appended_start == std::string::npos ? bytes_.size() : doc_.appended_start;
        for (const XmlNode& n : doc_.nodes)
            if (!n.text_copied && n.text_end > n.text_begin) keep = std::min(keep, n.text_begin);
        bytes_.drop_before(keep);
    }

    const XmlDoc& doc() const { return doc_; }
    const std::string& file() const { return file_; }
    std::string type() const {
        const auto* t = doc_.root().attr("type");
        return t ? *t : std::string();
    }

    /// Throws (naming the element's line) when the DataArray cannot hold n_values: before
    /// anything is allocated for them, a count from a header or an attribute that the file
    /// could never hold is a lie, not an allocation. Each value takes a character of ascii
    /// text at least, or its bytes in the file: at most the file's size, times deflate's
    /// largest ratio (1032:1) when compressed.
    void check_count(const XmlNode& da, std::size_t n_values) const { check_count(da, n_values, type_of(da)); }
    void check_count(const XmlNode& da, std::size_t n_values, XType type) const {
        const std::string* format = da.attr("format");
        if (format && *format == "ascii") {
            if (n_values > doc_.text(da).size())
                fail(da, std::to_string(n_values) + " values expected; the DataArray's text is too short");
            return;
        }
        const std::size_t elem = xtype_size(type);
        const double most = static_cast<double>(bytes_.size()) * (compressed_ ? 1032.0 : 1.0) / static_cast<double>(elem);
        if (static_cast<double>(n_values) > most)
            fail(da, std::to_string(n_values) + " values expected; the file (" + std::to_string(bytes_.size()) +
                         " bytes) cannot hold them");
    }

    /// The values of a DataArray, n_values of them, converted to T.
    template <class T>
    std::vector<T> values(const XmlNode& da, std::size_t n_values) const {
        check_count(da, n_values);
        std::vector<T> out;
        reserve_huge(out, n_values);
        out.resize(n_values);
        values_into(da, std::span<T>(out));
        return out;
    }
    /// The same into `out` (out.size() values): inflated or copied straight there when the
    /// file's type is T, converted from one raw copy otherwise.
    template <class T>
    void values_into(const XmlNode& da, std::span<T> out) const;
    /// The strings of an <Array type="String">: n_strings of them, each ended by a 0 byte.
    std::vector<std::string> strings(const XmlNode& da, std::size_t n_strings) const;
    XType type_of(const XmlNode& da) const {
        const auto* t = da.attr("type");
        if (!t) fail(da, "<DataArray> has no type");
        const auto xt = parse_xtype(*t);
        if (!xt) fail(da, "unknown DataArray type " + *t);
        return *xt;
    }
    int components(const XmlNode& da) const {
        const std::uint64_t nc = da.attr("NumberOfComponents") ? parse_count(da, "NumberOfComponents", file_) : 1;
        if (nc < 1 || nc > 64) fail(da, "NumberOfComponents=" + std::to_string(nc));
        return static_cast<int>(nc);
    }
    [[noreturn]] void fail(const XmlNode& n, const std::string& what) const {
        throw Error::at_line(what, file_, n.line);
    }

    FileField field(const XmlNode& da, std::size_t n_tuples, bool on_cells) const {
        FileField f;
        const auto* name = da.attr("Name");
        f.name = name && !name->empty() ? *name : std::string("unnamed");
        f.on_cells = on_cells;
        f.n_components = components(da);
        f.integer = xtype_integer(type_of(da));
        f.values = values<double>(da, n_tuples * static_cast<std::size_t>(f.n_components));
        return f;
    }

private:
    /// A binary DataArray's encoded bytes: base64 decoded into `decoded` (inline, or an
    /// appended base64 section), or a view of the appended raw section (`at` its offset).
    std::span<const std::uint8_t> encoded(const XmlNode& da, DefaultInitVector<std::uint8_t>& decoded,
                                          std::size_t& at) const;
    /// Binary payload p: header word(s), then raw or zlib blocks, of n_bytes raw bytes. `at`
    /// is the file offset of p (appended raw data) or npos (base64: errors name the element's
    /// line). Uncompressed: a view of the raw bytes in p. Compressed: inflated into `into`
    /// (n_bytes), which is returned.
    std::span<const std::uint8_t> payload(const XmlNode& da, std::span<const std::uint8_t> p, std::size_t at,
                                          std::size_t n_bytes, std::span<std::uint8_t> into) const;

    MappedFile bytes_;
    std::string file_;
    XmlDoc doc_;
    Endian endian_ = Endian::little;
    int header_bytes_ = 4;
    bool compressed_ = false;
};

std::span<const std::uint8_t> XmlReader::payload(const XmlNode& da, std::span<const std::uint8_t> p, std::size_t at,
                                                 std::size_t n_bytes, std::span<std::uint8_t> into) const {
    auto bad = [&](const std::string& what, std::size_t local) -> void {
        if (at != std::string::npos) throw Error::at_byte(what, file_, at + local);
        fail(da, what);
    };
    ByteCursor c(p, file_, endian_);
    auto word = [&]() -> std::uint64_t {
        if (c.remaining() < std::size_t(header_bytes_)) bad("data ends inside its header", c.offset());
        return header_bytes_ == 8 ? c.read<std::uint64_t>() : c.read<std::uint32_t>();
    };
    if (!compressed_) {
        const std::uint64_t n = word();
        if (n != n_bytes)
            bad("data header says " + std::to_string(n) + " bytes; " + std::to_string(n_bytes) + " expected", 0);
        if (c.remaining() < n_bytes) bad("data ends early: " + std::to_string(n_bytes) + " bytes expected, " +
                                             std::to_string(c.remaining()) + " left", c.offset());
        return p.subspan(c.offset(), n_bytes);
    }
    const std::uint64_t nb = word(), bs = word(), last = word();
    if (nb > c.remaining() / std::size_t(header_bytes_)) bad("compressed data header claims " + std::to_string(nb) + " blocks", 0);
    if (bs > (std::uint64_t(1) << 32) || last > bs) bad("compressed data header has a bad block size", 0);
    const std::uint64_t total = nb == 0 ? 0 : (nb - 1) * bs + (last == 0 ? bs : last);
    if (total != n_bytes)
        bad("compressed data holds " + std::to_string(total) + " bytes; " + std::to_string(n_bytes) + " expected", 0);
    std::vector<std::uint64_t> sizes(nb);
    std::uint64_t packed = 0;
    for (auto& s : sizes) s = word(), packed += s;
    if (total > 1040 * packed + 1024) bad("compressed data claims more bytes than zlib can produce from it", 0);
    // Where each block starts, checked; then the blocks (independent zlib streams) are
    // inflated in parallel, and the first corrupt one is reported.
    std::vector<std::size_t> starts(nb);
    std::size_t src = c.offset();
    for (std::uint64_t b = 0; b < nb; ++b) {
        if (sizes[b] > p.size() - src) bad("compressed block " + std::to_string(b) + " runs past the end of the data", src);
        starts[b] = src;
        src += sizes[b];
    }
    std::atomic<std::size_t> first_bad{nb};
    tbb::parallel_for(std::size_t(0), std::size_t(nb), [&](std::size_t b) {
        const std::size_t dst = b * bs, raw = b + 1 == nb ? n_bytes - dst : bs;
        if (!detail::zlib_uncompress(p.subspan(starts[b], sizes[b]), into.subspan(dst, raw))) {
            std::size_t seen = first_bad.load();
            while (b < seen && !first_bad.compare_exchange_weak(seen, b)) {}
        }
    });
    if (const std::size_t b = first_bad.load(); b < nb) bad("corrupt zlib data in block " + std::to_string(b), starts[b]);
    return into.first(n_bytes);
}

std::span<const std::uint8_t> XmlReader::encoded(const XmlNode& da, DefaultInitVector<std::uint8_t>& decoded,
                                                 std::size_t& at) const {
    const std::string* format = da.attr("format");
    // The payload: base64 decoded (inline, or an appended base64 section), or a view of the
    // appended raw section. Inline text is decoded from the file's own bytes.
    std::span<const std::uint8_t> p;
    const auto decode = [&](std::string_view text, auto&& on_bad) {
        std::size_t bad_at = 0;
        if (!detail::base64_decode(text, decoded, bad_at)) on_bad(bad_at);
        p = decoded;
    };
    if (*format == "binary") {
        decode(doc_.text(da), [&](std::size_t bad_at) {
            fail(da, "bad base64 data at character " + std::to_string(bad_at) + " of the DataArray");
        });
        if (!da.text_copied) bytes_.drop(da.text_begin, da.text_end);
    } else if (*format == "appended") {
        if (doc_.appended_start == std::string::npos) fail(da, "format=\"appended\" but the file has no <AppendedData>");
        const std::uint64_t off = parse_count(da, "offset", file_);
        const std::size_t base = doc_.appended_start;
        if (off > doc_.appended_end - base) fail(da, "offset " + std::to_string(off) + " is past the appended data");
        const std::size_t from = base + static_cast<std::size_t>(off);
        const XmlNode* ad = doc_.child(doc_.root(), "AppendedData");
        const std::string* enc = ad ? ad->attr("encoding") : nullptr;
        if (enc && *enc == "base64") {
            // Decode up to the next array's offset (or the section's end).
            std::size_t to = doc_.appended_end;
            for (const XmlNode& other : doc_.nodes)
                if ((other.name == "DataArray" || other.name == "Array") && other.attr("offset") && other.attr("format") && *other.attr("format") == "appended") {
                    std::uint64_t o = 0;
                    if (TextCursor::parse(std::string_view(*other.attr("offset")), o) && base + o > from)
                        to = std::min<std::size_t>(to, base + static_cast<std::size_t>(o));
                }
            decode(std::string_view(reinterpret_cast<const char*>(bytes_.data()) + from, to - from),
                   [&](std::size_t bad_at) { throw Error::at_byte("bad base64 appended data", file_, from + bad_at); });
        } else {
            p = std::span<const std::uint8_t>(bytes_).subspan(from, doc_.appended_end - from);
            at = from;
        }
    } else {
        fail(da, "unknown DataArray format \"" + *format + "\"");
    }
    return p;
}

std::vector<std::string> XmlReader::strings(const XmlNode& da, std::size_t n_strings) const {
    const std::string* format = da.attr("format");
    if (!format) fail(da, "<" + da.name + "> has no format");
    std::vector<std::uint8_t> bytes;
    if (*format == "ascii") {
        const std::string_view text = doc_.text(da);
        TextCursor tc(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), file_);
        try {
            while (!tc.at_end()) bytes.push_back(tc.number<std::uint8_t>("a character code"));
        } catch (const Error& e) {
            throw Error::at_line(e.message() + " in a string array", file_, da.line + e.position() - 1);
        }
    } else {
        // The byte count is only in the data's header: read it, then the bytes as UInt8.
        DefaultInitVector<std::uint8_t> decoded;
        std::size_t at = std::string::npos;
        const std::span<const std::uint8_t> p = encoded(da, decoded, at);
        ByteCursor c(p, file_, endian_);
        const auto word = [&]() -> std::uint64_t {
            if (c.remaining() < std::size_t(header_bytes_)) fail(da, "string data ends inside its header");
            return header_bytes_ == 8 ? c.read<std::uint64_t>() : c.read<std::uint32_t>();
        };
        std::uint64_t n_bytes = word();
        if (compressed_) {
            const std::uint64_t bs = word(), last = word();
            n_bytes = n_bytes == 0 ? 0 : (n_bytes - 1) * bs + (last == 0 ? bs : last);
        }
        check_count(da, n_bytes, XType::u8);
        bytes.resize(n_bytes);
        DefaultInitVector<std::uint8_t> inflated;
        if (compressed_) inflated.resize(n_bytes);
        const auto raw = payload(da, p, at, n_bytes, inflated);
        std::copy(raw.begin(), raw.end(), bytes.begin());
    }
    std::vector<std::string> out;
    std::size_t begin = 0;
    for (std::size_t i = 0; i < bytes.size(); ++i)
        if (bytes[i] == 0) out.emplace_back(reinterpret_cast<const char*>(bytes.data()) + begin, i - begin), begin = i + 1;
    if (out.size() != n_strings)
        fail(da, "string array '" + (da.attr("Name") ? *da.attr("Name") : std::string()) + "' holds " +
                     std::to_string(out.size()) + " strings; " + std::to_string(n_strings) + " expected");
    return out;
}

template <class T>
void XmlReader::values_into(const XmlNode& da, std::span<T> out) const {
    const std::size_t n = out.size();
    const XType t = type_of(da);
    const std::string* format = da.attr("format");
    if (!format) fail(da, "<DataArray> has no format");
    if (*format == "ascii") {
        const std::string_view text = doc_.text(da);
        // Each value takes a character at least: a larger count is a lie, not an allocation.
        if (n > text.size()) fail(da, std::to_string(n) + " values expected; the DataArray's text is too short");
        const auto* p = reinterpret_cast<const std::uint8_t*>(text.data());
        TextCursor tc(std::span<const std::uint8_t>(p, text.size()), file_);
        try {
            for (std::size_t i = 0; i < n; ++i) {
                if constexpr (std::is_integral_v<T>) {
                    if (xtype_integer(t)) out[i] = tc.number<T>("an integer");
                    else out[i] = static_cast<T>(tc.number<double>("a number"));
                } else {
                    out[i] = tc.number<T>("a number");
                }
            }
            if (!tc.at_end()) tc.fail("more values than the " + std::to_string(n) + " expected");
        } catch (const Error& e) {
            throw Error::at_line(e.message() + " in DataArray", file_, da.line + e.position() - 1);
        }
        return;
    }
    const std::size_t elem = xtype_size(t);
    if (n > std::numeric_limits<std::size_t>::max() / elem) fail(da, "array too large");
    DefaultInitVector<std::uint8_t> decoded;
    std::size_t at = std::string::npos;
    const std::span<const std::uint8_t> p = encoded(da, decoded, at);
    const std::size_t n_bytes = n * elem;
    if (xtype_is<T>(t) && endian_ == native_endian) {
        // The file's array is T already: inflated, or copied, straight into out.
        const std::span<std::uint8_t> dst(reinterpret_cast<std::uint8_t*>(out.data()), n_bytes);
        const auto raw = payload(da, p, at, n_bytes, dst);
        if (raw.data() != dst.data() && n_bytes) std::memcpy(dst.data(), raw.data(), n_bytes);
        return;
    }
    DefaultInitVector<std::uint8_t> inflated;
    if (compressed_) inflated.resize(n_bytes), advise_huge_pages(inflated.data(), n_bytes);
    const auto raw = payload(da, p, at, n_bytes, inflated);
    convert_raw(t, raw.data(), n, endian_, out.data());
}

const XmlNode* named_array(const XmlDoc& doc, const XmlNode& parent, std::string_view name) {
    for (const XmlNode* da : doc.children(parent, "DataArray")) {
        const auto* n = da->attr("Name");
        if (n && *n == name) return da;
    }
    return nullptr;
}

std::vector<glm::dvec3> read_points(const XmlReader& r, const XmlNode& piece, std::size_t n) {
    const XmlNode* pts = r.doc().child(piece, "Points");
    if (!pts) {
        if (n == 0) return {};
        r.fail(piece, "<Piece> has no <Points>");
    }
    const auto arrays = r.doc().children(*pts, "DataArray");
    if (arrays.empty()) r.fail(*pts, "<Points> has no DataArray");
    const XmlNode& da = *arrays[0];
    if (r.components(da) != 3) r.fail(da, "points need NumberOfComponents=\"3\"");
    if (n > std::numeric_limits<std::size_t>::max() / 3) r.fail(da, "array too large");
    r.check_count(da, 3 * n);
    std::vector<glm::dvec3> p;
    reserve_huge(p, n);
    p.resize(n);
    r.values_into(da, std::span<double>(n ? &p[0].x : nullptr, 3 * n));
    for (std::size_t i = 0; i < n; ++i)
        if (!std::isfinite(p[i].x) || !std::isfinite(p[i].y) || !std::isfinite(p[i].z))
            r.fail(da, "point " + std::to_string(i) + " has a non-finite coordinate");
    return p;
}

/// The piece's point or cell arrays as fields; the ones no property can hold (strings, bits)
/// are named in `not_read`.
void read_data(const XmlReader& r, const XmlNode& piece, const char* section, std::size_t n, bool on_cells,
               std::vector<FileField>& out, std::vector<std::string>& not_read) {
    const XmlNode* s = r.doc().child(piece, section);
    if (!s) return;
    for (std::size_t c : s->children) {
        const XmlNode& da = r.doc().nodes[c];
        if (da.name != "DataArray" && da.name != "Array") continue;
        const auto* t = da.attr("type");
        if (da.name == "Array" || (t && (*t == "String" || *t == "Bit"))) {
            const auto* name = da.attr("Name");
            not_read.push_back((name ? *name : std::string("unnamed")) + " (" + (t ? *t : std::string("untyped")) + ")");
            continue;
        }
        out.push_back(r.field(da, n, on_cells));
    }
}

/// A grid element's <FieldData>: single numbers into `attributes`, other numeric and string
/// arrays into `arrays`; bit arrays are named in `not_read`.
void read_field_data(const XmlReader& r, const XmlNode& grid_node, std::map<std::string, double, std::less<>>& attributes,
                     std::vector<DatasetArray>& arrays, std::vector<std::string>& not_read) {
    const XmlNode* fd = r.doc().child(grid_node, "FieldData");
    if (!fd) return;
    for (std::size_t c : fd->children) {
        const XmlNode& da = r.doc().nodes[c];
        if (da.name != "DataArray" && da.name != "Array") continue;
        const auto* t = da.attr("type");
        const auto* name = da.attr("Name");
        DatasetArray a;
        a.name = name && !name->empty() ? *name : std::string("unnamed");
        if (t && *t == "Bit") {
            not_read.push_back(a.name + " (Bit)");
            continue;
        }
        const std::uint64_t nt = da.attr("NumberOfTuples") ? parse_count(da, "NumberOfTuples", r.file()) : 1;
        a.n_components = r.components(da);
        const std::size_t n = static_cast<std::size_t>(nt) * static_cast<std::size_t>(a.n_components);
        if (t && *t == "String") {
            a.is_string = true;
            a.strings = r.strings(da, n);
        } else {
            a.integer = xtype_integer(r.type_of(da));
            a.values = r.values<double>(da, n);
            if (n == 1 && !attributes.contains(a.name)) {
                attributes[a.name] = a.values[0];
                continue;
            }
        }
        arrays.push_back(std::move(a));
    }
}

/// One line naming the arrays a VTK XML file held that polyvol does not keep, counted in
/// read_counts ("arrays_not_read").
void note_not_read(MeshData& m, std::vector<std::string>& not_read, const std::string& file) {
    if (not_read.empty()) return;
    std::sort(not_read.begin(), not_read.end());  // pieces name the same arrays again
    not_read.erase(std::unique(not_read.begin(), not_read.end()), not_read.end());
    std::string list;
    for (const std::string& n : not_read) list += (list.empty() ? "" : ", ") + n;
    note(file, "arrays not read (no field holds strings or bits per point or cell): " + list);
    m.read_counts["arrays_not_read"] = not_read.size();
}

/// Fields of several pieces joined; a field missing from some piece is dropped.
std::vector<FileField> join_fields(std::vector<std::vector<FileField>>& pieces, const std::string& file) {
    if (pieces.size() == 1) return std::move(pieces[0]);
    std::vector<FileField> out;
    for (FileField& f : pieces[0]) {
        bool everywhere = true;
        for (std::size_t p = 1; p < pieces.size() && everywhere; ++p) {
            const auto it = std::find_if(pieces[p].begin(), pieces[p].end(), [&](const FileField& g) {
                return g.name == f.name && g.on_cells == f.on_cells && g.n_components == f.n_components;
            });
            everywhere = it != pieces[p].end();
        }
        if (!everywhere) {
            note(file, "field '" + f.name + "' is missing from some pieces; not read");
            continue;
        }
        FileField j = std::move(f);
        for (std::size_t p = 1; p < pieces.size(); ++p) {
            auto it = std::find_if(pieces[p].begin(), pieces[p].end(),
                                   [&](const FileField& g) { return g.name == j.name && g.on_cells == j.on_cells; });
            j.values.insert(j.values.end(), it->values.begin(), it->values.end());
            j.integer = j.integer && it->integer;
        }
        out.push_back(std::move(j));
    }
    return out;
}

/// Cells all of one linear, non-polyhedral type with 32-bit connectivity in range, read
/// straight into `cells` (empty): false, with `cells` untouched, for anything else.
bool read_uniform_cells(const XmlReader& r, const XmlNode& conn_n, std::span<const std::int64_t> types,
                        std::span<const std::int64_t> offsets, std::uint64_t n_points, CellArrays& cells) {
    const XType t = r.type_of(conn_n);
    if (types.empty() || !xtype_integer(t) || xtype_size(t) != sizeof(Index)) return false;
    const auto ft = detail::from_vtk_code(types[0]);
    if (!ft || ft->quadratic || ft->type == CellType::polyhedron) return false;
    const auto stride = static_cast<std::size_t>(ft->n_nodes);
    for (std::size_t c = 0; c < types.size(); ++c)
        if (types[c] != types[0] || offsets[c + 1] != std::int64_t((c + 1) * stride)) return false;
    auto ids = r.values<Index>(conn_n, types.size() * stride);
    Index top = 0;
    for (Index v : ids) top = std::max(top, v);
    if (!ids.empty() && top >= n_points) return false;
    cells.type.assign(types.size(), ft->type);
    cells.vertices = RaggedArray::uniform(stride, std::move(ids));
    return true;
}

MeshData read_unstructured(const XmlReader& r) {
    const XmlDoc& doc = r.doc();
    const XmlNode* grid = doc.child(doc.root(), "UnstructuredGrid");
    if (!grid) r.fail(doc.root(), "no <UnstructuredGrid> element");
    std::vector<glm::dvec3> positions;
    CellArrays cells;
    std::vector<std::vector<FileField>> piece_fields;
    std::size_t quadratic = 0;
    std::vector<Index> row;
    std::vector<std::vector<Index>> poly_faces;
    SetAsideCells aside;
    detail::KeptCells kept;
    std::size_t file_cells = 0;  // the cells of earlier pieces
    std::vector<std::string> not_read;
    for (const XmlNode* piece : doc.children(*grid, "Piece")) {
        const std::uint64_t np = parse_count(*piece, "NumberOfPoints", r.file());
        const std::uint64_t nc = parse_count(*piece, "NumberOfCells", r.file());
        if (np >= invalid_index || nc >= invalid_index) r.fail(*piece, "too many points or cells");
        // The piece's points (24 bytes), cells (a type, an offset and up to 8 ids) and a
        // scalar per point and cell, beside what is read so far.
        check_memory(saturating_add(saturating_mul(np, 32), saturating_mul(nc, 1 + 9 * sizeof(Index) + 8)),
                     "a piece of " + std::to_string(np) + " points and " + std::to_string(nc) + " cells", r.file());
        const std::size_t base = positions.size();
        if (base + np >= invalid_index) r.fail(*piece, "too many points");
        auto p = read_points(r, *piece, static_cast<std::size_t>(np));
        if (positions.empty()) positions = std::move(p);
        else positions.insert(positions.end(), p.begin(), p.end());

        const XmlNode* cn = doc.child(*piece, "Cells");
        if (!cn && nc) r.fail(*piece, "<Piece> has no <Cells>");
        if (nc) {
            const XmlNode* conn_n = named_array(doc, *cn, "connectivity");
            const XmlNode* off_n = named_array(doc, *cn, "offsets");
            const XmlNode* types_n = named_array(doc, *cn, "types");
            if (!conn_n || !off_n || !types_n) r.fail(*cn, "<Cells> needs connectivity, offsets and types arrays");
            const auto types = r.values<std::int64_t>(*types_n, static_cast<std::size_t>(nc));
            // offsets: nc end offsets (file versions up to 1.0) or nc + 1 starting at 0 (2.x).
            std::uint64_t n_off = nc;
            if (const auto* v = doc.root().attr("version"); v && !v->empty() && (*v)[0] >= '2') n_off = nc + 1;
            auto offsets = r.values<std::int64_t>(*off_n, static_cast<std::size_t>(n_off));
            if (n_off == nc) offsets.insert(offsets.begin(), 0);
            const std::int64_t n_conn = offsets.back();
            for (std::size_t c = 0; c < nc; ++c)
                if (offsets[c + 1] < offsets[c]) r.fail(*off_n, "cell offsets decrease at cell " + std::to_string(c));
            if (offsets[0] != 0 || n_conn < 0) r.fail(*off_n, "bad cell offsets");
            // One piece of cells of one linear type, 32-bit ids: the file's connectivity is
            // the cell array itself. Anything else (or a bad index: it is reported there)
            // goes cell by cell.
            if (cells.size() != 0 || !read_uniform_cells(r, *conn_n, types, offsets, np, cells)) {
                const auto conn = r.values<std::int64_t>(*conn_n, static_cast<std::size_t>(n_conn));
                reserve_huge(cells.type, cells.type.size() + nc);
                reserve_huge(cells.vertices.values(), cells.vertices.values().size() + conn.size());
                const XmlNode* faces_n = named_array(doc, *cn, "faces");
                const XmlNode* faceoff_n = named_array(doc, *cn, "faceoffsets");
                std::vector<std::int64_t> faces, faceoffsets;
                if (faces_n && faceoff_n) {
                    faceoffsets = r.values<std::int64_t>(*faceoff_n, static_cast<std::size_t>(nc));
                    std::int64_t n_faces = 0;
                    for (auto o : faceoffsets) n_faces = std::max(n_faces, o);
                    faces = r.values<std::int64_t>(*faces_n, static_cast<std::size_t>(n_faces));
                }
                std::int64_t face_start = 0;
                for (std::size_t c = 0; c < nc; ++c) {
                    const auto ft = detail::from_vtk_code(types[c]);
                    auto id = [&](std::int64_t v, const XmlNode& where) {
                        if (v < 0 || std::uint64_t(v) >= np)
                            r.fail(where, "cell " + std::to_string(c) + " uses point " + std::to_string(v) + " of only " +
                                              std::to_string(np));
                        return static_cast<Index>(base + static_cast<std::size_t>(v));
                    };
                    const std::size_t b = static_cast<std::size_t>(offsets[c]);
                    const std::size_t count = static_cast<std::size_t>(offsets[c + 1] - offsets[c]);
                    if (!ft) {
                        const auto lt = detail::lower_from_vtk_code(types[c]);
                        if (!lt)
                            r.fail(*types_n, "cell " + std::to_string(c) + " has VTK cell type " + std::to_string(types[c]) +
                                                 ", which is no cell polyvol reads (volume 10, 12, 13, 14, 42; quadratic "
                                                 "24-27, 29, 32; below volume 1-9, 21-23, 28, 34, 35)");
                        if (const std::string e = detail::lower_count_error(*lt, count); !e.empty())
                            r.fail(*conn_n, "cell " + std::to_string(c) + " of VTK type " + std::to_string(types[c]) + " " + e);
                        row.resize(count);
                        for (std::size_t k = 0; k < count; ++k) row[k] = id(conn[b + k], *conn_n);
                        detail::set_aside(aside, *lt, row);
                        kept.aside(file_cells + c);
                        continue;
                    }
                    kept.volume(file_cells + c);
                    if (ft->type == CellType::polyhedron) {
                        if (faceoffsets.empty() || faceoffsets[c] < 0) r.fail(*cn, "polyhedron " + std::to_string(c) + " without faces");
                        // faceoffsets[c] is the end of this cell's face list; it starts where the
                        // previous polyhedron's ended.
                        std::size_t q = static_cast<std::size_t>(face_start);
                        const std::size_t end = static_cast<std::size_t>(faceoffsets[c]);
                        face_start = faceoffsets[c];
                        if (q >= end || end > faces.size()) r.fail(*faces_n, "polyhedron " + std::to_string(c) + " has a bad face list");
                        const std::int64_t nf = faces[q++];
                        poly_faces.clear();
                        for (std::int64_t f = 0; f < nf; ++f) {
                            if (q >= end || faces[q] < 3 || std::size_t(faces[q]) > end - q - 1)
                                r.fail(*faces_n, "polyhedron " + std::to_string(c) + " face " + std::to_string(f) + " overruns its list");
                            const std::size_t nv = static_cast<std::size_t>(faces[q++]);
                            std::vector<Index> face(nv);
                            for (std::size_t k = 0; k < nv; ++k) face[k] = id(faces[q + k], *faces_n);
                            q += nv;
                            poly_faces.push_back(std::move(face));
                        }
                        cells.add_polyhedron(poly_faces);
                        continue;
                    }
                    if (count != std::size_t(ft->n_nodes)) {
                        if (ft->quadratic || !detail::linear_lists_higher_order(ft->type, count))
                            r.fail(*conn_n, "cell " + std::to_string(c) + " of VTK type " + std::to_string(types[c]) +
                                                " has " + std::to_string(count) + " points, not " + std::to_string(ft->n_nodes));
                        ++aside.by_corners[{ft->type, static_cast<int>(count)}];
                    }
                    quadratic += ft->quadratic;
                    const int nv = descriptor(ft->type).n_vertices;
                    row.resize(static_cast<std::size_t>(nv));
                    for (int k = 0; k < nv; ++k) row[k] = id(conn[b + static_cast<std::size_t>(k)], *conn_n);
                    cells.add(ft->type, row);
                }
            }
        }
        std::vector<FileField> fields;
        read_data(r, *piece, "PointData", static_cast<std::size_t>(np), false, fields, not_read);
        read_data(r, *piece, "CellData", static_cast<std::size_t>(nc), true, fields, not_read);
        piece_fields.push_back(std::move(fields));
        file_cells += static_cast<std::size_t>(nc);
    }
    if (piece_fields.empty()) r.fail(*grid, "<UnstructuredGrid> has no <Piece>");
    detail::note_quadratic_cells(r.file(), quadratic);
    auto fields = join_fields(piece_fields, r.file());
    kept.keep_volume_cell_values(fields, aside);
    const std::size_t hidden_cells = detail::drop_hidden_cells(cells, fields);
    MeshData m = detail::make_mesh_data(detail::file_stem(r.file()), std::move(positions), std::move(cells));
    m.set_aside = std::move(aside);
    detail::note_hidden(m.read_counts, r.file(), detail::count_hidden_points(fields), false, hidden_cells, false);
    detail::attach_fields(m.vertex_properties, m.cell_properties, fields, r.file());
    read_field_data(r, *grid, m.attributes, m.dataset_arrays, not_read);
    note_not_read(m, not_read, r.file());
    return m;
}

std::array<std::int64_t, 6> parse_extent(const XmlReader& r, const XmlNode& n, const char* key) {
    const std::string* v = n.attr(key);
    if (!v) r.fail(n, "<" + n.name + "> has no " + key);
    std::array<std::int64_t, 6> e{};
    const auto* p = reinterpret_cast<const std::uint8_t*>(v->data());
    TextCursor tc(std::span<const std::uint8_t>(p, v->size()), r.file());
    try {
        for (auto& x : e) x = tc.number<std::int64_t>("an extent");
    } catch (const Error&) {
        r.fail(n, std::string(key) + "=\"" + *v + "\" is not six integers");
    }
    for (int a = 0; a < 3; ++a)
        if (e[2 * a + 1] < e[2 * a] || e[2 * a + 1] - e[2 * a] > (1 << 20)) r.fail(n, std::string("bad ") + key + " " + *v);
    return e;
}

MeshData read_structured(const XmlReader& r) {
    const XmlDoc& doc = r.doc();
    const XmlNode* grid = doc.child(doc.root(), "StructuredGrid");
    if (!grid) r.fail(doc.root(), "no <StructuredGrid> element");
    const auto whole = parse_extent(r, *grid, "WholeExtent");
    const std::array<Index, 3> dims{Index(whole[1] - whole[0] + 1), Index(whole[3] - whole[2] + 1),
                                    Index(whole[5] - whole[4] + 1)};
    const std::uint64_t n_points = std::uint64_t(dims[0]) * dims[1] * dims[2];
    if (n_points >= invalid_index) r.fail(*grid, "too many points");
    const std::array<Index, 3> cdims{std::max<Index>(dims[0], 2) - 1, std::max<Index>(dims[1], 2) - 1,
                                     std::max<Index>(dims[2], 2) - 1};
    std::vector<glm::dvec3> positions(n_points);
    std::vector<std::uint8_t> covered(n_points, 0);
    std::vector<FileField> fields;  // over the whole extent
    std::vector<std::string> not_read;
    bool first = true;
    for (const XmlNode* piece : doc.children(*grid, "Piece")) {
        const auto e = parse_extent(r, *piece, "Extent");
        for (int a = 0; a < 3; ++a)
            if (e[2 * a] < whole[2 * a] || e[2 * a + 1] > whole[2 * a + 1]) r.fail(*piece, "piece extent outside WholeExtent");
        const std::array<std::size_t, 3> pd{std::size_t(e[1] - e[0] + 1), std::size_t(e[3] - e[2] + 1),
                                            std::size_t(e[5] - e[4] + 1)};
        const std::array<std::size_t, 3> pc{std::max<std::size_t>(pd[0], 2) - 1, std::max<std::size_t>(pd[1], 2) - 1,
                                            std::max<std::size_t>(pd[2], 2) - 1};
        const std::size_t np = pd[0] * pd[1] * pd[2], nc = pc[0] * pc[1] * pc[2];
        const auto p = read_points(r, *piece, np);
        auto point_index = [&](std::size_t l) {
            const std::size_t i = l % pd[0], j = (l / pd[0]) % pd[1], k = l / (pd[0] * pd[1]);
            return std::size_t(i + std::size_t(e[0] - whole[0])) +
                   dims[0] * (std::size_t(j + std::size_t(e[2] - whole[2])) + dims[1] * std::size_t(k + std::size_t(e[4] - whole[4])));
        };
        auto cell_index = [&](std::size_t l) {
            const std::size_t i = l % pc[0], j = (l / pc[0]) % pc[1], k = l / (pc[0] * pc[1]);
            return std::size_t(i + std::size_t(e[0] - whole[0])) +
                   cdims[0] * (std::size_t(j + std::size_t(e[2] - whole[2])) + cdims[1] * std::size_t(k + std::size_t(e[4] - whole[4])));
        };
        for (std::size_t l = 0; l < np; ++l) positions[point_index(l)] = p[l], covered[point_index(l)] = 1;
        std::vector<FileField> pf;
        read_data(r, *piece, "PointData", np, false, pf, not_read);
        read_data(r, *piece, "CellData", nc, true, pf, not_read);
        for (FileField& f : pf) {
            const std::size_t ncomp = static_cast<std::size_t>(f.n_components);
            auto it = std::find_if(fields.begin(), fields.end(),
                                   [&](const FileField& g) { return g.name == f.name && g.on_cells == f.on_cells; });
            if (it == fields.end()) {
                if (!first) continue;  // only fields of the first piece, as for .vtu
                FileField w = f;
                w.values.assign((f.on_cells ? std::size_t(cdims[0]) * cdims[1] * cdims[2] : n_points) * ncomp, 0.0);
                fields.push_back(std::move(w));
                it = fields.end() - 1;
            }
            if (it->n_components != f.n_components) r.fail(*piece, "field '" + f.name + "' changes its component count");
            const std::size_t n = f.on_cells ? nc : np;
            for (std::size_t l = 0; l < n; ++l) {
                const std::size_t gidx = f.on_cells ? cell_index(l) : point_index(l);
                for (std::size_t k = 0; k < ncomp; ++k) it->values[gidx * ncomp + k] = f.values[l * ncomp + k];
            }
        }
        first = false;
    }
    if (first) r.fail(*grid, "<StructuredGrid> has no <Piece>");
    if (std::find(covered.begin(), covered.end(), 0) != covered.end()) r.fail(*grid, "the pieces do not cover WholeExtent");
    std::vector<std::int32_t> iblank;
    for (auto it = fields.begin(); it != fields.end(); ++it)
        if (!it->on_cells && it->name == "iblank" && it->integer && it->n_components == 1) {
            iblank.assign(it->values.begin(), it->values.end());
            fields.erase(it);
            break;
        }
    const std::size_t hidden_points = detail::blank_hidden_points(fields, n_points, iblank);
    MeshData m;
    try {
        m = make_curvilinear_mesh(detail::file_stem(r.file()), dims, std::move(positions), iblank);
    } catch (const Error& e) {
        throw Error(e.message(), r.file());
    }
    detail::keep_cell_values(fields, detail::unblanked_cells(dims, iblank));
    const std::size_t hidden_cells = detail::drop_hidden_cells(m.cells, fields);
    if (hidden_cells) {  // no longer a whole block
        m.kind = GridKind::unstructured, m.dims = {0, 0, 0};
        m.cell_properties.set_n_entities(m.cells.size());
    }
    detail::attach_fields(m.vertex_properties, m.cell_properties, fields, r.file());
    detail::note_hidden(m.read_counts, r.file(), hidden_points, true, hidden_cells, hidden_cells != 0);
    read_field_data(r, *grid, m.attributes, m.dataset_arrays, not_read);
    note_not_read(m, not_read, r.file());
    return m;
}

// ---- writing

void write_arrays(detail::VtkXmlDataWriter& w, std::string& xml, const std::vector<detail::OutField>& fields, bool on_cells) {
    bool any = false;
    for (const auto& f : fields) any = any || f.on_cells == on_cells;
    if (!any) return;
    xml += on_cells ? "      <CellData>\n" : "      <PointData>\n";
    for (const auto& f : fields) {
        if (f.on_cells != on_cells) continue;
        if (f.integers) w.data_array<std::int32_t>(xml, "        ", f.name, 1, std::span(f.integers, f.n));
        else if (f.scalars) w.data_array<double>(xml, "        ", f.name, 1, std::span(f.scalars, f.n));
        else if (f.tuples && f.integer_tuples) {
            w.data_array<std::int32_t>(xml, "        ", f.name, f.n_components,
                                       w.keep(std::vector<std::int32_t>(f.tuples, f.tuples + f.n * f.tuple_stride)));
        } else if (f.tuples) w.data_array<double>(xml, "        ", f.name, f.n_components, std::span(f.tuples, f.n * f.tuple_stride));
        else w.data_array<double>(xml, "        ", f.name, 3, std::span(f.n ? &f.vectors[0].x : nullptr, f.n * 3));
    }
    xml += on_cells ? "      </CellData>\n" : "      </PointData>\n";
}

void write_field_data(detail::VtkXmlDataWriter& w, std::string& xml, const MeshView& g) {
    if (g.attributes.empty() && g.dataset_arrays.empty()) return;
    xml += "    <FieldData>\n";
    for (const auto& [name, v] : g.attributes)
        w.data_array<double>(xml, "      ", name, 1, std::span(&v, 1), " NumberOfTuples=\"1\"");
    for (const DatasetArray& a : g.dataset_arrays) {
        const std::string tuples = " NumberOfTuples=\"" + std::to_string(a.n_tuples()) + "\"";
        if (a.is_string) {
            w.string_array(xml, "      ", a.name, a.n_components, a.strings);
        } else if (a.integer && std::all_of(a.values.begin(), a.values.end(), [](double v) {
                       return v >= std::numeric_limits<std::int32_t>::min() && v <= std::numeric_limits<std::int32_t>::max();
                   })) {
            w.data_array<std::int32_t>(xml, "      ", a.name, a.n_components,
                                       w.keep(std::vector<std::int32_t>(a.values.begin(), a.values.end())), tuples);
        } else {
            w.data_array<double>(xml, "      ", a.name, a.n_components, std::span<const double>(a.values), tuples);
        }
    }
    xml += "    </FieldData>\n";
}

void write_points(detail::VtkXmlDataWriter& w, std::string& xml, const MeshView& g) {
    xml += "      <Points>\n";
    w.data_array<double>(xml, "        ", "Points", 3,
                         std::span(g.positions.empty() ? nullptr : &g.positions[0].x, g.positions.size() * 3));
    xml += "      </Points>\n";
}

void finish(detail::VtkXmlDataWriter& w, std::string& xml, const std::string& path) {
    detail::ByteBuffer::stream_to(path, [&](detail::ByteBuffer& b) { w.finish(b, xml); });
}

}  // namespace

MeshData read_vtk_xml_data(const std::string& path) {
    XmlReader r(MappedFile(path), path);
    const std::string t = r.type();
    if (t == "UnstructuredGrid") return read_unstructured(r);
    if (t == "StructuredGrid") return read_structured(r);
    r.fail(r.doc().root(), "VTK XML type \"" + t + "\" is not read (UnstructuredGrid, StructuredGrid)");
}

Grid read_vtk_xml(const std::string& path) { return to_grid(read_vtk_xml_data(path), path); }

Surface read_vtp(const std::string& path) {
    const XmlReader r(MappedFile(path), path);
    if (r.type() != "PolyData") r.fail(r.doc().root(), "not a PolyData file (VTKFile type \"" + r.type() + "\")");
    const XmlDoc& doc = r.doc();
    const XmlNode* polydata = doc.child(doc.root(), "PolyData");
    if (!polydata) r.fail(doc.root(), "no <PolyData> element");
    Surface s;
    s.name = std::filesystem::path(path).stem().string();
    const bool end_offsets = [&] {  // n end offsets (file versions up to 1.0) or n + 1 from 0 (2.x)
        const auto* v = doc.root().attr("version");
        return !(v && !v->empty() && (*v)[0] >= '2');
    }();
    std::uint64_t verts = 0, lines = 0;
    std::vector<std::string> arrays;
    for (const XmlNode* piece : doc.children(*polydata, "Piece")) {
        const std::uint64_t np = parse_count(*piece, "NumberOfPoints", r.file());
        if (np >= invalid_index || s.positions.size() + np >= invalid_index) r.fail(*piece, "too many points");
        const auto base = static_cast<Index>(s.positions.size());
        const std::vector<glm::dvec3> p = read_points(r, *piece, static_cast<std::size_t>(np));
        s.positions.insert(s.positions.end(), p.begin(), p.end());
        verts += parse_count(*piece, "NumberOfVerts", r.file(), false);
        lines += parse_count(*piece, "NumberOfLines", r.file(), false);
        for (const char* data : {"PointData", "CellData"})
            if (const XmlNode* d = doc.child(*piece, data))
                for (const XmlNode* da : doc.children(*d, "DataArray"))
                    if (const auto* name = da->attr("Name")) arrays.push_back(*name);
        // Polygons fan out from their first corner; a strip's k-th triangle turns every other
        // time so that all face the strip's way.
        for (const bool strips : {false, true}) {
            const std::uint64_t n = parse_count(*piece, strips ? "NumberOfStrips" : "NumberOfPolys", r.file(), false);
            if (n == 0) continue;
            const char* section = strips ? "Strips" : "Polys";
            const XmlNode* sn = doc.child(*piece, section);
            if (!sn) r.fail(*piece, std::string("<Piece> has no <") + section + ">");
            const XmlNode* conn_n = named_array(doc, *sn, "connectivity");
            const XmlNode* off_n = named_array(doc, *sn, "offsets");
            if (!conn_n || !off_n) r.fail(*sn, std::string("<") + section + "> needs connectivity and offsets arrays");
            if (n >= invalid_index) r.fail(*sn, "too many cells");
            auto offsets = r.values<std::int64_t>(*off_n, static_cast<std::size_t>(end_offsets ? n : n + 1));
            if (end_offsets) offsets.insert(offsets.begin(), 0);
            for (std::size_t c = 0; c < n; ++c)
                if (offsets[c + 1] < offsets[c]) r.fail(*off_n, "offsets decrease at cell " + std::to_string(c));
            if (offsets[0] != 0) r.fail(*off_n, "bad offsets");
            const auto conn = r.values<std::int64_t>(*conn_n, static_cast<std::size_t>(offsets.back()));
            for (std::int64_t id : conn)
                if (id < 0 || static_cast<std::uint64_t>(id) >= np)
                    r.fail(*conn_n, "point index " + std::to_string(id) + " outside the piece's " + std::to_string(np) + " points");
            for (std::size_t c = 0; c < n; ++c) {
                const auto b = static_cast<std::size_t>(offsets[c]), count = static_cast<std::size_t>(offsets[c + 1]) - b;
                const auto at = [&](std::size_t k) { return base + static_cast<Index>(conn[b + k]); };
                for (std::size_t k = 2; k < count; ++k) {
                    if (!strips) s.triangles.push_back({at(0), at(k - 1), at(k)});
                    else if (k % 2 == 0) s.triangles.push_back({at(k - 2), at(k - 1), at(k)});
                    else s.triangles.push_back({at(k - 1), at(k - 2), at(k)});
                }
            }
        }
    }
    if (verts || lines) {
        note(path, std::to_string(verts) + " vertex and " + std::to_string(lines) + " line cells dropped (a surface holds triangles)");
        s.read_counts["points_dropped"] = verts;
        s.read_counts["lines_dropped"] = lines;
    }
    if (!arrays.empty()) {
        std::sort(arrays.begin(), arrays.end());
        arrays.erase(std::unique(arrays.begin(), arrays.end()), arrays.end());
        std::string list;
        for (const std::string& a : arrays) list += (list.empty() ? "" : ", ") + a;
        note(path, "arrays not read (a surface holds positions only): " + list);
        s.read_counts["arrays_not_read"] = arrays.size();
    }
    return s;
}

namespace {

/// The blocks of a .vtm, each grid read by `read_block(file, extension)`; PolyData blocks
/// (.vtp) are surfaces, kept in `surfaces`, or named as not read when it is null.
template <class Mesh, class ReadBlock>
std::vector<Mesh> read_vtm_blocks(const std::string& path, std::vector<Surface>* surfaces, ReadBlock&& read_block) {
    XmlReader r(MappedFile(path), path);
    if (r.type() != "vtkMultiBlockDataSet")
        r.fail(r.doc().root(), "not a multi-block file (VTKFile type \"" + r.type() + "\")");
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    std::vector<Mesh> grids;
    for (const XmlNode& n : r.doc().nodes) {  // document order flattens nested blocks
        if (n.name != "DataSet") continue;
        const std::string* file = n.attr("file");
        if (!file || file->empty()) continue;  // an empty block
        const std::string sub = (dir / *file).string();
        std::string ext = std::filesystem::path(sub).extension().string();
        const std::string* name = n.attr("name");
        if (ext == ".vtp") {
            if (!surfaces) {
                note(path, "surface block " + *file + " not read (grids only here)");
                continue;
            }
            Surface s = read_vtp(sub);
            if (name && !name->empty()) s.name = *name;
            surfaces->push_back(std::move(s));
            continue;
        }
        if (ext != ".vtk" && ext != ".vtu" && ext != ".vts")
            r.fail(n, "block file " + *file + " is not .vtu, .vts, .vtp or .vtk");
        Mesh g = read_block(sub, ext);
        if (name && !name->empty()) g.name = *name;
        grids.push_back(std::move(g));
    }
    return grids;
}

}  // namespace

std::vector<Grid> read_vtm(const std::string& path, std::vector<Surface>* surfaces) {
    return read_vtm_blocks<Grid>(path, surfaces, [](const std::string& file, const std::string& ext) {
        return ext == ".vtk" ? read_vtk_legacy(file) : read_vtk_xml(file);
    });
}

std::vector<MeshData> read_vtm_data(const std::string& path, std::vector<Surface>* surfaces) {
    return read_vtm_blocks<MeshData>(path, surfaces, [](const std::string& file, const std::string& ext) {
        return ext == ".vtk" ? read_vtk_legacy_data(file) : read_vtk_xml_data(file);
    });
}

void write_vtu(const MeshView& g, const std::string& path, const WriteOptions& options) {
    const auto fields = detail::out_fields(g, options.fields, path);
    detail::VtkXmlDataWriter w(options);
    const CellArrays& cells = g.cells;
    std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\"" + w.file_attributes() +
                      ">\n  <UnstructuredGrid>\n";
    write_field_data(w, xml, g);
    xml += "    <Piece NumberOfPoints=\"" + std::to_string(g.positions.size()) + "\" NumberOfCells=\"" +
           std::to_string(cells.size()) + "\">\n";
    write_arrays(w, xml, fields, false);
    write_arrays(w, xml, fields, true);
    write_points(w, xml, g);
    DefaultInitVector<std::uint8_t> types(cells.size());
    for (std::size_t c = 0; c < cells.size(); ++c) types[c] = static_cast<std::uint8_t>(detail::vtk_code(cells.type[c]));
    std::vector<std::int64_t> faces, faceoffsets;
    const bool has_poly = !cells.polyhedron_face_count.empty();
    if (has_poly) {
        std::size_t poly = 0, poly_row = 0;
        for (std::size_t c = 0; c < cells.size(); ++c) {
            if (cells.type[c] != CellType::polyhedron) {
                faceoffsets.push_back(-1);
                continue;
            }
            const Index nf = cells.polyhedron_face_count[poly++];
            faces.push_back(nf);
            for (Index f = 0; f < nf; ++f) {
                const auto fv = cells.polyhedron_faces[poly_row++];
                faces.push_back(static_cast<std::int64_t>(fv.size()));
                faces.insert(faces.end(), fv.begin(), fv.end());
            }
            faceoffsets.push_back(static_cast<std::int64_t>(faces.size()));
        }
    }
    xml += "      <Cells>\n";
    // Connectivity and offsets as Int32 when every value fits (half the bytes to write and
    // compress; VTK and meshio read either), Int64 otherwise.
    const std::vector<Index>& ids = cells.vertices.values();
    const auto write_cells = [&]<class I>() {
        DefaultInitVector<I> offsets(cells.size());
        for (std::size_t c = 0; c < cells.size(); ++c)
            offsets[c] = static_cast<I>(cells.vertices.row_begin(c) + cells.vertices.row_size(c));
        if constexpr (std::is_same_v<I, std::int32_t>) {
            static_assert(sizeof(Index) == sizeof(std::int32_t));
            w.data_array<std::int32_t>(xml, "        ", "connectivity", 1,
                                       std::span(reinterpret_cast<const std::int32_t*>(ids.data()), ids.size()));
        } else {
            w.data_array<std::int64_t>(xml, "        ", "connectivity", 1, w.keep(std::vector<std::int64_t>(ids.begin(), ids.end())));
        }
        w.data_array<I>(xml, "        ", "offsets", 1, w.keep(std::move(offsets)));
    };
    const bool int32 = ids.size() <= std::size_t(std::numeric_limits<std::int32_t>::max()) &&
                       g.positions.size() <= std::size_t(std::numeric_limits<std::int32_t>::max());
    if (int32) write_cells.template operator()<std::int32_t>();
    else write_cells.template operator()<std::int64_t>();
    w.data_array<std::uint8_t>(xml, "        ", "types", 1, types);
    if (has_poly) {
        w.data_array<std::int64_t>(xml, "        ", "faces", 1, faces);
        w.data_array<std::int64_t>(xml, "        ", "faceoffsets", 1, faceoffsets);
    }
    xml += "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n";
    finish(w, xml, path);
}

void write_vts(const MeshView& g, const std::string& path, const WriteOptions& options) {
    if (!g.is_complete_block())
        throw Error("grid '" + g.name + "' is not a curvilinear block with all its cells; write it as .vtu", path);
    const auto fields = detail::out_fields(g, options.fields, path);
    detail::VtkXmlDataWriter w(options);
    const auto [ni, nj, nk] = g.dims;
    const std::string extent =
        "0 " + std::to_string(ni - 1) + " 0 " + std::to_string(nj - 1) + " 0 " + std::to_string(nk - 1);
    std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"StructuredGrid\" version=\"1.0\"" + w.file_attributes() +
                      ">\n  <StructuredGrid WholeExtent=\"" + extent + "\">\n";
    write_field_data(w, xml, g);
    xml += "    <Piece Extent=\"" + extent + "\">\n";
    write_arrays(w, xml, fields, false);
    write_arrays(w, xml, fields, true);
    write_points(w, xml, g);
    xml += "    </Piece>\n  </StructuredGrid>\n";
    finish(w, xml, path);
}

void write_vtm(std::span<const Grid> grids, const std::string& path, const WriteOptions& options,
               std::span<const Surface> surfaces) {
    const std::vector<MeshView> views(grids.begin(), grids.end());
    write_vtm(std::span<const MeshView>(views), path, options, surfaces);
}

void write_vtm(std::span<const MeshView> grids, const std::string& path, const WriteOptions& options,
               std::span<const Surface> surfaces) {
    const std::filesystem::path p(path);
    const std::string stem = p.stem().string();
    const std::filesystem::path dir = p.parent_path() / stem;
    std::error_code ec;
    const bool had_dir = std::filesystem::exists(dir, ec);
    std::filesystem::create_directories(dir, ec);
    if (ec) throw Error("cannot create the block directory " + dir.string() + ": " + ec.message(), path);
    std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"vtkMultiBlockDataSet\" version=\"1.0\">\n"
                      "  <vtkMultiBlockDataSet>\n";
    // Every block goes to a ".part" file first and all are renamed once all are written: a
    // failed block leaves no block of this write behind (nor a directory made for it).
    std::vector<std::pair<std::filesystem::path, std::filesystem::path>> parts;  // (written, final)
    const auto discard = [&] {
        for (const auto& [part, final_path] : parts) std::filesystem::remove(part, ec);
        if (!had_dir) std::filesystem::remove(dir, ec);  // only when empty
    };
    const auto file_name = [](std::size_t i, const std::string& name, const char* ext) {
        std::string safe = name;
        for (char& c : safe)
            if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.') c = '_';
        return std::to_string(i) + "_" + safe + ext;
    };
    // Lists block i and returns the path its ".part" file is written at.
    const auto add_block = [&](std::size_t i, const std::string& name, const std::string& file) {
        parts.emplace_back(dir / (file + ".part"), dir / file);
        xml += "    <DataSet index=\"" + std::to_string(i) + "\" name=\"" + detail::VtkXmlDataWriter::escape(name) +
               "\" file=\"" + detail::VtkXmlDataWriter::escape(stem + "/" + file) + "\"/>\n";
        return parts.back().first.string();
    };
    try {
        for (std::size_t i = 0; i < grids.size(); ++i) {
            const MeshView& g = grids[i];
            const bool block = g.is_complete_block();
            const std::string part = add_block(i, g.name, file_name(i, g.name, block ? ".vts" : ".vtu"));
            if (block) write_vts(g, part, options);
            else write_vtu(g, part, options);
        }
        // Surfaces (opaque walls of the scene) after the grids, as PolyData triangles.
        for (std::size_t k = 0; k < surfaces.size(); ++k) {
            const Surface& sf = surfaces[k];
            const std::size_t i = grids.size() + k;
            const std::string part = add_block(i, sf.name, file_name(i, sf.name, ".vtp"));
            std::vector<Index> corners;
            corners.reserve(3 * sf.triangles.size());
            for (const auto& t : sf.triangles) corners.insert(corners.end(), t.begin(), t.end());
            write_polydata(part, sf.positions, RaggedArray::uniform(3, std::move(corners)), {}, options);
        }
        for (const auto& [part, final_path] : parts) {
            std::filesystem::rename(part, final_path, ec);
            if (ec) throw Error("cannot rename " + part.string() + " to " + final_path.string() + ": " + ec.message(), path);
        }
    } catch (...) {
        discard();
        throw;
    }
    xml += "  </vtkMultiBlockDataSet>\n</VTKFile>\n";
    detail::ByteBuffer b;
    b.text(xml);
    b.write_to(path);
}

}  // namespace polyvol
