// SPDX-License-Identifier: MIT
#include "polyvol/convert/vtk_legacy.hpp"
#include "polyvol/convert/notes.hpp"

#include <algorithm>
#include <array>

#include <cmath>
#include <limits>
#include <optional>

#include "byte_buffer.hpp"
#include "cell_codes.hpp"
#include "fields.hpp"
#include "set_aside.hpp"
#include "text_cursor.hpp"

namespace polyvol {

namespace {

using detail::FileField;
using detail::iequals;
using detail::TextCursor;

enum class VType { bit, u8, i8, u16, i16, u32, i32, u64, i64, f32, f64, string };

std::optional<VType> parse_type(std::string_view t) {
    struct Name { const char* name; VType type; };
    static constexpr Name names[] = {
        // vtkIdType: VTK's legacy writer writes ids as 32-bit ints (vtkDataWriter::WriteArray).
        {"bit", VType::bit},          {"unsigned_char", VType::u8},   {"char", VType::i8},
        {"signed_char", VType::i8},   {"unsigned_short", VType::u16}, {"short", VType::i16},
        {"unsigned_int", VType::u32}, {"int", VType::i32},            {"unsigned_long", VType::u64},
        {"long", VType::i64},         {"float", VType::f32},          {"double", VType::f64},
        {"vtktypeint64", VType::i64}, {"vtktypeuint64", VType::u64},  {"vtkidtype", VType::i32},
        {"vtktypeint32", VType::i32}, {"vtktypeuint32", VType::u32},  {"string", VType::string},
        {"utf8_string", VType::string}};
    for (const Name& n : names)
        if (iequals(t, n.name)) return n.type;
    return std::nullopt;
}

std::size_t type_size(VType t) {
    switch (t) {
        case VType::u8: case VType::i8: return 1;
        case VType::u16: case VType::i16: return 2;
        case VType::u32: case VType::i32: case VType::f32: return 4;
        case VType::u64: case VType::i64: case VType::f64: return 8;
        case VType::bit: case VType::string: return 0;
    }
    return 0;
}
bool is_integer(VType t) { return t != VType::f32 && t != VType::f64; }

// Legacy names encode spaces as %20 (VTK 4.2 and later).
std::string decode_name(std::string_view s) {
    const auto hex = [](char c) {
        return c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
    };
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '%' && i + 2 < s.size()) {
            const int hi = hex(s[i + 1]), lo = hex(s[i + 2]);
            if (hi >= 0 && lo >= 0) {
                out += static_cast<char>(hi * 16 + lo);
                i += 2;
                continue;
            }
        }
        out += s[i];
    }
    return out;
}
std::string encode_name(std::string_view s) {
    std::string out;
    static const char hex[] = "0123456789ABCDEF";
    for (unsigned char c : s) {
        if (c <= ' ' || c == '%' || c >= 127) {
            out += '%';
            out += hex[c >> 4];
            out += hex[c & 15];
        } else {
            out += static_cast<char>(c);
        }
    }
    return out.empty() ? std::string("unnamed") : out;
}

/// Where an array's values start, to name the place of a bad value afterwards.
struct ArrayPos {
    std::optional<TextCursor> start;
    std::size_t data_offset = 0;
    std::size_t elem = 0;
};

class LegacyReader {
public:
    LegacyReader(const MappedFile& bytes, std::string file)
        : map_(bytes), bytes_(bytes), file_(file), tc_(bytes_, file) {}

    MeshData read();
    /// A POLYDATA file's polygons and triangle strips as triangles; vertices and lines are
    /// read past.
    Surface read_surface();

private:
    /// Everything up to the end of the file, into the members below.
    void parse();
    void read_polydata_cells(std::string_view keyword);
    /// n values of type t at the cursor, as T in a V (a DefaultInitVector for the reader's
    /// own scratch arrays: nothing zeroed that is about to be read).
    template <class T, class V = std::vector<T>>
    V values(VType t, std::size_t n, const char* what, ArrayPos* pos = nullptr);
    /// The same into out (out.size() values).
    template <class T>
    void values_into(VType t, std::span<T> out, const char* what, ArrayPos* pos = nullptr);
    /// Fails before any allocation when n values cannot fit in the rest of the file.
    void check_announced(std::size_t n, const char* what) const {
        if (n > tc_.size() - std::min(tc_.size(), tc_.offset()))
            tc_.fail(std::string("file ends early: ") + std::to_string(n) + " " + what + " announced");
    }
    /// A binary legacy cell list whose every count is the same k, read at the cursor straight
    /// into uniform_ids_ (the ids, counts left out): false, nothing read, for any other.
    bool read_uniform_list(std::size_t size);
    /// The cells of such a list when they are all of one linear type with k corners and their
    /// ids in range, moved into `cells`; otherwise false, and cell_list_ holds the list as the
    /// file had it, for the cell-by-cell reading and its errors.
    bool uniform_cells(CellArrays& cells);
    [[noreturn]] void fail_value(const ArrayPos& pos, std::size_t i, const std::string& msg) const;
    VType type_token() {
        const std::string_view t = tc_.token("a data type");
        const auto vt = parse_type(t);
        if (!vt) tc_.fail_at_token("unknown data type '" + std::string(t) + "'");
        return *vt;
    }
    std::size_t count_token(const char* what) {
        const auto n = tc_.number<std::uint64_t>(what);
        if (n > bytes_.size()) tc_.fail_at_token(std::string(what) + " " + std::to_string(n) + " exceeds the file's size");
        return static_cast<std::size_t>(n);
    }
    /// Binary data starts after the newline that ends its header line.
    void header_done() {
        if (binary_) tc_.end_line();
    }
    bool next_is(std::string_view word) {
        if (binary_) {
            const std::size_t at = tc_.offset();
            tc_.more_on_line();
            const bool yes = tc_.at_word(word) || (tc_.peek(), tc_.at_word(word));
            if (!yes) tc_.seek(at);
            return yes;
        }
        return iequals(tc_.peek(), word);
    }
    void read_attribute(std::string_view keyword);
    /// n strings at the cursor: one a line in ASCII (names %-encoded), each after its length
    /// in BINARY (VTK's 1, 2, 4 or 8 byte big-endian count, its top two bits saying which).
    std::vector<std::string> strings(std::size_t n, const std::string& array);
    void read_field(bool in_data_section);
    void read_cells();
    void skip_metadata();

    const MappedFile& map_;
    std::span<const std::uint8_t> bytes_;
    std::string file_;
    TextCursor tc_;
    bool binary_ = false;
    int version_major_ = 0;

