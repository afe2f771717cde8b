// SPDX-License-Identifier: MIT
#include "vtk_xml_codec.hpp"

#include <tbb/parallel_for.h>
#include <zlib.h>

#include <algorithm>

namespace polyvol::detail {

namespace {
constexpr char b64_alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
constexpr std::size_t zlib_block = 32768;  // VTK's default block size

int b64_value(char c) {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
}
}  // namespace

void base64_encode(std::span<const std::uint8_t> in, std::string& out) {
    out.reserve(out.size() + (in.size() + 2) / 3 * 4);
    std::size_t i = 0;
    for (; i + 3 <= in.size(); i += 3) {
        const std::uint32_t v = (std::uint32_t(in[i]) << 16) | (std::uint32_t(in[i + 1]) << 8) | in[i + 2];
        out += b64_alphabet[(v >> 18) & 63];
        out += b64_alphabet[(v >> 12) & 63];
        out += b64_alphabet[(v >> 6) & 63];
        out += b64_alphabet[v & 63];
    }
    if (i < in.size()) {
        const bool two = i + 1 < in.size();
        const std::uint32_t v = (std::uint32_t(in[i]) << 16) | (two ? std::uint32_t(in[i + 1]) << 8 : 0u);
        out += b64_alphabet[(v >> 18) & 63];
        out += b64_alphabet[(v >> 12) & 63];
        out += two ? b64_alphabet[(v >> 6) & 63] : '=';
        out += '=';
    }
}

bool base64_decode(std::string_view in, std::vector<std::uint8_t>& out, std::size_t& bad_at) {
    std::uint32_t acc = 0;
    int n = 0, pad = 0;
    for (std::size_t i = 0; i < in.size(); ++i) {
        const char c = in[i];
        if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
        if (c == '=') {
            // Padding ends a group; VTK's compressed arrays join separately padded groups.
            if (n < 2) return bad_at = i, false;
            ++pad;
            if (n + pad == 4) {
                acc <<= 6 * (4 - n);
                out.push_back(std::uint8_t(acc >> 16));
                if (n == 3) out.push_back(std::uint8_t(acc >> 8));
                acc = 0, n = 0, pad = 0;
            }
            continue;
        }
        const int v = b64_value(c);
        if (v < 0 || pad > 0) return bad_at = i, false;
        acc = (acc << 6) | std::uint32_t(v);
        if (++n == 4) {
            out.push_back(std::uint8_t(acc >> 16));
            out.push_back(std::uint8_t(acc >> 8));
            out.push_back(std::uint8_t(acc));
            acc = 0, n = 0;
        }
    }
    if (n != 0 || pad != 0) return bad_at = in.size(), false;
    return true;
}

std::vector<std::uint8_t> zlib_compress(std::span<const std::uint8_t> in) {
    uLongf n = compressBound(static_cast<uLong>(in.size()));
    std::vector<std::uint8_t> out(n);
    if (compress2(out.data(), &n, in.data(), static_cast<uLong>(in.size()), 6) != Z_OK)
        throw Error("zlib compression failed");
    out.resize(n);
    return out;
}

bool zlib_uncompress(std::span<const std::uint8_t> in, std::span<std::uint8_t> out) {
    uLongf n = static_cast<uLongf>(out.size());
    const int rc = uncompress(out.data(), &n, in.data(), static_cast<uLong>(in.size()));
    return rc == Z_OK && n == out.size();
}

VtkXmlDataWriter::VtkXmlDataWriter(const WriteOptions& o)
    : encoding_(o.encoding), appended_(o.vtk_appended), header_bytes_(o.vtk_header_bytes) {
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

void VtkXmlDataWriter::encode(std::span<const std::uint8_t> raw, std::vector<std::uint8_t>& out) const {
    if (encoding_ != Encoding::compressed) {
        put_header_word(raw.size(), out);
        out.insert(out.end(), raw.begin(), raw.end());
        return;
    }
    const std::size_t nb = (raw.size() + zlib_block - 1) / zlib_block;
    // The blocks are independent zlib streams: compressed in parallel, written in order.
    std::vector<std::vector<std::uint8_t>> blocks(nb);
    tbb::parallel_for(std::size_t(0), nb, [&](std::size_t b) {
        blocks[b] = zlib_compress(raw.subspan(b * zlib_block, std::min(zlib_block, raw.size() - b * zlib_block)));
    });
    put_header_word(nb, out);
    put_header_word(zlib_block, out);
    put_header_word(nb == 0 ? 0 : raw.size() - (nb - 1) * zlib_block, out);
    for (const auto& b : blocks) put_header_word(b.size(), out);
    for (const auto& b : blocks) out.insert(out.end(), b.begin(), b.end());
}

void VtkXmlDataWriter::inline_base64(std::span<const std::uint8_t> raw, std::string& out) const {
    std::vector<std::uint8_t> payload;
    encode(raw, payload);
    if (encoding_ != Encoding::compressed) {
        base64_encode(payload, out);
        return;
    }
    // VTK encodes a compressed array's header and its data as two base64 runs.
    std::size_t nb = 0;
    std::memcpy(&nb, payload.data(), header_bytes_ == 8 ? 8 : 4);
    const std::size_t header = (3 + nb) * static_cast<std::size_t>(header_bytes_);
    base64_encode(std::span(payload).first(header), out);
    base64_encode(std::span(payload).subspan(header), out);
}

void VtkXmlDataWriter::append_section(ByteBuffer& out) const {
    if (!appended_ || encoding_ == Encoding::ascii) return;
    out.text("  <AppendedData encoding=\"raw\">\n   _");
    out.raw(blob_.data(), blob_.size());
    out.text("\n  </AppendedData>\n");
}

}  // namespace polyvol::detail
