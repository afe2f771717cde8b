// SPDX-License-Identifier: MIT
#include "polyvol/convert/gmsh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "byte_buffer.hpp"
#include "cell_codes.hpp"
#include "fields.hpp"
#include "set_aside.hpp"
#include "text_cursor.hpp"

namespace polyvol {

namespace {

/// The component counts of a Gmsh view (a scalar, a vector, a tensor): others go as components.
constexpr int gmsh_components[] = {1, 3, 9};

using detail::FileField;
using detail::TextCursor;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

/// File tags (node or element numbers) to indices: a dense table when the tags are compact,
/// a sorted list otherwise.
class TagMap {
public:
    void build(std::span<const std::uint64_t> tags) {
        std::uint64_t max = 0;
        for (auto t : tags) max = std::max(max, t);
        dense_.clear();
        sorted_.clear();
        if (max <= 4 * std::uint64_t(tags.size()) + 1024) {
            dense_.assign(static_cast<std::size_t>(max) + 1, invalid_index);
            for (std::size_t i = 0; i < tags.size(); ++i) dense_[static_cast<std::size_t>(tags[i])] = static_cast<Index>(i);
        } else {
            sorted_.reserve(tags.size());
            for (std::size_t i = 0; i < tags.size(); ++i) sorted_.push_back({tags[i], static_cast<Index>(i)});
            std::sort(sorted_.begin(), sorted_.end());
        }
    }
    Index find(std::uint64_t tag) const {
        if (!sorted_.empty() || dense_.empty()) {
            auto it = std::lower_bound(sorted_.begin(), sorted_.end(), std::pair<std::uint64_t, Index>{tag, 0});
            return it != sorted_.end() && it->first == tag ? it->second : invalid_index;
        }
        return tag < dense_.size() ? dense_[static_cast<std::size_t>(tag)] : invalid_index;
    }

private:
    std::vector<Index> dense_;
    std::vector<std::pair<std::uint64_t, Index>> sorted_;
};

/// Nodes of a Gmsh element type: volume types from the shared table, lower-dimensional ones
/// (set aside) from theirs; 0 when unknown.
int element_nodes(long type) {
    if (const auto ft = detail::from_gmsh_code(type)) return ft->n_nodes;
    if (const auto lt = detail::lower_from_gmsh_code(type)) return lt->n_nodes;
    return 0;
}

class GmshReader {
public:
    GmshReader(MappedFile bytes, std::string file)
        : bytes_(std::move(bytes)), file_(std::move(file)), tc_(bytes_, file_) {}
    MeshData read();

private:
    void read_format();
    void read_entities();
    void read_nodes();
    void read_elements();
    void read_data(bool on_cells);
    void skip_section(std::string_view name);
    void expect_end(std::string_view name) {
        const std::string end = "$End" + std::string(name);
        const std::string_view t = tc_.token(end.c_str());
        if (t != end) tc_.fail_at_token("expected " + end + ", found '" + std::string(t.substr(0, 40)) + "'");
    }
    /// A ByteCursor at the text cursor, for a binary block.
    ByteCursor binary_here() {
        tc_.end_line();
        ByteCursor c(bytes_, file_, endian_);
        c.seek(tc_.offset());
        return c;
    }
    std::uint64_t read_size(ByteCursor& c) {
        return size_bytes_ == 8 ? c.read<std::uint64_t>("a size") : c.read<std::uint32_t>("a size");
    }
    std::size_t count(std::uint64_t n, std::size_t min_bytes_each, const char* what) {
        if (min_bytes_each && n > bytes_.size() / min_bytes_each)
            tc_.fail(std::string(what) + " count " + std::to_string(n) + " exceeds what the file can hold");
        return static_cast<std::size_t>(n);
    }
    /// fail_node(k, message) raises the error of the element's k-th node.
    template <class FailNode>
    void add_element(long type, std::uint64_t tag, const std::uint64_t* nodes, std::int32_t physical,
                     std::int32_t geometrical, FailNode&& fail_node);
    /// m elements of one type and entity; element e has tag tag(e) and nodes nodes(e), and
    /// fail_node(e, k, message) raises the error of its k-th node.
    /// A point, line or surface element (its type's node count listed at `nodes`).
    template <class FailNode>
    void set_aside(const detail::LowerCellType& lt, std::uint64_t tag, const std::uint64_t* nodes, FailNode&& fail_node) {
        aside_row_.resize(static_cast<std::size_t>(lt.n_nodes));
        for (std::size_t k = 0; k < aside_row_.size(); ++k) {
            aside_row_[k] = nodes_.find(nodes[k]);
            if (aside_row_[k] == invalid_index)
                fail_node(k, "element " + std::to_string(tag) + " uses node " + std::to_string(nodes[k]) +
                                 ", which no $Nodes entry has");
        }
        detail::set_aside(aside_, lt, aside_row_);
    }
    template <class Tag, class Nodes, class FailNode>
    void add_elements(const detail::FileCellType& ft, std::size_t m, Tag&& tag, Nodes&& nodes, std::int32_t physical,
                      std::int32_t geometrical, FailNode&& fail_node);
    /// Room for `n` more elements of `nv` vertices, grown geometrically (blocks come one by one).
    void reserve_elements(std::size_t n, std::size_t nv) {
        auto grow = [](auto& v, std::size_t more) {
            if (v.size() + more > v.capacity()) reserve_huge(v, std::max(v.size() + more, 2 * v.capacity()));
        };
        grow(cells_.type, n), grow(cells_.vertices.values(), n * nv);
        grow(physical_, n), grow(geometrical_, n), grow(element_tags_, n);
    }