    std::vector<glm::dvec3> positions_;
    bool have_points_ = false;
    std::optional<std::array<Index, 3>> dims_;
    bool structured_ = false;
    bool polydata_ = false;
    std::optional<TextCursor> dataset_at_;  // at the POLYDATA token, to name it in errors
    std::size_t polydata_cells_ = 0;  // VERTICES, LINES, POLYGONS and TRIANGLE_STRIPS: what CELL_DATA counts
    std::vector<std::array<Index, 3>> triangles_;
    // Cells as in the file: either the legacy list (count, ids...) or offsets + connectivity.
    std::size_t n_cells_ = 0;
    bool have_cells_ = false;
    DefaultInitVector<std::int32_t> cell_list_, cell_types_;
    std::vector<Index> uniform_ids_;
    std::size_t uniform_k_ = 0;
    Index uniform_top_ = 0;  ///< the largest id in uniform_ids_
    std::vector<std::int64_t> cell_offsets_, cell_conn_;
    ArrayPos cell_list_pos_, cell_offsets_pos_, cell_conn_pos_, cell_types_pos_;
    // Data sections.
    enum class Section { none, points, cells } section_ = Section::none;
    std::size_t section_count_ = 0;
    std::vector<FileField> fields_;
    std::vector<std::pair<std::string, double>> attributes_;
    std::vector<DatasetArray> dataset_arrays_;
    std::vector<std::string> not_read_;  ///< arrays read past, named for the note
    /// Fills the mesh's whole-grid arrays and says what was read past (one line, counted).
    void finish_arrays(MeshData& m);
};

template <class T, class V>
V LegacyReader::values(VType t, std::size_t n, const char* what, ArrayPos* pos) {
    check_announced(n, what);
    V out;
    reserve_huge(out, n);
    out.resize(n);
    values_into(t, std::span<T>(out), what, pos);
    return out;
}

template <class T>
void LegacyReader::values_into(VType t, std::span<T> out, const char* what, ArrayPos* pos) {
    const std::size_t n = out.size();
    check_announced(n, what);
    if (binary_) {
        if (t == VType::bit || t == VType::string)
            tc_.fail(std::string("binary ") + (t == VType::bit ? "bit" : "string") + " arrays are not supported");
        ByteCursor bc(bytes_, file_, Endian::big);
        bc.seek(tc_.offset());
        if (pos) pos->data_offset = bc.offset(), pos->elem = type_size(t);
        switch (t) {
            case VType::u8: bc.read_array<std::uint8_t>(n, out.data(), what); break;
            case VType::i8: bc.read_array<std::int8_t>(n, out.data(), what); break;
            case VType::u16: bc.read_array<std::uint16_t>(n, out.data(), what); break;
            case VType::i16: bc.read_array<std::int16_t>(n, out.data(), what); break;
            case VType::u32: bc.read_array<std::uint32_t>(n, out.data(), what); break;
            case VType::i32: bc.read_array<std::int32_t>(n, out.data(), what); break;
            case VType::u64: bc.read_array<std::uint64_t>(n, out.data(), what); break;
            case VType::i64: bc.read_array<std::int64_t>(n, out.data(), what); break;
            case VType::f32: bc.read_array<float>(n, out.data(), what); break;
            case VType::f64: bc.read_array<double>(n, out.data(), what); break;
            default: break;
        }
        tc_.seek(bc.offset());
        map_.drop_before(bc.offset());  // parsed: the array's copy is all that is needed now
        return;
    }
    if (t == VType::string) tc_.fail("string arrays are not supported");
    if (pos) pos->start = tc_;
    const bool want_int = std::is_integral_v<T>;
    for (std::size_t i = 0; i < n; ++i) {
        if (want_int && !is_integer(t)) {
            out[i] = static_cast<T>(tc_.number<double>(what));
        } else {
            out[i] = tc_.number<T>(what);
        }
    }
}

void LegacyReader::fail_value(const ArrayPos& pos, std::size_t i, const std::string& msg) const {
    if (binary_) throw Error::at_byte(msg, file_, pos.data_offset + i * pos.elem);
    TextCursor c = *pos.start;
    for (std::size_t k = 0; k <= i; ++k) c.token();
    c.fail_at_token(msg);
}

void LegacyReader::skip_metadata() {
    // METADATA blocks (VTK 8+) end at the first empty line.
    tc_.token();
    tc_.rest_of_line();
    while (tc_.offset() < tc_.size()) {
        const std::string_view l = tc_.rest_of_line();
        if (l.find_first_not_of(" \t") == std::string_view::npos) break;
    }
}

bool LegacyReader::read_uniform_list(std::size_t size) {
    const std::size_t at = tc_.offset();
    if (n_cells_ == 0 || at > bytes_.size() || size > (bytes_.size() - at) / 4) return false;
    const auto word = [&](std::size_t i) {
        std::int32_t v;
        std::memcpy(&v, bytes_.data() + at + 4 * i, 4);
        return native_endian == Endian::big ? v : byteswap_value(v);
    };
    const std::int32_t k = word(0);
    if (k < 1 || k > 64 || size != n_cells_ * (std::size_t(k) + 1)) return false;
    const auto stride = static_cast<std::size_t>(k) + 1;
    for (std::size_t c = 0; c < n_cells_; ++c)
        if (word(c * stride) != k) return false;
    const auto nk = static_cast<std::size_t>(k);
    reserve_huge(uniform_ids_, n_cells_ * nk);
    // A chunk of cells at a time through a small buffer, appended: the array is written
    // once (resize would zero it first). A negative id becomes too large for the range
    // check as an Index.
    Index top = 0;
    constexpr std::size_t chunk = 4096;
    std::array<Index, chunk> ids;
    for (std::size_t c0 = 0; c0 < n_cells_; c0 += chunk / nk) {
        const std::size_t m = std::min(chunk / nk, n_cells_ - c0);
        for (std::size_t c = 0; c < m; ++c)
            for (std::size_t j = 0; j < nk; ++j)
                top = std::max(top, ids[c * nk + j] = static_cast<Index>(word((c0 + c) * stride + 1 + j)));
        uniform_ids_.insert(uniform_ids_.end(), ids.begin(), ids.begin() + static_cast<std::ptrdiff_t>(m * nk));
    }
    uniform_k_ = static_cast<std::size_t>(k);
    uniform_top_ = top;
    cell_list_pos_.data_offset = at, cell_list_pos_.elem = 4;
    tc_.seek(at + 4 * size);
    map_.drop_before(tc_.offset());
    return true;
}

