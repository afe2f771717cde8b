// SPDX-License-Identifier: MIT
#include "vtk_xml_codec.hpp"

#include <libdeflate.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <memory>

namespace polyvol::detail {

namespace {
constexpr char b64_alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
constexpr std::size_t zlib_block = 32768;  // VTK's default block size

// Value of each character in the alphabet; -1 for every other (whitespace, '=', ...).
constexpr std::array<std::int8_t, 256> b64_values = [] {
    std::array<std::int8_t, 256> t{};
    t.fill(-1);
    for (int i = 0; i < 64; ++i) t[static_cast<unsigned char>(b64_alphabet[i])] = static_cast<std::int8_t>(i);
    return t;
}();

/// Encodes n bytes (whole groups of 3, but for a run's last) into text; returns its length.
std::size_t base64_groups(const std::uint8_t* in, std::size_t n, char* out) {
    char* o = out;
    std::size_t i = 0;
    for (; i + 3 <= n; i += 3) {
        const std::uint32_t v = (std::uint32_t(in[i]) << 16) | (std::uint32_t(in[i + 1]) << 8) | in[i + 2];
        *o++ = b64_alphabet[(v >> 18) & 63];
        *o++ = b64_alphabet[(v >> 12) & 63];
        *o++ = b64_alphabet[(v >> 6) & 63];
        *o++ = b64_alphabet[v & 63];
    }
    if (i < n) {
        const bool two = i + 1 < n;
        const std::uint32_t v = (std::uint32_t(in[i]) << 16) | (two ? std::uint32_t(in[i + 1]) << 8 : 0u);
        *o++ = b64_alphabet[(v >> 18) & 63];
        *o++ = b64_alphabet[(v >> 12) & 63];
        *o++ = two ? b64_alphabet[(v >> 6) & 63] : '=';
        *o++ = '=';
    }
    return static_cast<std::size_t>(o - out);
}
}  // namespace

void base64_encode(std::span<const std::span<const std::uint8_t>> parts, ByteBuffer& out) {
    // The parts are gathered a chunk at a time, so one run crosses their borders unpadded.
    constexpr std::size_t chunk = 3 * 4096;
    std::uint8_t in[chunk];
    char text[chunk / 3 * 4];
    std::size_t have = 0;
    for (std::span<const std::uint8_t> part : parts) {
        while (!part.empty()) {
            const std::size_t k = std::min(chunk - have, part.size());
            std::memcpy(in + have, part.data(), k);
            have += k;
            part = part.subspan(k);
            if (have == chunk) out.raw(text, base64_groups(in, chunk, text)), have = 0;
        }
    }
    out.raw(text, base64_groups(in, have, text));
}

bool base64_decode(std::string_view in, DefaultInitVector<std::uint8_t>& out, std::size_t& bad_at) {
    const std::size_t old = out.size();
    out.resize(old + in.size() / 4 * 3 + 3);
    std::uint8_t* o = out.data() + old;
    const auto* s = reinterpret_cast<const unsigned char*>(in.data());
    const std::size_t len = in.size();
    std::uint32_t acc = 0;
    int n = 0, pad = 0;
    for (std::size_t i = 0; i < len; ++i) {
        if (n == 0 && pad == 0) {
            // Whole groups of four alphabet characters: the bulk of any array.
            while (i + 4 <= len) {
                const int a = b64_values[s[i]], b = b64_values[s[i + 1]], c = b64_values[s[i + 2]],
                          d = b64_values[s[i + 3]];
                if ((a | b | c | d) < 0) break;
                const auto v = (std::uint32_t(a) << 18) | (std::uint32_t(b) << 12) | (std::uint32_t(c) << 6) |
                               std::uint32_t(d);
                o[0] = std::uint8_t(v >> 16), o[1] = std::uint8_t(v >> 8), o[2] = std::uint8_t(v);
                o += 3, i += 4;
            }
            if (i >= len) break;
        }
        const unsigned char ch = s[i];
        if (ch == ' ' || ch == '\n' || ch == '\r' || ch == '\t') continue;
        if (ch == '=') {
            // Padding ends a group; VTK's compressed arrays join separately padded groups.
            if (n < 2) return out.resize(old), bad_at = i, false;
            ++pad;
            if (n + pad == 4) {
                acc <<= 6 * (4 - n);
                *o++ = std::uint8_t(acc >> 16);
                if (n == 3) *o++ = std::uint8_t(acc >> 8);
                acc = 0, n = 0, pad = 0;
            }
            continue;
        }
        const int v = b64_values[ch];
        if (v < 0 || pad > 0) return out.resize(old), bad_at = i, false;
        acc = (acc << 6) | std::uint32_t(v);
        if (++n == 4) {
            o[0] = std::uint8_t(acc >> 16), o[1] = std::uint8_t(acc >> 8), o[2] = std::uint8_t(acc);
            o += 3;
            acc = 0, n = 0;
        }
    }
    out.resize(static_cast<std::size_t>(o - out.data()));
    if (n != 0 || pad != 0) return bad_at = len, false;
    return true;
}

namespace {
struct CompressorDeleter {
    void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
};
struct DecompressorDeleter {
    void operator()(libdeflate_decompressor* d) const { libdeflate_free_decompressor(d); }
};
}  // namespace

std::vector<std::uint8_t> zlib_compress(std::span<const std::uint8_t> in, int level) {
    // libdeflate's compressors are not thread-safe: one per thread (TBB's workers live on),
    // made again only when the level changes.
    thread_local std::unique_ptr<libdeflate_compressor, CompressorDeleter> compressor;
    thread_local int compressor_level = -1;
    thread_local std::vector<std::uint8_t> scratch;
    if (level < 0 || level > 12) throw Error("zlib compression level must be 0 to 12, not " + std::to_string(level));
    if (!compressor || compressor_level != level) {
        compressor.reset(libdeflate_alloc_compressor(level));
        if (!compressor) throw Error("out of memory for a zlib compressor");
        compressor_level = level;
    }
    scratch.resize(libdeflate_zlib_compress_bound(compressor.get(), in.size()));
    const std::size_t n = libdeflate_zlib_compress(compressor.get(), in.data(), in.size(), scratch.data(), scratch.size());
    if (n == 0) throw Error("zlib compression failed");
    return {scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(n)};
}

bool zlib_uncompress(std::span<const std::uint8_t> in, std::span<std::uint8_t> out) {
    thread_local std::unique_ptr<libdeflate_decompressor, DecompressorDeleter> decompressor;
    if (!decompressor) {
        decompressor.reset(libdeflate_alloc_decompressor());
        if (!decompressor) throw Error("out of memory for a zlib decompressor");
    }
    // No actual-size pointer: anything but exactly out.size() bytes is LIBDEFLATE_SHORT_OUTPUT.
    return libdeflate_zlib_decompress(decompressor.get(), in.data(), in.size(), out.data(), out.size(), nullptr) ==
           LIBDEFLATE_SUCCESS;
}

VtkXmlDataWriter::VtkXmlDataWriter(const WriteOptions& o)
    : encoding_(o.encoding), appended_mode_(o.vtk_appended), header_bytes_(o.vtk_header_bytes), level_(o.compression_level) {
    if (level_ < 0 || level_ > 12) throw Error("zlib compression level must be 0 to 12, not " + std::to_string(level_));
    if (header_bytes_ != 4 && header_bytes_ != 8)
        throw Error("VTK XML header size must be 4 or 8 bytes, not " + std::to_string(header_bytes_));
}

std::string VtkXmlDataWriter::file_attributes() const {
    std::string s = native_endian == Endian::little ? " byte_order=\"LittleEndian\"" : " byte_order=\"BigEndian\"";
    s += header_bytes_ == 8 ? " header_type=\"UInt64\"" : " header_type=\"UInt32\"";
    if (encoding_ == Encoding::compressed) s += " compressor=\"vtkZLibDataCompressor\"";
    return s;
}

std::string VtkXmlDataWriter::escape(std::string_view s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
        }
    }
    return out;
}