    MappedFile bytes_;
    std::string file_;
    TextCursor tc_;
    int version_ = 0;  // 22 or 41
    bool binary_ = false;
    Endian endian_ = native_endian;
    int size_bytes_ = 8;

    std::vector<glm::dvec3> positions_;
    DefaultInitVector<std::uint64_t> node_tags_;
    TagMap nodes_;
    bool have_nodes_ = false, have_elements_ = false;
    CellArrays cells_;
    std::vector<std::int32_t> physical_, geometrical_;
    std::vector<std::uint64_t> element_tags_;
    TagMap elements_;  ///< built when $ElementData needs it
    bool elements_mapped_ = false;
    DefaultInitVector<Index> rows_;  ///< add_elements' cells in VTK order
    std::map<int, std::int32_t> volume_physical_;  // 4.1: volume entity -> its first physical tag
    std::size_t quadratic_ = 0;
    SetAsideCells aside_;  ///< points, lines and surface elements
    std::vector<Index> aside_row_;
    std::vector<FileField> fields_;
};

void GmshReader::read_format() {
    if (tc_.token("$MeshFormat") != "$MeshFormat")
        throw Error::at_line("not a Gmsh file (it does not start with $MeshFormat)", file_, 1);
    const std::string_view v = tc_.token("a version");
    if (v == "2.2" || v == "2.1" || v == "2") version_ = 22;
    else if (v == "4.1") version_ = 41;
    else if (v == "4" || v == "4.0") tc_.fail_at_token("MSH 4.0 is not read; save as 4.1 or 2.2");
    else tc_.fail_at_token("unknown MSH version " + std::string(v));
    const int type = tc_.number<int>("a file type");
    if (type != 0 && type != 1) tc_.fail_at_token("file type must be 0 (ASCII) or 1 (binary)");
    binary_ = type == 1;
    size_bytes_ = tc_.number<int>("a data size");
    if (version_ == 22 && size_bytes_ != 8) tc_.fail_at_token("MSH 2.2 data size must be 8");
    if (size_bytes_ != 4 && size_bytes_ != 8) tc_.fail_at_token("data size must be 4 or 8");
    if (binary_) {
        tc_.report_bytes(true);
        ByteCursor c = binary_here();
        const auto one = c.read<std::int32_t>("the byte order mark");
        if (one == 1) endian_ = native_endian;
        else if (byteswap_value(one) == 1) endian_ = native_endian == Endian::little ? Endian::big : Endian::little;
        else c.fail("the binary byte order mark is not 1", c.offset() - 4);
        tc_.seek(c.offset());
    }
    expect_end("MeshFormat");
}

void GmshReader::skip_section(std::string_view name) {
    const std::string end = "$End" + std::string(name);
    const std::string_view all(reinterpret_cast<const char*>(bytes_.data()), bytes_.size());
    const std::size_t at = all.find(end, tc_.offset());
    if (at == std::string_view::npos) tc_.fail("section $" + std::string(name) + " has no " + end);
    // Count the lines skipped so ASCII errors further on still name the right line.
    TextCursor probe = tc_;
    if (!binary_) {
        while (probe.offset() < at) probe.rest_of_line();
        tc_ = probe;
    }
    tc_.seek(at + end.size());
}

void GmshReader::read_entities() {
    if (version_ != 41) return skip_section("Entities");
    if (!binary_) {
        std::size_t n[4];
        for (auto& x : n) x = tc_.number<std::size_t>("an entity count");
        for (int dim = 0; dim < 4; ++dim)
            for (std::size_t e = 0; e < n[dim]; ++e) {
                const int tag = tc_.number<int>("an entity tag");
                for (int k = 0; k < (dim == 0 ? 3 : 6); ++k) tc_.number<double>("a bounding box coordinate");
                const std::size_t np = tc_.number<std::size_t>("a physical tag count");
                for (std::size_t k = 0; k < np; ++k) {
                    const int p = tc_.number<int>("a physical tag");
                    if (dim == 3 && k == 0) volume_physical_[tag] = p;
                }
                if (dim > 0) {
                    const std::size_t nb = tc_.number<std::size_t>("a bounding entity count");
                    for (std::size_t k = 0; k < nb; ++k) tc_.number<int>("a bounding entity");
                }
            }
    } else {
        ByteCursor c = binary_here();
        std::uint64_t n[4];
        for (auto& x : n) x = count(read_size(c), 4, "entity");
        for (int dim = 0; dim < 4; ++dim)
            for (std::uint64_t e = 0; e < n[dim]; ++e) {
                const int tag = c.read<std::int32_t>("an entity tag");
                c.skip((dim == 0 ? 3 : 6) * 8);
                const std::size_t np = count(read_size(c), 4, "physical tag");
                for (std::size_t k = 0; k < np; ++k) {
                    const int p = c.read<std::int32_t>("a physical tag");
                    if (dim == 3 && k == 0) volume_physical_[tag] = p;
                }
                if (dim > 0) c.skip(count(read_size(c), 4, "bounding entity") * 4);
            }
        tc_.seek(c.offset());
    }
    expect_end("Entities");
}

void GmshReader::read_nodes() {
    if (have_nodes_) tc_.fail_at_token("a second $Nodes section");
    have_nodes_ = true;
    auto check_xyz = [&](const glm::dvec3& p, std::size_t i, auto&& fail) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            fail("node " + std::to_string(i) + " has a non-finite coordinate");
    };
    if (version_ == 22) {
        const std::size_t n = count(tc_.number<std::uint64_t>("a node count"), binary_ ? 32 : 8, "node");
        positions_.resize(n);
        node_tags_.resize(n);
        if (!binary_) {
            for (std::size_t i = 0; i < n; ++i) {
                node_tags_[i] = tc_.number<std::uint64_t>("a node number");
                for (int k = 0; k < 3; ++k) positions_[i][k] = tc_.number<double>("a coordinate");
                check_xyz(positions_[i], i, [&](const std::string& m) { tc_.fail_at_token(m); });
            }
        } else {
            ByteCursor c = binary_here();
            for (std::size_t i = 0; i < n; ++i) {
                const std::size_t at = c.offset();
                node_tags_[i] = static_cast<std::uint64_t>(c.read<std::int32_t>("a node number"));
                c.read_array<double>(3, &positions_[i].x, "node coordinates");
                check_xyz(positions_[i], i, [&](const std::string& m) { c.fail(m, at); });
            }
            tc_.seek(c.offset());
        }
    } else if (!binary_) {
        const std::size_t n_blocks = count(tc_.number<std::uint64_t>("a block count"), 8, "node block");
        const std::size_t n = count(tc_.number<std::uint64_t>("a node count"), 8, "node");
        tc_.number<std::uint64_t>("the smallest node tag");
        tc_.number<std::uint64_t>("the largest node tag");
        positions_.reserve(n);
        node_tags_.reserve(n);
        for (std::size_t b = 0; b < n_blocks; ++b) {
            const int dim = tc_.number<int>("an entity dimension");
            tc_.number<int>("an entity tag");
            const int parametric = tc_.number<int>("a parametric flag");
            const std::size_t nb = count(tc_.number<std::uint64_t>("a node count"), 8, "node");
            if (node_tags_.size() + nb > n) tc_.fail_at_token("node blocks hold more nodes than the header's " + std::to_string(n));
            for (std::size_t i = 0; i < nb; ++i) node_tags_.push_back(tc_.number<std::uint64_t>("a node tag"));
            for (std::size_t i = 0; i < nb; ++i) {
                glm::dvec3 p;
                for (int k = 0; k < 3; ++k) p[k] = tc_.number<double>("a coordinate");
                for (int k = 0; parametric && k < dim; ++k) tc_.number<double>("a parametric coordinate");
                check_xyz(p, positions_.size(), [&](const std::string& m) { tc_.fail_at_token(m); });
                positions_.push_back(p);
            }
        }
        if (positions_.size() != n) tc_.fail("node blocks hold " + std::to_string(positions_.size()) + " nodes; the header says " + std::to_string(n));
    } else {
        ByteCursor c = binary_here();
        const std::size_t n_blocks = count(read_size(c), 8, "node block");
        const std::size_t n = count(read_size(c), 8 * 3, "node");
        read_size(c);
        read_size(c);
        reserve_huge(positions_, n);
        reserve_huge(node_tags_, n);
        DefaultInitVector<double> xyz;
        for (std::size_t b = 0; b < n_blocks; ++b) {
            const int dim = c.read<std::int32_t>("an entity dimension");
            c.read<std::int32_t>("an entity tag");
            const int parametric = c.read<std::int32_t>("a parametric flag");
            // The parametric coordinates per node are as many as the entity's dimension.
            if (parametric && (dim < 0 || dim > 3)) c.fail("entity dimension " + std::to_string(dim) + "; 0 to 3 expected");
            const std::size_t nb = count(read_size(c), 8 * 3, "node");
            if (node_tags_.size() + nb > n) c.fail("node blocks hold more nodes than the header's " + std::to_string(n));
            const std::size_t first = node_tags_.size();
            node_tags_.resize(first + nb);
            if (size_bytes_ == 8) c.read_array<std::uint64_t>(nb, node_tags_.data() + first, "node tags");
            else c.read_array<std::uint32_t>(nb, node_tags_.data() + first, "node tags");
            const std::size_t per = 3 + std::size_t(parametric ? std::max(dim, 0) : 0);
            xyz.resize(nb * per);
            const std::size_t at = c.offset();
            c.read_array<double>(nb * per, xyz.data(), "node coordinates");
            for (std::size_t i = 0; i < nb; ++i) {
                const glm::dvec3 p{xyz[i * per], xyz[i * per + 1], xyz[i * per + 2]};
                check_xyz(p, positions_.size(), [&](const std::string& m) { c.fail(m, at + i * per * 8); });
                positions_.push_back(p);
            }
        }
        if (positions_.size() != n) c.fail("node blocks hold " + std::to_string(positions_.size()) + " nodes; the header says " + std::to_string(n));
        tc_.seek(c.offset());
        bytes_.drop_before(c.offset());
    }
    if (positions_.size() >= invalid_index) tc_.fail("too many nodes");
    nodes_.build(node_tags_);
    expect_end("Nodes");
}

template <class FailNode>
void GmshReader::add_element(long type, std::uint64_t tag, const std::uint64_t* nodes, std::int32_t physical,
                             std::int32_t geometrical, FailNode&& fail_node) {
    const auto ft = detail::from_gmsh_code(type);
    if (!ft) {
        set_aside(*detail::lower_from_gmsh_code(type), tag, nodes, [&](std::size_t k, const std::string& m) { fail_node(k, m); });
        return;
    }
    add_elements(
        *ft, 1, [&](std::size_t) { return tag; }, [&](std::size_t) { return nodes; }, physical, geometrical,
        [&](std::size_t, std::size_t k, const std::string& msg) { fail_node(k, msg); });
}

template <class Tag, class Nodes, class FailNode>
void GmshReader::add_elements(const detail::FileCellType& ft, std::size_t m, Tag&& tag, Nodes&& nodes,
                              std::int32_t physical, std::int32_t geometrical, FailNode&& fail_node) {
    if (ft.quadratic) quadratic_ += m;
    const auto nv = static_cast<std::size_t>(descriptor(ft.type).n_vertices);
    rows_.resize(m * nv);
    for (std::size_t e = 0; e < m; ++e) {
        const std::uint64_t* en = nodes(e);
        Index corners[8];
        for (std::size_t k = 0; k < nv; ++k) {
            corners[k] = nodes_.find(en[k]);
            if (corners[k] == invalid_index)
                fail_node(e, k, "element " + std::to_string(tag(e)) + " uses node " + std::to_string(en[k]) +
                                    ", which no $Nodes entry has");
        }
        detail::to_vtk_order(detail::vtk_from_gmsh, ft.type, corners, rows_.data() + e * nv);
        element_tags_.push_back(tag(e));
    }
    cells_.type.insert(cells_.type.end(), m, ft.type);
    cells_.vertices.append_rows(nv, rows_);
    physical_.insert(physical_.end(), m, physical);
    geometrical_.insert(geometrical_.end(), m, geometrical);
}

void GmshReader::read_elements() {
    if (!have_nodes_) tc_.fail_at_token("$Elements before $Nodes");
    if (have_elements_) tc_.fail_at_token("a second $Elements section");
    have_elements_ = true;
    auto unknown = [](long type) {
        return "unknown Gmsh element type " + std::to_string(type);
    };
    std::vector<std::uint64_t> nodes;
    if (version_ == 22 && !binary_) {
        const std::size_t n = count(tc_.number<std::uint64_t>("an element count"), 8, "element");
        for (std::size_t e = 0; e < n; ++e) {
            const auto tag = tc_.number<std::uint64_t>("an element number");
            const long type = tc_.number<long>("an element type");
            const int nn = element_nodes(type);
            if (nn == 0) tc_.fail_at_token(unknown(type));
            const int ntags = tc_.number<int>("a tag count");
            if (ntags < 0 || ntags > 64) tc_.fail_at_token("element " + std::to_string(tag) + " has " + std::to_string(ntags) + " tags");
            std::int32_t t[2] = {0, 0};
            for (int k = 0; k < ntags; ++k) {
                const auto v = tc_.number<std::int32_t>("a tag");
                if (k < 2) t[k] = v;
            }
            nodes.resize(static_cast<std::size_t>(nn));
            for (auto& x : nodes) x = tc_.number<std::uint64_t>("a node number");
            add_element(type, tag, nodes.data(), t[0], t[1], [&](std::size_t, const std::string& m) { tc_.fail(m); });
        }
    } else if (version_ == 22) {
        const std::size_t n = count(tc_.number<std::uint64_t>("an element count"), 8, "element");
        ByteCursor c = binary_here();
        std::vector<std::int32_t> block;
        for (std::size_t done = 0; done < n;) {
            const long type = c.read<std::int32_t>("an element block type");
            const std::size_t ne = count(static_cast<std::uint32_t>(c.read<std::int32_t>("an element block size")), 4, "element");
            const int ntags = c.read<std::int32_t>("a tag count");
            const int nn = element_nodes(type);
            if (nn == 0) c.fail(unknown(type), c.offset() - 12);
            if (ntags < 0 || ntags > 64) c.fail("element block with " + std::to_string(ntags) + " tags", c.offset() - 4);
            if (ne == 0 || ne > n - done) c.fail("element block size " + std::to_string(ne) + " overruns the element count", c.offset() - 8);
            const std::size_t per = 1 + std::size_t(ntags) + std::size_t(nn);
            block.resize(ne * per);
            const std::size_t at = c.offset();
            c.read_array<std::int32_t>(block.size(), block.data(), "an element block");  // the block in bulk
            nodes.resize(static_cast<std::size_t>(nn));
            for (std::size_t e = 0; e < ne; ++e) {
                const std::int32_t* r = block.data() + e * per;
                for (int k = 0; k < nn; ++k) nodes[k] = static_cast<std::uint64_t>(static_cast<std::uint32_t>(r[1 + ntags + k]));
                add_element(type, static_cast<std::uint64_t>(r[0]), nodes.data(), ntags > 0 ? r[1] : 0, ntags > 1 ? r[2] : 0,
                            [&](std::size_t k, const std::string& m) { c.fail(m, at + (e * per + 1 + std::size_t(ntags) + k) * 4); });
            }
            done += ne;
        }
        tc_.seek(c.offset());
    } else if (!binary_) {
        const std::size_t n_blocks = count(tc_.number<std::uint64_t>("a block count"), 8, "element block");
        const std::size_t n = count(tc_.number<std::uint64_t>("an element count"), 4, "element");
        tc_.number<std::uint64_t>("the smallest element tag");
        tc_.number<std::uint64_t>("the largest element tag");
        std::size_t total = 0;
        for (std::size_t b = 0; b < n_blocks; ++b) {
            const int dim = tc_.number<int>("an entity dimension");
            const int entity = tc_.number<int>("an entity tag");
            const long type = tc_.number<long>("an element type");
            const int nn = element_nodes(type);
            if (nn == 0) tc_.fail_at_token(unknown(type));
            const std::size_t ne = count(tc_.number<std::uint64_t>("an element count"), 4, "element");
            total += ne;
            if (total > n) tc_.fail_at_token("element blocks hold more elements than the header's " + std::to_string(n));
            const auto ph = volume_physical_.find(entity);
            const std::int32_t physical = dim == 3 && ph != volume_physical_.end() ? ph->second : 0;
            nodes.resize(static_cast<std::size_t>(nn));
            for (std::size_t e = 0; e < ne; ++e) {
                const auto tag = tc_.number<std::uint64_t>("an element tag");
                for (auto& x : nodes) x = tc_.number<std::uint64_t>("a node tag");
                add_element(type, tag, nodes.data(), physical, entity, [&](std::size_t, const std::string& m) { tc_.fail(m); });
            }
        }
        if (total != n) tc_.fail("element blocks hold " + std::to_string(total) + " elements; the header says " + std::to_string(n));
    } else {
        ByteCursor c = binary_here();
        const std::size_t n_blocks = count(read_size(c), 8, "element block");
        const std::size_t n = count(read_size(c), 8, "element");
        read_size(c);
        read_size(c);
        std::size_t total = 0;
        DefaultInitVector<std::uint64_t> block;
        for (std::size_t b = 0; b < n_blocks; ++b) {
            const int dim = c.read<std::int32_t>("an entity dimension");
            const int entity = c.read<std::int32_t>("an entity tag");
            const long type = c.read<std::int32_t>("an element type");
            const int nn = element_nodes(type);
            if (nn == 0) c.fail(unknown(type), c.offset() - 4);
            const std::size_t ne = count(read_size(c), 8, "element");
            total += ne;
            if (total > n) c.fail("element blocks hold more elements than the header's " + std::to_string(n));
            const std::size_t per = 1 + std::size_t(nn);
            if (ne * per > c.remaining() / std::size_t(size_bytes_)) c.skip(ne * per * std::size_t(size_bytes_));  // fails: ends early
            const auto ph = volume_physical_.find(entity);
            const std::int32_t physical = dim == 3 && ph != volume_physical_.end() ? ph->second : 0;
            const auto ft = detail::from_gmsh_code(type);
            if (ft) reserve_elements(ne, std::size_t(nn));
            // The block in bulk, a chunk at a time: no copy of the whole block, and the
            // file's pages go once parsed.
            constexpr std::size_t chunk = 65536;
            block.resize(std::min(ne, chunk) * per);
            for (std::size_t e0 = 0; e0 < ne; e0 += chunk) {
                const std::size_t m = std::min(chunk, ne - e0);
                const std::size_t at = c.offset();
                if (size_bytes_ == 8) c.read_array<std::uint64_t>(m * per, block.data(), "an element block");
                else c.read_array<std::uint32_t>(m * per, block.data(), "an element block");
                // The whole chunk at once: one type and entity.
                if (!ft) {
                    const auto lt = *detail::lower_from_gmsh_code(type);
                    for (std::size_t e = 0; e < m; ++e)
                        set_aside(lt, block[e * per], block.data() + e * per + 1, [&](std::size_t k, const std::string& msg) {
                            c.fail(msg, at + (e * per + 1 + k) * std::size_t(size_bytes_));
                        });
                } else
                    add_elements(
                        *ft, m, [&](std::size_t e) { return block[e * per]; },
                        [&](std::size_t e) { return block.data() + e * per + 1; }, physical, entity,
                        [&](std::size_t e, std::size_t k, const std::string& msg) {
                            c.fail(msg, at + (e * per + 1 + k) * std::size_t(size_bytes_));
                        });
                bytes_.drop_before(c.offset());
            }
        }
        if (total != n) c.fail("element blocks hold " + std::to_string(total) + " elements; the header says " + std::to_string(n));
        tc_.seek(c.offset());
    }
    expect_end("Elements");
}

void GmshReader::read_data(bool on_cells) {
    const char* section = on_cells ? "ElementData" : "NodeData";
    if (!have_nodes_ || (on_cells && !have_elements_))
        tc_.fail_at_token(std::string("$") + section + " before the mesh it describes");
    // The tags are ASCII in binary files too.
    FileField f;
    f.on_cells = on_cells;
    const int n_strings = tc_.number<int>("a string tag count");
    for (int k = 0; k < n_strings; ++k) {
        tc_.peek();  // to the start of the tag's line
        std::string_view s = tc_.rest_of_line();
        while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
        if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
        if (k == 0) f.name = std::string(s);
    }
    if (f.name.empty()) f.name = on_cells ? "element_data" : "node_data";
    const int n_reals = tc_.number<int>("a real tag count");
    for (int k = 0; k < n_reals; ++k) tc_.number<double>("a real tag");
    const int n_ints = tc_.number<int>("an integer tag count");
    if (n_ints < 3) tc_.fail_at_token("a data view needs 3 integer tags (step, components, count)");
    long ints[3] = {0, 0, 0};
    for (int k = 0; k < n_ints; ++k) {
        const long v = tc_.number<long>("an integer tag");
        if (k < 3) ints[k] = v;
    }
    const long nc = ints[1];
    if (nc != 1 && nc != 3 && nc != 9) tc_.fail_at_token("a view has 1, 3 or 9 components, not " + std::to_string(nc));
    const std::size_t n = count(static_cast<std::uint64_t>(std::max(ints[2], 0L)), 8, "value");
    const std::size_t entities = on_cells ? cells_.size() : positions_.size();
    f.n_components = static_cast<int>(nc);
    f.values.assign(entities * std::size_t(nc), nan);
    if (on_cells && !elements_mapped_) elements_.build(element_tags_), elements_mapped_ = true;
    const TagMap& map = on_cells ? elements_ : nodes_;
    std::vector<double> v(static_cast<std::size_t>(nc));
    if (!binary_) {
        for (std::size_t i = 0; i < n; ++i) {
            const auto tag = tc_.number<std::uint64_t>("an entity tag");
            for (auto& x : v) x = tc_.number<double>("a value");
            const Index at = map.find(tag);
            if (at == invalid_index) {
                if (!on_cells) tc_.fail_at_token("$NodeData names node " + std::to_string(tag) + ", which no $Nodes entry has");
                aside_.cell_fields = true;  // an element that is no volume cell
                continue;
            }
            std::copy(v.begin(), v.end(), f.values.begin() + long(at) * nc);
        }
    } else {
        ByteCursor c = binary_here();
        for (std::size_t i = 0; i < n; ++i) {
            const std::size_t pos = c.offset();
            const auto tag = static_cast<std::uint64_t>(static_cast<std::uint32_t>(c.read<std::int32_t>("an entity tag")));
            c.read_array<double>(v.size(), v.data(), "values");
            const Index at = map.find(tag);
            if (at == invalid_index) {
                if (!on_cells) c.fail("$NodeData names node " + std::to_string(tag) + ", which no $Nodes entry has", pos);
                aside_.cell_fields = true;
                continue;
            }
            std::copy(v.begin(), v.end(), f.values.begin() + long(at) * nc);
        }
        tc_.seek(c.offset());
    }
    expect_end(section);
    for (auto it = fields_.begin(); it != fields_.end(); ++it)
        if (it->name == f.name && it->on_cells == on_cells) {
            *it = std::move(f);  // a later time step of the same view
            return;
        }
    fields_.push_back(std::move(f));
}

MeshData GmshReader::read() {
    read_format();
    while (!tc_.at_end()) {
        const std::string_view t = tc_.token();
        if (t.empty() || t[0] != '$') tc_.fail_at_token("expected a $Section, found '" + std::string(t.substr(0, 40)) + "'");
        const std::string_view name = t.substr(1);
        if (name == "Nodes") read_nodes();
        else if (name == "Elements") read_elements();
        else if (name == "Entities") read_entities();
        else if (name == "NodeData") read_data(false);
        else if (name == "ElementData") read_data(true);
        else skip_section(name);  // $PhysicalNames, $Periodic, $ElementNodeData, ...
    }
    if (!have_nodes_ || !have_elements_) tc_.fail("no $Nodes or $Elements section");
    detail::note_quadratic_cells(file_, quadratic_);
    const bool any_physical = std::any_of(physical_.begin(), physical_.end(), [](std::int32_t p) { return p != 0; });
    MeshData m = detail::make_mesh_data(detail::file_stem(file_), std::move(positions_), std::move(cells_));
    detail::add_property_from_file(file_, m.cell_properties, "gmsh:geometrical", std::move(geometrical_));
    if (any_physical) detail::add_property_from_file(file_, m.cell_properties, "gmsh:physical", std::move(physical_));
    detail::attach_fields(m.vertex_properties, m.cell_properties, fields_, file_);
    m.set_aside = std::move(aside_);
    return m;
}

// ---- writing

class GmshWriter {
public:
    GmshWriter(const MeshView& g, const std::string& path, const WriteOptions& o)
        : g_(g), path_(path), binary_(o.encoding != Encoding::ascii), v41_(o.gmsh_version == 41) {
        if (o.gmsh_version != 41 && o.gmsh_version != 22)
            throw Error("Gmsh version must be 41 or 22, not " + std::to_string(o.gmsh_version), path);
        for (auto& f : detail::out_fields(g, o.fields, path, gmsh_components))
            if (f.name != "gmsh:physical" && f.name != "gmsh:geometrical") fields_.push_back(f);
        const std::size_t nc = g.n_cells();
        const auto* ph = g.cell_properties.find<std::int32_t>("gmsh:physical");
        const auto* ge = g.cell_properties.find<std::int32_t>("gmsh:geometrical");
        // Without physical groups the volume gets group 1: readers such as meshio need one
        // for every entity that has elements.
        if (!ph || !ge) ones_.assign(nc, 1);
        physical_ = ph ? std::span<const std::int32_t>(*ph) : std::span<const std::int32_t>(ones_);
        geometrical_ = ge ? std::span<const std::int32_t>(*ge) : std::span<const std::int32_t>(ones_);
        for (CellType t : g.cells.type)
            if (t == CellType::polyhedron) throw Error("Gmsh files have no polyhedra; grid '" + g.name + "' has some", path);
        // MSH 2.2 numbers nodes and elements with int32; 4.1 uses size_t.
        constexpr std::size_t int32_max = 2147483647;
        if (!v41_ && (g.positions.size() >= int32_max || nc >= int32_max))
            throw Error("too many nodes or elements for MSH 2.2; write MSH 4.1", path);
    }