bool LegacyReader::uniform_cells(CellArrays& cells) {
    if (uniform_ids_.empty()) return false;
    const std::size_t k = uniform_k_;
    const auto ft = detail::from_vtk_code(cell_types_[0]);
    bool ok = ft && !ft->quadratic && ft->type != CellType::polyhedron && std::size_t(ft->n_nodes) == k &&
              uniform_top_ < positions_.size();
    for (std::size_t c = 0; ok && c < n_cells_; ++c) ok = cell_types_[c] == cell_types_[0];
    if (ok) {
        cells.type.assign(n_cells_, ft->type);
        cells.vertices = RaggedArray::uniform(k, std::move(uniform_ids_));
        return true;
    }
    cell_list_.resize(n_cells_ * (k + 1));
    for (std::size_t c = 0; c < n_cells_; ++c) {
        cell_list_[c * (k + 1)] = static_cast<std::int32_t>(k);
        for (std::size_t j = 0; j < k; ++j) cell_list_[c * (k + 1) + 1 + j] = static_cast<std::int32_t>(uniform_ids_[c * k + j]);
    }
    uniform_ids_ = {};
    return false;
}

void LegacyReader::read_cells() {
    n_cells_ = count_token("cell count");
    const std::size_t size = count_token("cell list size");
    header_done();
    if (next_is("OFFSETS")) {  // version 5.1: offsets (n + 1) and connectivity
        tc_.token();
        const VType ot = type_token();
        header_done();
        if (n_cells_ == 0) tc_.fail("CELLS with OFFSETS needs at least one offset");
        cell_offsets_ = values<std::int64_t>(ot, n_cells_, "cell offsets", &cell_offsets_pos_);
        if (!next_is("CONNECTIVITY")) tc_.fail("expected CONNECTIVITY after OFFSETS");
        tc_.token();
        const VType ct = type_token();
        header_done();
        cell_conn_ = values<std::int64_t>(ct, size, "cell connectivity", &cell_conn_pos_);
        --n_cells_;
        if (cell_offsets_[0] != 0) fail_value(cell_offsets_pos_, 0, "cell offsets must start at 0");
        for (std::size_t c = 0; c < n_cells_; ++c)
            if (cell_offsets_[c + 1] < cell_offsets_[c] || cell_offsets_[c + 1] > std::int64_t(size))
                fail_value(cell_offsets_pos_, c + 1,
                           "cell offset " + std::to_string(c + 1) + " (" + std::to_string(cell_offsets_[c + 1]) +
                               ") is out of order or past the connectivity's end");
        if (cell_offsets_[n_cells_] != std::int64_t(size))
            fail_value(cell_offsets_pos_, n_cells_,
                       "the last cell offset (" + std::to_string(cell_offsets_[n_cells_]) +
                           ") is not the connectivity's size " + std::to_string(size));
    } else if (!binary_ || polydata_ || !read_uniform_list(size)) {
        cell_list_ = values<std::int32_t, DefaultInitVector<std::int32_t>>(VType::i32, size, "cell list", &cell_list_pos_);
    }
    have_cells_ = true;
}

void LegacyReader::read_attribute(std::string_view keyword) {
    if (section_ == Section::none) tc_.fail_at_token(std::string(keyword) + " outside POINT_DATA and CELL_DATA");
    FileField f;
    f.on_cells = section_ == Section::cells;
    f.name = decode_name(tc_.token("a name"));
    VType t = VType::f32;
    std::size_t nc = 1;
    if (iequals(keyword, "SCALARS")) {
        t = type_token();
        if (tc_.more_on_line()) nc = tc_.number<std::size_t>("a component count");
        if (nc < 1 || nc > 4) tc_.fail_at_token("SCALARS take 1 to 4 components, not " + std::to_string(nc));
        header_done();
        if (next_is("LOOKUP_TABLE")) {
            tc_.token();
            tc_.token("a lookup table name");
            header_done();
        }
    } else if (iequals(keyword, "VECTORS") || iequals(keyword, "NORMALS")) {
        t = type_token();
        nc = 3;
        header_done();
    } else if (iequals(keyword, "TENSORS") || iequals(keyword, "TENSORS6")) {
        t = type_token();
        nc = iequals(keyword, "TENSORS") ? 9 : 6;
        header_done();
    } else if (iequals(keyword, "GLOBAL_IDS") || iequals(keyword, "PEDIGREE_IDS")) {
        t = type_token();  // one id a point or cell; pedigree ids may be strings
        header_done();
        if (t == VType::string) {
            strings(section_count_, f.name);
            not_read_.push_back(f.name + " (" + std::string(keyword) + " of strings)");
            return;
        }
    } else if (iequals(keyword, "TEXTURE_COORDINATES")) {
        nc = tc_.number<std::size_t>("a dimension");
        if (nc < 1 || nc > 3) tc_.fail_at_token("texture coordinates have 1 to 3 dimensions");
        t = type_token();
        header_done();
    } else {  // COLOR_SCALARS name n: unsigned char in binary files, floats in ASCII ones
        nc = tc_.number<std::size_t>("a component count");
        if (nc < 1 || nc > 4) tc_.fail_at_token("COLOR_SCALARS take 1 to 4 components");
        t = binary_ ? VType::u8 : VType::f32;
        header_done();
    }
    f.n_components = static_cast<int>(nc);
    f.integer = is_integer(t) && !iequals(keyword, "COLOR_SCALARS");
    if (section_count_ > std::numeric_limits<std::size_t>::max() / nc) tc_.fail("array too large");
    f.values = values<double>(t, section_count_ * nc, f.name.c_str());
    if (iequals(keyword, "COLOR_SCALARS") && binary_)
        for (double& v : f.values) v /= 255.0;
    fields_.push_back(std::move(f));
}

std::vector<std::string> LegacyReader::strings(std::size_t n, const std::string& array) {
    check_announced(n, "strings");
    std::vector<std::string> out;
    out.reserve(n);
    if (!binary_) {
        tc_.end_line();
        for (std::size_t i = 0; i < n; ++i) {
            if (tc_.offset() >= tc_.size()) tc_.fail("file ends inside string array '" + array + "'");
            out.push_back(decode_name(tc_.rest_of_line()));
        }
        return out;
    }
    ByteCursor bc(bytes_, file_, Endian::big);
    bc.seek(tc_.offset());
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t at = bc.offset();
        if (bc.remaining() < 1) throw Error::at_byte("file ends inside string array '" + array + "'", file_, at);
        const std::uint8_t first = bytes_[at];
        std::uint64_t length = 0;
        switch (first >> 6) {
            case 3: length = bc.read<std::uint8_t>("a string length") & 0x3fu; break;
            case 2: length = bc.read<std::uint16_t>("a string length") & 0x3fffu; break;
            case 1: length = bc.read<std::uint32_t>("a string length") & 0x3fffffffu; break;
            default: length = bc.read<std::uint64_t>("a string length"); break;
        }
        if (length > bc.remaining())
            throw Error::at_byte("string " + std::to_string(i) + " of array '" + array + "' runs past the end of the file",
                                 file_, at);
        out.emplace_back(reinterpret_cast<const char*>(bytes_.data()) + bc.offset(), static_cast<std::size_t>(length));
        bc.seek(bc.offset() + static_cast<std::size_t>(length));
    }
    tc_.seek(bc.offset());
    return out;
}

