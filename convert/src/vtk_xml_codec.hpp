// SPDX-License-Identifier: MIT
#pragma once
/// Internal to convert/: the data encodings of VTK's XML files (base64, zlib blocks with a
/// UInt32 or UInt64 header) and a writer of <DataArray> elements shared by .vtu, .vts, .vtp.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "byte_buffer.hpp"
#include "polyvol/convert/write_options.hpp"

namespace polyvol::detail {

template <class T> inline constexpr const char* vtk_xml_type = nullptr;
template <> inline constexpr const char* vtk_xml_type<std::uint8_t> = "UInt8";
template <> inline constexpr const char* vtk_xml_type<std::int32_t> = "Int32";
template <> inline constexpr const char* vtk_xml_type<std::int64_t> = "Int64";
template <> inline constexpr const char* vtk_xml_type<float> = "Float32";
template <> inline constexpr const char* vtk_xml_type<double> = "Float64";

void base64_encode(std::span<const std::uint8_t> in, std::string& out);
/// Decodes base64 text, skipping whitespace; false on a character outside the alphabet or
/// misplaced padding. `bad_at` receives the offset in `in` of the first bad character.
bool base64_decode(std::string_view in, std::vector<std::uint8_t>& out, std::size_t& bad_at);

/// zlib-compressed block of `in`; level 6.
std::vector<std::uint8_t> zlib_compress(std::span<const std::uint8_t> in);
/// Inflates exactly `out.size()` bytes; false on corrupt data or a size mismatch.
bool zlib_uncompress(std::span<const std::uint8_t> in, std::span<std::uint8_t> out);

class VtkXmlDataWriter {
public:
    VtkXmlDataWriter(const WriteOptions& options);

    /// Attributes of <VTKFile> for this encoding: byte order, header type, compressor.
    std::string file_attributes() const;

    /// Appends one <DataArray> element (a line of its own) to `xml`.
    template <class T>
    void data_array(std::string& xml, std::string_view indent, std::string_view name, int n_components,
                    std::span<const T> values) {
        xml += indent;
        xml += "<DataArray type=\"";
        xml += vtk_xml_type<T>;
        xml += '"';
        if (!name.empty()) xml += " Name=\"" + escape(name) + '"';
        xml += " NumberOfComponents=\"" + std::to_string(n_components) + '"';
        if (encoding_ == Encoding::ascii) {
            xml += " format=\"ascii\">\n";
            ByteBuffer b;
            for (std::size_t i = 0; i < values.size(); ++i) {
                if (i % 12 == 0) b.text(i ? "\n" : ""), b.text(indent), b.text("  ");
                else b.byte(' ');
                b.number(values[i]);
            }
            xml.append(b.bytes().begin(), b.bytes().end());
            xml += "\n";
            xml += indent;
            xml += "</DataArray>\n";
            return;
        }
        const auto* p = reinterpret_cast<const std::uint8_t*>(values.data());
        const std::span<const std::uint8_t> raw(p, values.size() * sizeof(T));
        if (appended_) {
            xml += " format=\"appended\" offset=\"" + std::to_string(blob_.size()) + "\"/>\n";
            encode(raw, blob_);
            return;
        }
        xml += " format=\"binary\">\n";
        xml += indent;
        xml += "  ";
        inline_base64(raw, xml);
        xml += "\n";
        xml += indent;
        xml += "</DataArray>\n";
    }

    /// The <AppendedData> section when arrays went there; nothing otherwise.
    void append_section(ByteBuffer& out) const;

    static std::string escape(std::string_view s);

private:
    /// Header and (compressed) data of one array, as stored in the appended section.
    void encode(std::span<const std::uint8_t> raw, std::vector<std::uint8_t>& out) const;
    void inline_base64(std::span<const std::uint8_t> raw, std::string& out) const;
    void put_header_word(std::uint64_t v, std::vector<std::uint8_t>& out) const;

    Encoding encoding_;
    bool appended_;
    int header_bytes_;
    std::vector<std::uint8_t> blob_;
};

}  // namespace polyvol::detail