    void write() {
        detail::ByteBuffer::stream_to(path_, [&](detail::ByteBuffer& b) {
            b_ = &b;
            write_all();
        });
    }

private:
    void write_all() {
        b_->text(v41_ ? (binary_ ? "$MeshFormat\n4.1 1 8\n" : "$MeshFormat\n4.1 0 8\n")
                     : (binary_ ? "$MeshFormat\n2.2 1 8\n" : "$MeshFormat\n2.2 0 8\n"));
        if (binary_) b_->value<std::int32_t>(1), b_->byte('\n');
        b_->text("$EndMeshFormat\n");
        if (v41_) write41();
        else write22();
        for (const auto& f : fields_) write_view(f);
    }

    void num(double v) {
        b_->number(v);
    }
    void write22() {
        const std::size_t n = g_.positions.size();
        b_->text("$Nodes\n" + std::to_string(n) + "\n");
        for (std::size_t i = 0; i < n; ++i) {
            const auto& p = g_.positions[i];
            if (binary_) {
                b_->value(static_cast<std::int32_t>(i + 1));
                b_->value(p.x), b_->value(p.y), b_->value(p.z);
            } else {
                b_->number(i + 1), b_->byte(' '), num(p.x), b_->byte(' '), num(p.y), b_->byte(' '), num(p.z), b_->byte('\n');
            }
        }
        if (binary_) b_->byte('\n');
        b_->text("$EndNodes\n");
        const CellArrays& cells = g_.cells;
        b_->text("$Elements\n" + std::to_string(cells.size()) + "\n");
        std::size_t c = 0;
        while (c < cells.size()) {
            // Binary elements go in blocks of one type: consecutive cells of the same type.
            std::size_t e = c;
            while (e < cells.size() && cells.type[e] == cells.type[c]) ++e;
            const CellType t = cells.type[c];
            const int nv = descriptor(t).n_vertices;
            if (binary_) {
                b_->value<std::int32_t>(detail::gmsh_code(t));
                b_->value(static_cast<std::int32_t>(e - c));
                b_->value<std::int32_t>(2);
            }
            for (std::size_t k = c; k < e; ++k) {
                Index out[8];
                detail::from_vtk_order(detail::vtk_from_gmsh, t, cells.vertices[k].data(), out);
                if (binary_) {
                    b_->value(static_cast<std::int32_t>(k + 1));
                    b_->value(physical_[k]);
                    b_->value(geometrical_[k]);
                    for (int v = 0; v < nv; ++v) b_->value(static_cast<std::int32_t>(out[v] + 1));
                } else {
                    b_->number(k + 1), b_->byte(' '), b_->number(detail::gmsh_code(t)), b_->text(" 2 ");
                    b_->number(physical_[k]), b_->byte(' '), b_->number(geometrical_[k]);
                    for (int v = 0; v < nv; ++v) b_->byte(' '), b_->number(out[v] + 1);
                    b_->byte('\n');
                }
            }
            c = e;
        }
        if (binary_) b_->byte('\n');
        b_->text("$EndElements\n");
    }