void LegacyReader::read_field(bool in_data_section) {
    tc_.token("a field name");
    const std::size_t n_arrays = tc_.number<std::size_t>("an array count");
    header_done();
    for (std::size_t a = 0; a < n_arrays; ++a) {
        if (next_is("METADATA")) skip_metadata();
        std::string name = decode_name(tc_.token("an array name"));
        if (iequals(name, "NULL_ARRAY")) continue;
        const std::size_t nc = tc_.number<std::size_t>("a component count");
        const std::size_t nt = tc_.number<std::size_t>("a tuple count");
        const VType t = type_token();
        header_done();
        if (nc == 0 || nt > bytes_.size() || nc > bytes_.size() / std::max<std::size_t>(nt, 1))
            tc_.fail_at_token("array '" + name + "' has an impossible size");
        const bool per_entity = in_data_section && nt == section_count_;
        if (t == VType::string) {
            std::vector<std::string> values = strings(nt * nc, name);
            if (per_entity) {  // no property holds a string per point or cell
                not_read_.push_back(name + " (strings)");
                continue;
            }
            DatasetArray d;
            d.name = std::move(name);
            d.n_components = static_cast<int>(nc);
            d.is_string = true;
            d.strings = std::move(values);
            dataset_arrays_.push_back(std::move(d));
            continue;
        }
        if (t == VType::bit) {  // read past: 0/1 tokens, or in BINARY bytes of 8 bits
            if (binary_) {
                const std::size_t n_bytes = (nt * nc + 7) / 8;
                check_announced(n_bytes, "bits");
                tc_.seek(tc_.offset() + n_bytes);
            } else {
                values<double>(VType::u8, nt * nc, name.c_str());
            }
            not_read_.push_back(name + " (bits)");
            continue;
        }
        FileField f;
        f.name = std::move(name);
        f.n_components = static_cast<int>(nc);
        f.integer = is_integer(t);
        f.values = values<double>(t, nt * nc, f.name.c_str());
        if (per_entity) {
            f.on_cells = section_ == Section::cells;
            fields_.push_back(std::move(f));
        } else if (f.values.size() == 1) {
            attributes_.emplace_back(f.name, f.values[0]);  // one value, e.g. TIME or CYCLE
        } else {
            // About the whole data set (VTK keeps a FIELD of another length in a data
            // section as field data too).
            DatasetArray d;
            d.name = std::move(f.name);
            d.n_components = f.n_components;
            d.integer = f.integer;
            d.values = std::move(f.values);
            dataset_arrays_.push_back(std::move(d));
        }
    }
}

void LegacyReader::finish_arrays(MeshData& m) {
    for (const auto& [n, v] : attributes_) m.attributes[n] = v;
    m.dataset_arrays = std::move(dataset_arrays_);
    if (not_read_.empty()) return;
    std::string list;
    for (const std::string& n : not_read_) list += (list.empty() ? "" : ", ") + n;
    note(file_, "arrays not read (no field holds strings or bits per point or cell): " + list);
    m.read_counts["arrays_not_read"] = not_read_.size();
}

void LegacyReader::read_polydata_cells(std::string_view keyword) {
    read_cells();
    polydata_cells_ += n_cells_;
    const bool strips = iequals(keyword, "TRIANGLE_STRIPS");
    const bool keep = strips || iequals(keyword, "POLYGONS");
    const bool legacy_list = cell_offsets_.empty();
    const ArrayPos& ids_pos = legacy_list ? cell_list_pos_ : cell_conn_pos_;
    const std::string what = std::string(keyword) + " cell ";
    std::vector<Index> row;
    std::size_t pos = 0;
    for (std::size_t c = 0; keep && c < n_cells_; ++c) {
        std::size_t begin = 0, count = 0;
        if (legacy_list) {
            if (pos >= cell_list_.size() || cell_list_[pos] < 0 || std::size_t(cell_list_[pos]) > cell_list_.size() - pos - 1)
                fail_value(ids_pos, std::min(pos, cell_list_.size() - 1), what + std::to_string(c) + " runs past the end of its list");
            count = static_cast<std::size_t>(cell_list_[pos]);
            begin = pos + 1;
            pos = begin + count;
        } else {
            begin = static_cast<std::size_t>(cell_offsets_[c]);
            count = static_cast<std::size_t>(cell_offsets_[c + 1] - cell_offsets_[c]);
        }
        row.resize(count);
        for (std::size_t k = 0; k < count; ++k) {
            const std::int64_t v = legacy_list ? cell_list_[begin + k] : cell_conn_[begin + k];
            if (v < 0 || std::uint64_t(v) >= positions_.size())
                fail_value(ids_pos, begin + k, what + std::to_string(c) + " uses point " + std::to_string(v) + " of only " +
                                                   std::to_string(positions_.size()));
            row[k] = static_cast<Index>(v);
        }
        if (count < 3) fail_value(ids_pos, begin, what + std::to_string(c) + " has " + std::to_string(count) + " points, fewer than 3");
        if (strips) {  // every other triangle of a strip turns the other way
            for (std::size_t k = 2; k < count; ++k)
                triangles_.push_back(k % 2 ? std::array{row[k - 1], row[k - 2], row[k]} : std::array{row[k - 2], row[k - 1], row[k]});
        } else {
            detail::triangulate_from_smallest(row, [&](Index a, Index b, Index d) { triangles_.push_back({a, b, d}); });
        }
    }
    cell_list_ = {}, cell_offsets_ = {}, cell_conn_ = {};
    have_cells_ = false;
}