template <class T>
ByteBuffer VtkXmlDataWriter::ascii_text(std::string_view indent, std::span<const T> values) {
    ByteBuffer b;
    for (std::size_t i = 0; i < values.size(); ++i) {
        if (i % 12 == 0) b.text(i ? "\n" : ""), b.text(indent), b.text("  ");
        else b.byte(' ');
        b.number(values[i]);
    }
    return b;
}
template ByteBuffer VtkXmlDataWriter::ascii_text(std::string_view, std::span<const std::uint8_t>);
template ByteBuffer VtkXmlDataWriter::ascii_text(std::string_view, std::span<const std::int32_t>);
template ByteBuffer VtkXmlDataWriter::ascii_text(std::string_view, std::span<const std::int64_t>);
template ByteBuffer VtkXmlDataWriter::ascii_text(std::string_view, std::span<const float>);
template ByteBuffer VtkXmlDataWriter::ascii_text(std::string_view, std::span<const double>);

void VtkXmlDataWriter::open_element(std::string& xml, std::string_view indent, std::string_view tag,
                                    std::string_view type, std::string_view name, int n_components,
                                    std::string_view attributes) const {
    xml += indent;
    xml += '<';
    xml += tag;
    xml += " type=\"";
    xml += type;
    xml += '"';
    if (!name.empty()) xml += " Name=\"" + escape(name) + '"';
    xml += attributes;
    xml += " NumberOfComponents=\"" + std::to_string(n_components) + '"';
}

void VtkXmlDataWriter::close_ascii(std::string& xml, std::string_view indent, std::string_view tag,
                                   const ByteBuffer& values) const {
    xml += " format=\"ascii\">\n";
    xml.append(values.bytes().begin(), values.bytes().end());
    xml += "\n";
    xml += indent;
    xml += "</";
    xml += tag;
    xml += ">\n";
}

