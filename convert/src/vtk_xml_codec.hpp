// SPDX-License-Identifier: MIT
#pragma once
/// Internal to convert/: the data encodings of VTK's XML files (base64, zlib blocks with a
/// UInt32 or UInt64 header) and a writer of <DataArray> elements shared by .vtu, .vts, .vtp.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "byte_buffer.hpp"
#include "polyvol/mesh/default_init.hpp"
#include "polyvol/convert/write_options.hpp"

namespace polyvol::detail {

template <class T> inline constexpr const char* vtk_xml_type = nullptr;
template <> inline constexpr const char* vtk_xml_type<std::uint8_t> = "UInt8";
template <> inline constexpr const char* vtk_xml_type<std::int32_t> = "Int32";
template <> inline constexpr const char* vtk_xml_type<std::int64_t> = "Int64";
template <> inline constexpr const char* vtk_xml_type<float> = "Float32";
template <> inline constexpr const char* vtk_xml_type<double> = "Float64";

/// Base64 of the concatenation of `parts` (one run, padded at its end only), into `out`.
void base64_encode(std::span<const std::span<const std::uint8_t>> parts, ByteBuffer& out);
/// Decodes base64 text, skipping whitespace, appending to `out`; false on a character outside
/// the alphabet or misplaced padding. `bad_at` receives the offset in `in` of the first bad
/// character. Separately padded runs joined (as VTK writes compressed arrays) are accepted.
bool base64_decode(std::string_view in, DefaultInitVector<std::uint8_t>& out, std::size_t& bad_at);

/// zlib stream (RFC 1950) of `in`, by libdeflate at `level` (0 stored, 1 fastest ... 12 smallest).
std::vector<std::uint8_t> zlib_compress(std::span<const std::uint8_t> in, int level);
/// Inflates exactly `out.size()` bytes; false on corrupt data or a size mismatch.
bool zlib_uncompress(std::span<const std::uint8_t> in, std::span<std::uint8_t> out);

/// Writes the <DataArray> elements of one VTK XML file. The XML text goes into a string the
/// caller builds; binary data is kept apart, encoded (header words, then the raw array or its
/// zlib blocks, never joined into one buffer), and streamed by finish(): inline base64 where
/// the element stands, appended raw after the XML. Uncompressed data is not copied: an array
/// handed to data_array() is read again by finish(), so it must live until then; one made
/// for the file alone is handed over with keep(). (Copying every array cost a million
/// tetrahedra 27 MB of peak memory, a third of a CGNS to VTU conversion's, BENCHMARKS.md.)
class VtkXmlDataWriter {
public:
    VtkXmlDataWriter(const WriteOptions& options);

    /// Attributes of <VTKFile> for this encoding: byte order, header type, compressor.
    std::string file_attributes() const;

    /// Keeps `values` (a vector made for this file) until finish(), and returns a view of
    /// them for data_array().
    template <class Vector>
    std::span<const typename Vector::value_type> keep(Vector&& values) {
        auto owned = std::make_shared<std::decay_t<Vector>>(std::forward<Vector>(values));
        kept_.push_back(owned);
        return std::span<const typename Vector::value_type>(owned->data(), owned->size());
    }

    /// Appends one <DataArray> element (a line of its own) to `xml`; `attributes` (each with
    /// a leading space) go before NumberOfComponents. `values` must live until finish(). Inline binary data is kept for finish(),
    /// which is why `xml` may be handed on (and left empty) here: only append to it.
    template <class T>
    void data_array(std::string& xml, std::string_view indent, std::string_view name, int n_components,
                    std::span<const T> values, std::string_view attributes = {}) {
        open_element(xml, indent, "DataArray", vtk_xml_type<T>, name, n_components, attributes);
        if (encoding_ == Encoding::ascii) {
            close_ascii(xml, indent, "DataArray", ascii_text(indent, values));
            return;
        }
        const auto* p = reinterpret_cast<const std::uint8_t*>(values.data());
        binary_data(xml, indent, "DataArray", std::span<const std::uint8_t>(p, values.size() * sizeof(T)));
    }

    /// Appends one <Array type="String"> element as VTK writes it: each string's bytes and a
    /// terminating 0 (as numbers in ascii). NumberOfTuples is strings.size() / n_components.
    void string_array(std::string& xml, std::string_view indent, std::string_view name, int n_components,
                      std::span<const std::string> strings);

    /// Streams the XML with its inline data, then `xml_tail` (the XML after the last inline
    /// array), the <AppendedData> section when arrays went there, and </VTKFile>.
    void finish(ByteBuffer& out, const std::string& xml_tail) const;

    static std::string escape(std::string_view s);

private:
    /// One array as stored: header words, then the raw bytes (the caller's) or the zlib
    /// blocks.
    struct Encoded {
        std::vector<std::uint8_t> header;
        std::span<const std::uint8_t> raw;
        std::vector<std::vector<std::uint8_t>> blocks;
        std::size_t size() const;
        std::vector<std::span<const std::uint8_t>> parts() const;
    };
    struct InlineArray {
        std::string xml_before;
        Encoded data;
    };

    Encoded encode(std::span<const std::uint8_t> raw) const;
    /// The values as ascii lines of 12 (out of line, instantiated for the types written).
    template <class T>
    static ByteBuffer ascii_text(std::string_view indent, std::span<const T> values);
    /// The element's start tag up to its format attribute.
    void open_element(std::string& xml, std::string_view indent, std::string_view tag, std::string_view type,
                      std::string_view name, int n_components, std::string_view attributes) const;
    /// format="ascii", the text in `values`, and the end tag.
    void close_ascii(std::string& xml, std::string_view indent, std::string_view tag, const ByteBuffer& values) const;
    /// The binary data of the element, appended or inline, and its end.
    void binary_data(std::string& xml, std::string_view indent, std::string_view tag, std::span<const std::uint8_t> raw);
    void put_header_word(std::uint64_t v, std::vector<std::uint8_t>& out) const;

    Encoding encoding_;
    bool appended_mode_;
    int header_bytes_;
    int level_;
    std::vector<Encoded> appended_;
    std::size_t appended_bytes_ = 0;
    std::vector<InlineArray> inline_;
    std::vector<std::shared_ptr<const void>> kept_;  // the arrays keep() took
};

}  // namespace polyvol::detail