void LegacyReader::parse() {
    // Header: "# vtk DataFile Version x.y", a title line, ASCII | BINARY.
    const std::string_view first = tc_.rest_of_line();
    constexpr std::string_view magic = "# vtk DataFile Version";
    if (first.substr(0, magic.size()) != magic)
        throw Error::at_line("not a VTK legacy file (the first line is not '# vtk DataFile Version x.y')", file_, 1);
    {
        std::string_view v = first.substr(magic.size());
        while (!v.empty() && v.front() == ' ') v.remove_prefix(1);
        version_major_ = v.empty() ? 0 : v.front() - '0';
    }
    tc_.rest_of_line();  // title
    const std::string_view enc = tc_.token("ASCII or BINARY");
    if (iequals(enc, "BINARY")) binary_ = true;
    else if (!iequals(enc, "ASCII")) tc_.fail_at_token("expected ASCII or BINARY, found '" + std::string(enc) + "'");
    if (binary_) tc_.report_bytes(true);
    if (!iequals(tc_.token("DATASET"), "DATASET")) tc_.fail_at_token("expected DATASET");
    const std::string_view kind = tc_.token("a data set type");
    if (iequals(kind, "STRUCTURED_GRID")) structured_ = true;
    else if (iequals(kind, "POLYDATA")) polydata_ = true, dataset_at_ = tc_;
    else if (!iequals(kind, "UNSTRUCTURED_GRID"))
        tc_.fail_at_token("data set type '" + std::string(kind) + "' is not supported (UNSTRUCTURED_GRID, STRUCTURED_GRID, POLYDATA)");

    while (!tc_.at_end()) {
        const std::string_view kw = tc_.token();
        if (iequals(kw, "POINTS")) {
            const std::size_t n = count_token("point count");
            const VType t = type_token();
            header_done();
            ArrayPos pos;
            check_announced(3 * n, "point coordinates");
            reserve_huge(positions_, n);
            positions_.resize(n);
            const std::span<double> xyz(n ? &positions_[0].x : nullptr, 3 * n);
            values_into(t, xyz, "point coordinates", &pos);
            for (std::size_t i = 0; i < xyz.size(); ++i)
                if (!std::isfinite(xyz[i])) fail_value(pos, i, "point " + std::to_string(i / 3) + " has a non-finite coordinate");
            have_points_ = true;
        } else if (iequals(kw, "DIMENSIONS")) {
            std::array<Index, 3> d{};
            for (auto& x : d) x = tc_.number<Index>("a dimension");
            dims_ = d;
        } else if (polydata_ && (iequals(kw, "POLYGONS") || iequals(kw, "TRIANGLE_STRIPS") || iequals(kw, "VERTICES") ||
                                 iequals(kw, "LINES"))) {
            read_polydata_cells(kw);
        } else if (!polydata_ && iequals(kw, "CELLS")) {
            read_cells();
        } else if (iequals(kw, "CELL_TYPES")) {
            const std::size_t n = count_token("cell count");
            header_done();
            cell_types_ = values<std::int32_t, DefaultInitVector<std::int32_t>>(VType::i32, n, "cell types", &cell_types_pos_);
        } else if (iequals(kw, "POINT_DATA") || iequals(kw, "CELL_DATA")) {
            const bool cells = iequals(kw, "CELL_DATA");
            section_count_ = tc_.number<std::size_t>("a count");
            std::size_t expect = 0;
            if (cells) {
                if (polydata_) {
                    expect = polydata_cells_;
                } else if (structured_) {
                    if (!dims_) tc_.fail_at_token("CELL_DATA before DIMENSIONS");
                    expect = std::size_t((*dims_)[0] - ((*dims_)[0] > 0)) * ((*dims_)[1] - ((*dims_)[1] > 0)) *
                             ((*dims_)[2] - ((*dims_)[2] > 0));
                } else {
                    if (cell_types_.empty() && !have_cells_) tc_.fail_at_token("CELL_DATA before CELLS and CELL_TYPES");
                    expect = cell_types_.size();
                }
            } else {
                if (!have_points_) tc_.fail_at_token("POINT_DATA before POINTS");
                expect = positions_.size();
            }
            if (section_count_ != expect)
                tc_.fail_at_token(std::string(kw) + " " + std::to_string(section_count_) + " does not match the " +
                                  std::to_string(expect) + (cells ? " cells" : " points"));
            section_ = cells ? Section::cells : Section::points;
        } else if (iequals(kw, "SCALARS") || iequals(kw, "VECTORS") || iequals(kw, "NORMALS") ||
                   iequals(kw, "TENSORS") || iequals(kw, "TENSORS6") || iequals(kw, "TEXTURE_COORDINATES") ||
                   iequals(kw, "COLOR_SCALARS") || iequals(kw, "GLOBAL_IDS") || iequals(kw, "PEDIGREE_IDS")) {
            read_attribute(kw);
        } else if (iequals(kw, "LOOKUP_TABLE")) {  // a colour table: read past it
            tc_.token("a table name");
            const std::size_t n = count_token("a table size");
            header_done();
            values<double>(binary_ ? VType::u8 : VType::f32, 4 * n, "lookup table");
        } else if (iequals(kw, "FIELD")) {
            read_field(section_ != Section::none);
        } else if (iequals(kw, "METADATA")) {
            tc_.seek(tc_.offset() - kw.size());
            skip_metadata();
        } else {
            tc_.fail_at_token("unexpected keyword '" + std::string(kw.substr(0, 40)) + "'");
        }
    }
    if (!have_points_) tc_.fail("no POINTS in the file");
}

Surface LegacyReader::read_surface() {
    parse();
    if (!polydata_) tc_.fail("not a POLYDATA file");
    if (triangles_.empty()) tc_.fail("the POLYDATA file has no POLYGONS or TRIANGLE_STRIPS");
    Surface s;
    s.name = detail::file_stem(file_);
    s.positions = std::move(positions_);
    s.triangles = std::move(triangles_);
    return s;
}