    void size(std::uint64_t v) {
        if (binary_) b_->value(v);
        else b_->number(v);
    }
    void i32(std::int32_t v) {
        if (binary_) b_->value(v);
        else b_->number(v);
    }
    void sep(char c = ' ') {
        if (!binary_) b_->byte(c);
    }

    void write41() {
        // Volume entities: one per distinct (geometrical, physical) pair. A geometrical tag
        // that comes with several physical tags gets fresh entity tags for all but the first.
        const CellArrays& cells = g_.cells;
        std::map<std::pair<std::int32_t, std::int32_t>, std::int32_t> entity_of;
        std::map<std::int32_t, int> uses;
        std::int32_t next = 1;
        for (auto t : geometrical_) next = std::max(next, t + 1);
        DefaultInitVector<std::int32_t> entity(cells.size());
        for (std::size_t c = 0; c < cells.size(); ++c) {
            auto key = std::pair{geometrical_[c], physical_[c]};
            auto it = entity_of.find(key);
            if (it == entity_of.end()) it = entity_of.emplace(key, uses[key.first]++ == 0 ? key.first : next++).first;
            entity[c] = it->second;
        }
        b_->text("$Entities\n");
        size(0), sep(), size(0), sep(), size(0), sep(), size(entity_of.size()), sep('\n');
        const Bounds box = g_.bounds();  // of the whole grid: one box serves every entity
        for (const auto& [key, tag] : entity_of) {
            i32(tag);
            for (double v : {box.min.x, box.min.y, box.min.z, box.max.x, box.max.y, box.max.z}) {
                sep();
                if (binary_) b_->value(v);
                else num(v);
            }
            sep();
            if (key.second != 0) size(1), sep(), i32(key.second);
            else size(0);
            sep(), size(0), sep('\n');
        }
        if (binary_) b_->byte('\n');
        b_->text("$EndEntities\n");

        const std::size_t n = g_.positions.size();
        const std::int32_t node_entity = entity_of.empty() ? 1 : entity_of.begin()->second;
        b_->text("$Nodes\n");
        size(n ? 1 : 0), sep(), size(n), sep(), size(n ? 1 : 0), sep(), size(n), sep('\n');
        if (n) {
            i32(3), sep(), i32(node_entity), sep(), i32(0), sep(), size(n), sep('\n');
            if (binary_) {  // tags 1..n, then the coordinates, in bulk
                std::vector<std::uint64_t> tags(std::min<std::size_t>(n, 8192));
                for (std::size_t i0 = 0; i0 < n; i0 += tags.size()) {
                    const std::size_t m = std::min(tags.size(), n - i0);
                    for (std::size_t i = 0; i < m; ++i) tags[i] = i0 + i + 1;
                    b_->raw(tags.data(), m * sizeof(std::uint64_t));
                }
                b_->values<double>(std::span(&g_.positions[0].x, 3 * n));
            } else {
                for (std::size_t i = 0; i < n; ++i) size(i + 1), sep('\n');
                for (const auto& p : g_.positions)
                    num(p.x), b_->byte(' '), num(p.y), b_->byte(' '), num(p.z), b_->byte('\n');
            }
        }
        if (binary_) b_->byte('\n');
        b_->text("$EndNodes\n");

        // Element blocks: consecutive cells of one entity and type.
        std::vector<std::pair<std::size_t, std::size_t>> blocks;
        for (std::size_t c = 0; c < cells.size();) {
            std::size_t e = c;
            while (e < cells.size() && cells.type[e] == cells.type[c] && entity[e] == entity[c]) ++e;
            blocks.push_back({c, e});
            c = e;
        }
        b_->text("$Elements\n");
        size(blocks.size()), sep(), size(cells.size()), sep(), size(cells.size() ? 1 : 0), sep(), size(cells.size()), sep('\n');
        for (const auto& [c, e] : blocks) {
            const CellType t = cells.type[c];
            const int nv = descriptor(t).n_vertices;
            i32(3), sep(), i32(entity[c]), sep(), i32(detail::gmsh_code(t)), sep(), size(e - c), sep('\n');
            if (binary_) {  // rows of tag + nodes, a chunk of elements at a time
                const std::size_t per = 1 + std::size_t(nv);
                std::vector<std::uint64_t> rows(std::min<std::size_t>(e - c, 4096) * per);
                for (std::size_t k0 = c; k0 < e; k0 += rows.size() / per) {
                    const std::size_t m = std::min(rows.size() / per, e - k0);
                    for (std::size_t k = 0; k < m; ++k) {
                        Index out[8];
                        detail::from_vtk_order(detail::vtk_from_gmsh, t, cells.vertices[k0 + k].data(), out);
                        std::uint64_t* r = rows.data() + k * per;
                        r[0] = k0 + k + 1;
                        for (int v = 0; v < nv; ++v) r[1 + v] = std::uint64_t(out[v]) + 1;
                    }
                    b_->raw(rows.data(), m * per * sizeof(std::uint64_t));
                }
                continue;
            }
            for (std::size_t k = c; k < e; ++k) {
                Index out[8];
                detail::from_vtk_order(detail::vtk_from_gmsh, t, cells.vertices[k].data(), out);
                size(k + 1);
                for (int v = 0; v < nv; ++v) sep(), size(out[v] + 1);
                sep('\n');
            }
        }
        if (binary_) b_->byte('\n');
        b_->text("$EndElements\n");
    }