void VtkXmlDataWriter::binary_data(std::string& xml, std::string_view indent, std::string_view tag,
                                   std::span<const std::uint8_t> raw) {
    if (appended_mode_) {
        xml += " format=\"appended\" offset=\"" + std::to_string(appended_bytes_) + "\"/>\n";
        appended_.push_back(encode(raw));
        appended_bytes_ += appended_.back().size();
        return;
    }
    xml += " format=\"binary\">\n";
    xml += indent;
    xml += "  ";
    inline_.push_back({std::move(xml), encode(raw)});
    xml = "\n";
    xml += indent;
    xml += "</";
    xml += tag;
    xml += ">\n";
}

void VtkXmlDataWriter::string_array(std::string& xml, std::string_view indent, std::string_view name, int n_components,
                                    std::span<const std::string> strings) {
    std::vector<std::uint8_t> bytes;
    for (const std::string& s : strings) {
        bytes.insert(bytes.end(), s.begin(), s.end());
        bytes.push_back(0);
    }
    const std::span<const std::uint8_t> raw = keep(std::move(bytes));
    const std::string tuples =
        " NumberOfTuples=\"" + std::to_string(n_components > 0 ? strings.size() / std::size_t(n_components) : 0) + '"';
    open_element(xml, indent, "Array", "String", name, n_components, tuples);
    if (encoding_ == Encoding::ascii) {
        ByteBuffer b;
        for (std::size_t i = 0; i < raw.size(); ++i) {
            if (i % 24 == 0) b.text(i ? "\n" : ""), b.text(indent), b.text("  ");
            else b.byte(' ');
            b.number(std::int32_t(raw[i]));
        }
        close_ascii(xml, indent, "Array", b);
        return;
    }
    binary_data(xml, indent, "Array", raw);
}

void VtkXmlDataWriter::put_header_word(std::uint64_t v, std::vector<std::uint8_t>& out) const {
    if (header_bytes_ == 8) {
        const auto* p = reinterpret_cast<const std::uint8_t*>(&v);
        out.insert(out.end(), p, p + 8);
    } else {
        if (v > 0xffffffffu) throw Error("array of " + std::to_string(v) + " bytes needs a UInt64 header");
        const auto w = static_cast<std::uint32_t>(v);
        const auto* p = reinterpret_cast<const std::uint8_t*>(&w);
        out.insert(out.end(), p, p + 4);
    }
}

std::size_t VtkXmlDataWriter::Encoded::size() const {
    std::size_t n = header.size() + raw.size();
    for (const auto& b : blocks) n += b.size();
    return n;
}

std::vector<std::span<const std::uint8_t>> VtkXmlDataWriter::Encoded::parts() const {
    std::vector<std::span<const std::uint8_t>> p{header};
    if (!raw.empty()) p.push_back(raw);
    p.insert(p.end(), blocks.begin(), blocks.end());
    return p;
}

VtkXmlDataWriter::Encoded VtkXmlDataWriter::encode(std::span<const std::uint8_t> raw) const {
    Encoded e;
    if (encoding_ != Encoding::compressed) {
        put_header_word(raw.size(), e.header);
        e.raw = raw;
        return e;
    }
    const std::size_t nb = (raw.size() + zlib_block - 1) / zlib_block;
    // The blocks are independent zlib streams: compressed in parallel, kept apart, written
    // in order.
    e.blocks.resize(nb);
    tbb::parallel_for(std::size_t(0), nb, [&](std::size_t b) {
        e.blocks[b] = zlib_compress(raw.subspan(b * zlib_block, std::min(zlib_block, raw.size() - b * zlib_block)), level_);
    });
    put_header_word(nb, e.header);
    put_header_word(zlib_block, e.header);
    put_header_word(nb == 0 ? 0 : raw.size() - (nb - 1) * zlib_block, e.header);
    for (const auto& b : e.blocks) put_header_word(b.size(), e.header);
    return e;
}

void VtkXmlDataWriter::finish(ByteBuffer& out, const std::string& xml_tail) const {
    for (const InlineArray& a : inline_) {
        out.text(a.xml_before);
        if (encoding_ == Encoding::compressed) {
            // VTK encodes a compressed array's header and its blocks as two base64 runs.
            const std::span<const std::uint8_t> header[] = {a.data.header};
            base64_encode(header, out);
            const std::vector<std::span<const std::uint8_t>> blocks(a.data.blocks.begin(), a.data.blocks.end());
            base64_encode(blocks, out);
        } else {
            base64_encode(a.data.parts(), out);
        }
    }
    out.text(xml_tail);
    if (appended_mode_ && encoding_ != Encoding::ascii) {
        out.text("  <AppendedData encoding=\"raw\">\n   _");
        for (const Encoded& a : appended_)
            for (std::span<const std::uint8_t> p : a.parts()) out.raw(p.data(), p.size());
        out.text("\n  </AppendedData>\n");
    }
    out.text("</VTKFile>\n");
}

}  // namespace polyvol::detail