MeshData LegacyReader::read() {
    parse();
    if (polydata_)
        dataset_at_->fail_at_token("a POLYDATA file is a surface (an opaque surface of a scene), not a volume mesh");
    const std::string name = detail::file_stem(file_);
    if (structured_) {
        if (!dims_) tc_.fail("STRUCTURED_GRID without DIMENSIONS");
        const auto [ni, nj, nk] = *dims_;
        if (std::uint64_t(ni) * nj * nk != positions_.size())
            tc_.fail("DIMENSIONS " + std::to_string(ni) + " " + std::to_string(nj) + " " + std::to_string(nk) +
                     " do not match the " + std::to_string(positions_.size()) + " points");
        std::vector<std::int32_t> iblank;
        for (auto it = fields_.begin(); it != fields_.end(); ++it)
            if (!it->on_cells && it->name == "iblank" && it->integer && it->n_components == 1) {
                iblank.assign(it->values.begin(), it->values.end());
                fields_.erase(it);
                break;
            }
        const std::size_t hidden_points = detail::blank_hidden_points(fields_, positions_.size(), iblank);
        MeshData m;
        try {
            m = make_curvilinear_mesh(name, *dims_, std::move(positions_), iblank);
        } catch (const Error& e) {
            throw Error(e.message(), file_);
        }
        detail::keep_cell_values(fields_, detail::unblanked_cells(*dims_, iblank));
        const std::size_t hidden_cells = detail::drop_hidden_cells(m.cells, fields_);
        if (hidden_cells) {  // no longer a whole block
            m.kind = GridKind::unstructured, m.dims = {0, 0, 0};
            m.cell_properties.set_n_entities(m.cells.size());
        }
        detail::attach_fields(m.vertex_properties, m.cell_properties, fields_, file_);
        detail::note_hidden(m.read_counts, file_, hidden_points, true, hidden_cells, hidden_cells != 0);
        finish_arrays(m);
        return m;
    }

    if (!have_cells_) tc_.fail("no CELLS in the file");
    if (cell_types_.size() != n_cells_)
        tc_.fail("CELL_TYPES has " + std::to_string(cell_types_.size()) + " entries for " + std::to_string(n_cells_) +
                 " cells");
    CellArrays cells;
    const bool uniform = uniform_cells(cells);
    if (!uniform) {
        reserve_huge(cells.type, n_cells_);
        reserve_huge(cells.vertices.values(), cell_offsets_.empty() ? cell_list_.size() : cell_conn_.size());
    }
    const std::size_t n_points = positions_.size();
    std::size_t quadratic = 0;
    std::size_t pos = 0;  // running position in the legacy cell list
    const bool legacy_list = cell_offsets_.empty();
    const ArrayPos& ids_pos = legacy_list ? cell_list_pos_ : cell_conn_pos_;
    std::vector<Index> row;
    std::vector<std::vector<Index>> poly_faces;
    SetAsideCells aside;
    detail::KeptCells kept;
    // Legacy lists are int32 in the file and kept so (half the memory); 5.1 connectivity
    // may be int64.
    auto build = [&](const auto& ids) {
        for (std::size_t c = 0; c < n_cells_; ++c) {
            std::size_t begin = 0, count = 0;
            if (legacy_list) {
                if (pos >= ids.size()) fail_value(ids_pos, ids.size() - 1, "the cell list ends before cell " + std::to_string(c));
                if (ids[pos] < 0 || std::size_t(ids[pos]) > ids.size() - pos - 1)
                    fail_value(ids_pos, pos, "cell " + std::to_string(c) + " claims " + std::to_string(ids[pos]) +
                                                 " entries, past the end of the cell list");
                count = static_cast<std::size_t>(ids[pos]);
                begin = pos + 1;
                pos = begin + count;
            } else {
                begin = static_cast<std::size_t>(cell_offsets_[c]);
                count = static_cast<std::size_t>(cell_offsets_[c + 1] - cell_offsets_[c]);
            }
            const auto ft = detail::from_vtk_code(cell_types_[c]);
            auto check_id = [&](std::size_t at) {
                if (ids[at] < 0 || std::uint64_t(ids[at]) >= n_points)
                    fail_value(ids_pos, at, "cell " + std::to_string(c) + " uses point " + std::to_string(ids[at]) +
                                                " of only " + std::to_string(n_points));
                return static_cast<Index>(ids[at]);
            };
            if (!ft) {
                const auto lt = detail::lower_from_vtk_code(cell_types_[c]);
                if (!lt)
                    fail_value(cell_types_pos_, c, "cell " + std::to_string(c) + " has VTK cell type " +
                                                       std::to_string(cell_types_[c]) +
                                                       ", which is no cell polyvol reads (volume 10, 12, 13, 14, 42; "
                                                       "quadratic 24-27, 29, 32; below volume 1-9, 21-23, 28, 34, 35)");
                if (const std::string e = detail::lower_count_error(*lt, count); !e.empty())
                    fail_value(cell_types_pos_, c, "cell " + std::to_string(c) + " of VTK type " +
                                                       std::to_string(cell_types_[c]) + " " + e);
                row.resize(count);
                for (std::size_t k = 0; k < count; ++k) row[k] = check_id(begin + k);
                detail::set_aside(aside, *lt, row);
                kept.aside(c);
                continue;
            }
            kept.volume(c);
            if (ft->type == CellType::polyhedron) {
                // The cell's entries are VTK's face stream: n_faces, then per face its point
                // count and ids. Version 4.2 puts it in the CELLS list after the entry count;
                // version 5.1 (VTK 9's vtkUnstructuredGridWriter::WriteCellsAndFaces) puts
                // the same stream in the cell's OFFSETS range of CONNECTIVITY: there are no
                // separate face sections in legacy files (faces/faceoffsets are .vtu arrays).
                const std::string poly = "polyhedron " + std::to_string(c);
                std::size_t q = begin, end = begin + count;
                if (count == 0) {
                    if (legacy_list) fail_value(ids_pos, begin - 1, poly + " has no faces");
                    fail_value(cell_offsets_pos_, c + 1, poly + " has no faces: its offsets " +
                                                             std::to_string(cell_offsets_[c]) + " and " +
                                                             std::to_string(cell_offsets_[c + 1]) + " are equal");
                }
                const std::int64_t nf = ids[q++];
                if (nf < 4 || std::uint64_t(nf) > (count - 1) / 4)
                    fail_value(ids_pos, begin, poly + " claims " + std::to_string(nf) + " faces, which " +
                                                   (nf < 4 ? "is fewer than 4" : "its " + std::to_string(count) +
                                                                                     " entries cannot hold"));
                poly_faces.clear();
                for (std::int64_t f = 0; f < nf; ++f) {
                    if (q >= end)
                        fail_value(ids_pos, end - 1, poly + " ends before its face " + std::to_string(f) + " of " +
                                                         std::to_string(nf));
                    if (ids[q] < 3 || std::size_t(ids[q]) > end - q - 1)
                        fail_value(ids_pos, q, poly + " face " + std::to_string(f) + " claims " +
                                                   std::to_string(ids[q]) + " points, " +
                                                   (ids[q] < 3 ? "fewer than 3" : "past the end of its cell"));
                    const std::size_t nv = static_cast<std::size_t>(ids[q++]);
                    std::vector<Index> face(nv);
                    for (std::size_t k = 0; k < nv; ++k) face[k] = check_id(q + k);
                    q += nv;
                    poly_faces.push_back(std::move(face));
                }
                if (q != end)
                    fail_value(ids_pos, q, poly + "'s " + std::to_string(nf) + " faces use " + std::to_string(q - begin) +
                                               " of its " + std::to_string(count) + " entries");
                cells.add_polyhedron(poly_faces);
                continue;
            }
            if (count != std::size_t(ft->n_nodes)) {
                if (ft->quadratic || !detail::linear_lists_higher_order(ft->type, count))
                    fail_value(cell_types_pos_, c, "cell " + std::to_string(c) + " of VTK type " +
                                                       std::to_string(cell_types_[c]) + " has " + std::to_string(count) +
                                                       " points, not " + std::to_string(ft->n_nodes));
                ++aside.by_corners[{ft->type, static_cast<int>(count)}];
            }
            quadratic += ft->quadratic;
            const int nv = descriptor(ft->type).n_vertices;
            row.resize(static_cast<std::size_t>(nv));
            for (int k = 0; k < nv; ++k) row[k] = check_id(begin + static_cast<std::size_t>(k));
            cells.add(ft->type, row);
        }
    };
    if (!uniform) {
        if (legacy_list) build(cell_list_);
        else build(cell_conn_);
    }
    detail::note_quadratic_cells(file_, quadratic);
    cell_list_ = {}, cell_conn_ = {}, cell_offsets_ = {};  // before the fields take their memory
    kept.keep_volume_cell_values(fields_, aside);
    const std::size_t hidden_cells = detail::drop_hidden_cells(cells, fields_);
    MeshData m = detail::make_mesh_data(name, std::move(positions_), std::move(cells));
    m.set_aside = std::move(aside);
    detail::note_hidden(m.read_counts, file_, detail::count_hidden_points(fields_), false, hidden_cells, false);
    detail::attach_fields(m.vertex_properties, m.cell_properties, fields_, file_);
    finish_arrays(m);
    return m;
}