    void write_view(const detail::OutField& f) {
        const int nc = f.n_components;
        b_->text(f.on_cells ? "$ElementData\n" : "$NodeData\n");
        std::string name = f.name;
        std::replace(name.begin(), name.end(), '"', '\'');
        b_->text("1\n\"" + name + "\"\n1\n0\n3\n0\n" + std::to_string(nc) + "\n" + std::to_string(f.n) + "\n");
        for (std::size_t i = 0; i < f.n; ++i) {
            if (binary_) {
                b_->value(static_cast<std::int32_t>(i + 1));
                for (int k = 0; k < nc; ++k) b_->value(f.component(i, k));
            } else {
                b_->number(i + 1);
                for (int k = 0; k < nc; ++k) b_->byte(' '), num(f.component(i, k));
                b_->byte('\n');
            }
        }
        if (binary_) b_->byte('\n');
        b_->text(f.on_cells ? "$EndElementData\n" : "$EndNodeData\n");
    }

    const MeshView& g_;
    std::string path_;
    bool binary_, v41_;
    std::vector<detail::OutField> fields_;
    std::vector<std::int32_t> ones_;  ///< the tags of a grid without them
    std::span<const std::int32_t> physical_, geometrical_;  ///< the grid's tags (not copied), or ones_
    detail::ByteBuffer* b_ = nullptr;  ///< the output, while write() runs
};

}  // namespace

MeshData read_gmsh_data(const std::string& path) { return GmshReader(MappedFile(path), path).read(); }

Grid read_gmsh(const std::string& path) { return to_grid(read_gmsh_data(path), path); }

void write_gmsh(const MeshView& grid, const std::string& path, const WriteOptions& options) {
    GmshWriter(grid, path, options).write();
}

}  // namespace polyvol