// ---- writing

/// Strings as the legacy reader takes them: one a line (%-encoded) or, in binary, each after
/// VTK's length prefix (the top two bits of its first byte give its size: 1, 2, 4 or 8 bytes).
void put_strings(detail::ByteBuffer& b, bool binary, std::span<const std::string> strings) {
    for (const std::string& s : strings) {
        if (!binary) {
            std::string line;
            for (unsigned char c : s) {  // VTK's own escapes: spaces and what is not printable
                if (c <= ' ' || c == '%' || c >= 127) {
                    static const char hex[] = "0123456789ABCDEF";
                    line += '%', line += hex[c >> 4], line += hex[c & 15];
                } else {
                    line += static_cast<char>(c);
                }
            }
            b.text(line + "\n");
            continue;
        }
        const std::uint64_t n = s.size();
        if (n < (1u << 6)) b.value<std::uint8_t>(static_cast<std::uint8_t>(0xC0u | n), Endian::big);
        else if (n < (1u << 14)) b.value<std::uint16_t>(static_cast<std::uint16_t>(0x8000u | n), Endian::big);
        else if (n < (1u << 30)) b.value<std::uint32_t>(static_cast<std::uint32_t>(0x40000000u | n), Endian::big);
        else b.value<std::uint64_t>(n, Endian::big);
        b.raw(s.data(), s.size());
    }
    if (binary) b.byte('\n');
}

void put_values(detail::ByteBuffer& b, bool binary, std::size_t n, int nc, const detail::OutField& f) {
    if (binary) {
        if (f.integers) b.values<std::int32_t>(std::span(f.integers, n), Endian::big);
        else if (f.scalars) b.values<double>(std::span(f.scalars, n), Endian::big);
        else if (f.tuples && f.integer_tuples) {
            const std::vector<std::int32_t> v(f.tuples, f.tuples + n * f.tuple_stride);
            b.values<std::int32_t>(std::span<const std::int32_t>(v), Endian::big);
        } else if (f.tuples) b.values<double>(std::span(f.tuples, n * f.tuple_stride), Endian::big);
        else b.values<double>(std::span(n ? &f.vectors[0].x : nullptr, 3 * n), Endian::big);
        b.byte('\n');
        return;
    }
    for (std::size_t i = 0; i < n; ++i)
        for (int k = 0; k < nc; ++k) {
            if (f.integers) b.number(f.integers[i]);
            else if (f.integer_tuples) b.number(static_cast<std::int32_t>(f.component(i, k)));
            else b.number(f.component(i, k));
            b.byte(k + 1 == nc ? '\n' : ' ');
        }
}

}  // namespace

MeshData read_vtk_legacy_data(const std::string& path) {
    const MappedFile bytes(path);
    return LegacyReader(bytes, path).read();
}

Grid read_vtk_legacy(const std::string& path) { return to_grid(read_vtk_legacy_data(path), path); }

Surface read_vtk_polydata(const std::string& path) {
    const MappedFile bytes(path);
    return LegacyReader(bytes, path).read_surface();
}

bool is_vtk_polydata(const std::string& path) {
    const MappedFile bytes(path);
    // The DATASET line is the fourth: after the version, the title and ASCII | BINARY.
    std::string_view head(reinterpret_cast<const char*>(bytes.data()), std::min<std::size_t>(bytes.size(), 1024));
    for (int line = 0; line < 3 && !head.empty(); ++line) {
        const std::size_t nl = head.find('\n');
        head = nl == std::string_view::npos ? std::string_view() : head.substr(nl + 1);
    }
    while (!head.empty() && (head.front() == ' ' || head.front() == '\t' || head.front() == '\r' || head.front() == '\n'))
        head.remove_prefix(1);
    if (head.size() < 7 || !iequals(head.substr(0, 7), "DATASET")) return false;
    head.remove_prefix(7);
    while (!head.empty() && (head.front() == ' ' || head.front() == '\t')) head.remove_prefix(1);
    return head.size() >= 8 && iequals(head.substr(0, 8), "POLYDATA");
}

void write_vtk_legacy(const MeshView& g, const std::string& path, const WriteOptions& options) {
    const bool binary = options.encoding != Encoding::ascii;
    const auto fields = detail::out_fields(g, options.fields, path);
    // Not a structured binding: a lambda below uses them, which clang before 16 refuses.
    const auto ni = g.dims[0], nj = g.dims[1], nk = g.dims[2];
    const bool structured = g.is_complete_block();
    const CellArrays& cells = g.cells;
    // The CELLS list size (count + ids per cell; polyhedra: total, faces, per face count +
    // ids) is in the header, so it is counted before anything is written.
    std::size_t list_size = 0;
    if (!structured) {
        std::size_t poly = 0, poly_row = 0;
        for (std::size_t c = 0; c < cells.size(); ++c) {
            if (cells.type[c] != CellType::polyhedron) {
                list_size += 1 + cells.vertices.row_size(c);
                continue;
            }
            const Index nf = cells.polyhedron_face_count[poly++];
            list_size += 2;
            for (Index f = 0; f < nf; ++f) list_size += 1 + cells.polyhedron_faces.row_size(poly_row++);
        }
        if (list_size > std::size_t(std::numeric_limits<std::int32_t>::max()))
            throw Error("too many cell entries for a legacy VTK file; write .vtu", path);
    }
    detail::ByteBuffer::stream_to(path, [&](detail::ByteBuffer& b) {
        b.text("# vtk DataFile Version 3.0\n");
        std::string title = g.name.empty() ? std::string("polyvol") : g.name;
        for (char& c : title)
            if (c == '\n' || c == '\r') c = ' ';
        b.text(title.substr(0, 255) + "\n");
        b.text(binary ? "BINARY\n" : "ASCII\n");
        b.text(structured ? "DATASET STRUCTURED_GRID\n" : "DATASET UNSTRUCTURED_GRID\n");
        if (!g.attributes.empty() || !g.dataset_arrays.empty()) {
            b.text("FIELD FieldData " + std::to_string(g.attributes.size() + g.dataset_arrays.size()) + "\n");
            for (const auto& [name, v] : g.attributes) {
                b.text(encode_name(name) + " 1 1 double\n");
                if (binary) b.value(v, Endian::big);
                else b.number(v);
                b.byte('\n');
            }
            for (const DatasetArray& a : g.dataset_arrays) {
                const bool ints = !a.is_string && a.integer && std::all_of(a.values.begin(), a.values.end(), [](double v) {
                    return v >= std::numeric_limits<std::int32_t>::min() && v <= std::numeric_limits<std::int32_t>::max();
                });
                b.text(encode_name(a.name) + " " + std::to_string(a.n_components) + " " + std::to_string(a.n_tuples()) +
                       (a.is_string ? " string\n" : ints ? " int\n" : " double\n"));
                if (a.is_string) {
                    put_strings(b, binary, a.strings);
                } else if (binary) {
                    if (ints) b.values<std::int32_t>(std::span<const double>(a.values), Endian::big);
                    else b.values<double>(std::span<const double>(a.values), Endian::big);
                    b.byte('\n');
                } else {
                    for (std::size_t i = 0; i < a.values.size(); ++i) {
                        if (ints) b.number(static_cast<std::int32_t>(a.values[i]));
                        else b.number(a.values[i]);
                        b.byte((i + 1) % std::size_t(a.n_components) == 0 ? '\n' : ' ');
                    }
                }
            }
        }
        if (structured)
            b.text("DIMENSIONS " + std::to_string(ni) + " " + std::to_string(nj) + " " + std::to_string(nk) + "\n");
        b.text("POINTS " + std::to_string(g.positions.size()) + " double\n");
        if (binary) {
            b.values<double>(std::span(g.positions.empty() ? nullptr : &g.positions[0].x, 3 * g.positions.size()), Endian::big);
            b.byte('\n');
        } else {
            for (const auto& p : g.positions)
                for (int k = 0; k < 3; ++k) b.number(p[k]), b.byte(k == 2 ? '\n' : ' ');
        }
        if (!structured) {
            b.text("CELLS " + std::to_string(cells.size()) + " " + std::to_string(list_size) + "\n");
            // One row of the list at a time, in big-endian int32 or as a text line.
            std::vector<std::int32_t> row;
            auto put_row = [&] {
                if (binary) {
                    b.values<std::int32_t>(std::span<const std::int32_t>(row), Endian::big);
                } else {
                    for (std::size_t k = 0; k < row.size(); ++k) b.number(row[k]), b.byte(k + 1 == row.size() ? '\n' : ' ');
                }
            };
            std::size_t poly = 0, poly_row = 0;
            if (binary && cells.polyhedron_face_count.empty() && cells.vertices.is_uniform() && !cells.vertices.empty()) {
                // One cell type: the rows are the fixed count and the ids; written a chunk at a time.
                const std::size_t per = cells.vertices.row_size(0);
                const std::vector<Index>& ids = cells.vertices.values();
                constexpr std::size_t chunk = 4096;
                const auto big = [](std::int32_t v) { return native_endian == Endian::big ? v : byteswap_value(v); };
                row.resize(chunk * (per + 1));
                for (std::size_t c0 = 0; c0 < cells.size(); c0 += chunk) {
                    const std::size_t n = std::min(chunk, cells.size() - c0);
                    for (std::size_t c = 0; c < n; ++c) {
                        std::int32_t* r = row.data() + c * (per + 1);
                        r[0] = big(static_cast<std::int32_t>(per));
                        for (std::size_t k = 0; k < per; ++k) r[1 + k] = big(static_cast<std::int32_t>(ids[(c0 + c) * per + k]));
                    }
                    b.raw(row.data(), n * (per + 1) * sizeof(std::int32_t));
                }
                row.clear();
            } else {
                for (std::size_t c = 0; c < cells.size(); ++c) {
                    row.clear();
                    if (cells.type[c] == CellType::polyhedron) {
                        const Index nf = cells.polyhedron_face_count[poly++];
                        row.push_back(0);
                        row.push_back(static_cast<std::int32_t>(nf));
                        for (Index f = 0; f < nf; ++f) {
                            const auto fv = cells.polyhedron_faces[poly_row++];
                            row.push_back(static_cast<std::int32_t>(fv.size()));
                            for (Index v : fv) row.push_back(static_cast<std::int32_t>(v));
                        }
                        row[0] = static_cast<std::int32_t>(row.size() - 1);
                    } else {
                        const auto cv = cells.vertices[c];
                        row.push_back(static_cast<std::int32_t>(cv.size()));
                        for (Index v : cv) row.push_back(static_cast<std::int32_t>(v));
                    }
                    put_row();
                }
            }
            if (binary) b.byte('\n');
            b.text("CELL_TYPES " + std::to_string(cells.size()) + "\n");
            if (binary) {
                // A chunk of codes at a time: no array of them all.
                std::array<std::int32_t, 4096> codes;
                for (std::size_t c0 = 0; c0 < cells.size(); c0 += codes.size()) {
                    const std::size_t n = std::min(codes.size(), cells.size() - c0);
                    for (std::size_t c = 0; c < n; ++c) codes[c] = detail::vtk_code(cells.type[c0 + c]);
                    b.values<std::int32_t>(std::span<const std::int32_t>(codes.data(), n), Endian::big);
                }
                b.byte('\n');
            } else {
                for (CellType t : cells.type) b.number(detail::vtk_code(t)), b.byte('\n');
            }
        }
        for (bool on_cells : {false, true}) {
            bool first = true;
            // Scalars, vectors and 9-component tensors as their attributes; arrays of any
            // other component count in one FIELD of the section (VTK reads both as arrays).
            std::vector<const detail::OutField*> in_field;
            for (const detail::OutField& f : fields) {
                if (f.on_cells != on_cells) continue;
                if (first) {
                    b.text(std::string(on_cells ? "CELL_DATA " : "POINT_DATA ") + std::to_string(f.n) + "\n");
                    first = false;
                }
                const std::string type = f.integers || f.integer_tuples ? " int" : " double";
                if (f.tuples && f.n_components == 9) b.text("TENSORS " + encode_name(f.name) + type + "\n");
                else if (f.n_components == 3) b.text("VECTORS " + encode_name(f.name) + type + "\n");
                else if (f.n_components == 1) b.text("SCALARS " + encode_name(f.name) + type + " 1\nLOOKUP_TABLE default\n");
                else {
                    in_field.push_back(&f);
                    continue;
                }
                put_values(b, binary, f.n, f.n_components, f);
            }
            if (in_field.empty()) continue;
            b.text("FIELD FieldData " + std::to_string(in_field.size()) + "\n");
            for (const detail::OutField* f : in_field) {
                b.text(encode_name(f->name) + " " + std::to_string(f->n_components) + " " + std::to_string(f->n) +
                       (f->integer_tuples ? " int\n" : " double\n"));
                put_values(b, binary, f->n, f->n_components, *f);
            }
        }
    });
}

}  // namespace polyvol
