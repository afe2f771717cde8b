// SPDX-License-Identifier: MIT
// Triangle surfaces through OpenMesh, and the boundary surface of a grid.
#include "polyvol/convert/surface_io.hpp"
#include "polyvol/convert/notes.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <set>
#include <sstream>
#include <vector>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <glm/geometric.hpp>

#include "polyvol/convert/file_io.hpp"

#include "byte_buffer.hpp"
#include "surface_body.hpp"

namespace polyvol {

namespace {

struct DoubleTraits : OpenMesh::DefaultTraits {
    using Point = OpenMesh::Vec3d;
    using Normal = OpenMesh::Vec3d;
};
using PolyMesh = OpenMesh::PolyMesh_ArrayKernelT<DoubleTraits>;

std::string lower_extension(const std::string& path) {
    std::string e = std::filesystem::path(path).extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    return e;
}

/// OpenMesh's omerr redirected, once, into a buffer of ours. Once: OpenMesh's
/// multiplex_streambuf::disconnect() never frees the target that connect() allocated, so
/// connecting per read would leak every time. The buffer lives as long as omerr does.
std::ostringstream& omerr_buffer() {
    static std::ostringstream* const buffer = [] {
        auto* b = new std::ostringstream;
        omerr().disconnect(std::cerr);
        omerr().connect(*b);
        return b;
    }();
    return *buffer;
}

/// OpenMesh reports problems (faces it drops as non-manifold, unreadable lines) on omerr;
/// catch them for polyvol's error instead of letting them scroll by.
class CaptureOmerr {
public:
    CaptureOmerr() {
        omerr_buffer().str("");
        omlog().disable();  // "[OBJWriter] : write file" and such
    }
    ~CaptureOmerr() {
        omerr().flush();
        omerr_buffer().str("");
        omlog().enable();
    }
    CaptureOmerr(const CaptureOmerr&) = delete;
    CaptureOmerr& operator=(const CaptureOmerr&) = delete;
    std::string text() {
        omerr().flush();
        std::string s = omerr_buffer().str();
        while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
        return s;
    }
};

/// ": messages", or nothing. (Not `": " + s`: GCC 12 warns falsely, -Wrestrict.)
std::string colon_then(const std::string& messages) {
    std::string s;
    if (!messages.empty()) s.append(": ").append(messages);
    return s;
}

/// OpenMesh's PLY reader trusts the header: a "property" line before any "element" line
/// crashes it (OpenMesh 9.0, found by fuzz/fuzz_surface). The header is checked here first:
/// "ply", then known keywords only, every property after an element, up to "end_header".
void check_ply_header(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    const auto file_size = std::filesystem::file_size(path);
    std::string line;
    std::uint64_t number = 0;
    bool element_seen = false;
    while (std::getline(in, line)) {
        ++number;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        std::istringstream words(line);
        std::string keyword;
        words >> keyword;
        if (number == 1) {
            if (keyword != "ply") throw Error::at_line("a PLY file starts with 'ply'", path, 1);
            continue;
        }
        if (keyword == "end_header") return;
        if (keyword == "element") {
            element_seen = true;
            // OpenMesh reserves by the count: no more elements than the file has bytes.
            std::string name;
            double count = -1;
            words >> name >> count;
            if (!(count >= 0 && count <= double(file_size)))
                throw Error::at_line("element count of '" + line.substr(0, 60) + "' exceeds the file's " +
                                         std::to_string(file_size) + " bytes", path, number);
        } else if (keyword == "property") {
            if (!element_seen) throw Error::at_line("a PLY property before any element", path, number);
            // An unknown type makes OpenMesh 9.0 loop on its error message (a hang).
            static const std::set<std::string> types = {"char",  "uchar",  "short",  "ushort", "int",    "uint",
                                                        "float", "double", "int8",   "uint8",  "int16",  "uint16",
                                                        "int32", "uint32", "float32", "float64"};
            std::vector<std::string> w;
            for (std::string t; words >> t;) w.push_back(t);
            const bool list = !w.empty() && w[0] == "list";
            const std::size_t n_types = list ? 2 : 1, first = list ? 1 : 0;
            bool ok = w.size() == first + n_types + 1;
            for (std::size_t k = first; ok && k < first + n_types; ++k) ok = types.count(w[k]) > 0;
            if (!ok) throw Error::at_line("bad PLY property line '" + line.substr(0, 60) + "'", path, number);
        } else if (keyword == "format") {
            std::string format, version;
            words >> format >> version;
            if ((format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian") ||
                version != "1.0")
                throw Error::at_line("bad PLY format line '" + line.substr(0, 60) + "'", path, number);
        } else if (keyword != "comment" && keyword != "obj_info") {
            throw Error::at_line("unknown PLY header line '" + line.substr(0, 40) + "'", path, number);
        }
    }
    throw Error::at_line("the PLY header has no end_header", path, number);
}

/// A text OFF surface's counts (vertices, faces) are checked against the file's size before
/// OpenMesh reserves memory by them (a 70-byte file claiming 4e7 vertices, fuzz_surface).
void check_off_counts(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    const auto file_size = std::filesystem::file_size(path);
    std::string line;
    std::uint64_t number = 0;
    bool keyword_seen = false;
    // OpenMesh reads the counts as the next tokens, on any line: (dimension for nOFF,)
    // vertices, faces, edges.
    std::size_t left = 3;
    while (left > 0 && std::getline(in, line)) {
        ++number;
        if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
        std::istringstream words(line);
        std::vector<std::string> w;
        for (std::string t; words >> t;) w.push_back(t);
        if (w.empty()) continue;
        if (!keyword_seen && std::isalpha(static_cast<unsigned char>(w[0][0]))) {
            keyword_seen = true;
            if (std::find(w.begin(), w.end(), "BINARY") != w.end()) return;  // OpenMesh's binary OFF
            if (w[0].find('n') != std::string::npos) ++left;
            w.erase(w.begin());  // "OFF 8 6 12" on one line is allowed
        }
        keyword_seen = true;
        for (std::size_t k = 0; k < w.size() && left > 0; ++k, --left) {
            char* end = nullptr;
            const double c = std::strtod(w[k].c_str(), &end);
            if (end != w[k].c_str() && !(c >= 0 && c <= double(file_size)))
                throw Error::at_line("OFF count " + w[k] + " exceeds the file's " + std::to_string(file_size) +
                                         " bytes", path, number);
        }
    }
}

// OpenMesh's ASCII OFF reader loops over a face's corner count as read, so a face line
// claiming billions of corners hangs it. Walk the tokens the way it does (header line,
// three counts, per vertex three coordinates [three normals] and the rest of the line,
// per face a count and that many indices [and a colour line]) and refuse such a count.
void check_off_faces(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::string header;
    std::getline(in, header);
    if (header.find("BINARY") != std::string::npos) return;
    const auto off_at = header.find("OFF");
    const std::string prefix = header.substr(0, off_at == std::string::npos ? 0 : off_at);
    const bool normals = prefix.find('N') != std::string::npos;
    const bool face_colour = prefix.find('C') != std::string::npos;
    std::uint64_t vertices = 0, faces = 0, edges = 0;
    if (!(in >> vertices >> faces >> edges)) return;  // OpenMesh fails on its own
    std::string token, rest;
    for (std::uint64_t v = 0; v < vertices && in; ++v) {
        for (int c = 0; c < (normals ? 6 : 3); ++c) in >> token;
        std::getline(in, rest);
    }
    for (std::uint64_t f = 0; f < faces && in; ++f) {
        const auto at = static_cast<std::uint64_t>(std::max<std::streamoff>(in.tellg(), 0));
        std::uint64_t corners = 0;
        if (!(in >> corners)) return;
        if (corners > vertices)
            throw Error::at_byte("OFF face " + std::to_string(f) + " claims " + std::to_string(corners) +
                                     " corners, more than the file's " + std::to_string(vertices) + " vertices",
                                 path, at);
        for (std::uint64_t c = 0; c < corners && in; ++c) in >> token;
        if (face_colour) std::getline(in, rest);
    }
}

/// OpenMesh's import messages, one line per face it could not take as it is, summarised in
/// one note on stderr and counted. A face at a complex (non-manifold) vertex or edge is kept
/// with its own copies of its corners (OpenMesh's ImporterT); a face with a repeated or
/// invalid corner is dropped.
ReadCounts note_openmesh_read(const std::string& path, const std::string& messages) {
    std::size_t complex_vertex = 0, complex_edge = 0, relink = 0, dropped = 0, other = 0;
    std::string first_other;
    std::istringstream lines(messages);
    for (std::string line; std::getline(lines, line);) {
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        if (line.find("complex vertex") != std::string::npos) ++complex_vertex;
        else if (line.find("complex edge") != std::string::npos) ++complex_edge;
        else if (line.find("patch re-linking failed") != std::string::npos) ++relink;
        else if (line.find("Face has equal vertices") != std::string::npos ||
                 line.find("Face contains invalid vertex index") != std::string::npos)
            ++dropped;
        else if (other++ == 0) first_other = line;
    }
    ReadCounts counts;
    const std::size_t apart = complex_vertex + complex_edge + relink;
    if (apart + dropped == 0) return counts;
    std::string note = "not a manifold surface:";
    if (apart) {
        const std::size_t at_vertex = complex_vertex + relink;
        if (at_vertex) note += " " + std::to_string(at_vertex) + (at_vertex == 1 ? " face" : " faces") + " at a complex vertex";
        if (at_vertex && complex_edge) note += " and";
        if (complex_edge) note += " " + std::to_string(complex_edge) + (complex_edge == 1 ? " face" : " faces") + " at a complex edge";
        note += " kept apart, with copies of their corners";
        counts["faces_kept_apart"] = apart;
        counts["complex_vertices"] = complex_vertex + relink;
        counts["complex_edges"] = complex_edge;
    }
    if (dropped) {
        note += std::string(apart ? ";" : "") + " " + std::to_string(dropped) + (dropped == 1 ? " face" : " faces") +
                " with a repeated or invalid corner dropped";
        counts["faces_dropped"] = dropped;
    }
    if (other) note += " (and " + std::to_string(other) + " other OpenMesh messages, the first: " + first_other + ")";
    polyvol::note(path, note);
    return counts;
}

}  // namespace

bool has_surface_extension(const std::string& path) {
    const std::string e = lower_extension(path);
    return e == ".off" || e == ".obj" || e == ".ply" || e == ".stl";
}

bool is_surface_off(const std::string& path) {
    const auto bytes = read_file_bytes(path);
    const std::string head(bytes.begin(), bytes.begin() + std::ptrdiff_t(std::min<std::size_t>(bytes.size(), 4096)));
    std::istringstream in(head);
    std::string line;
    bool keyword_seen = false;
    while (std::getline(in, line)) {
        if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
        std::istringstream words(line);
        std::vector<std::string> w;
        for (std::string s; words >> s;) w.push_back(s);
        if (w.empty()) continue;
        if (!keyword_seen && !w[0].empty() && std::isalpha(static_cast<unsigned char>(w[0][0]))) {
            if (w[0] == "TOFF") return false;
            keyword_seen = true;
            w.erase(w.begin());  // "OFF 8 6 12" on one line is allowed
            if (w.empty()) continue;
        }
        return w.size() >= 3;
    }
    throw Error("no OFF count line found", path);
}

Surface read_surface(const std::string& path) {
    if (!has_surface_extension(path))
        throw Error("not a surface file (.off .obj .ply .stl expected)", path);
    if (!std::filesystem::exists(path)) throw Error("cannot open the file: it does not exist", path);
    if (lower_extension(path) == ".ply") check_ply_header(path), detail::check_ply_body(path);
    if (lower_extension(path) == ".stl") detail::check_stl(path);
    if (lower_extension(path) == ".off") {
        check_off_counts(path);
        check_off_faces(path);
    }
    PolyMesh mesh;
    OpenMesh::IO::Options opt;
    bool ok = false;
    std::string messages;
    {
        CaptureOmerr capture;
        ok = OpenMesh::IO::read_mesh(mesh, path, opt);
        messages = capture.text();
    }
    if (!ok)
        throw Error("OpenMesh could not read the surface" + colon_then(messages), path);

    Surface s;
    s.read_counts = note_openmesh_read(path, messages);
    s.positions.reserve(mesh.n_vertices());
    for (const auto v : mesh.vertices()) {
        const auto& p = mesh.point(v);
        s.positions.push_back({p[0], p[1], p[2]});
    }
    std::vector<Index> poly;
    for (const auto f : mesh.faces()) {
        poly.clear();
        for (const auto v : mesh.fv_range(f)) poly.push_back(static_cast<Index>(v.idx()));
        detail::triangulate_from_smallest(std::span<const Index>(poly), [&](Index a, Index b, Index c) {
            s.triangles.push_back({a, b, c});
        });
    }
    if (s.triangles.empty()) throw Error("the surface has no faces", path);
    return s;
}

void write_surface(const std::string& path, std::span<const glm::dvec3> positions,
                   std::span<const std::array<Index, 3>> triangles, bool binary) {
    if (!has_surface_extension(path)) throw Error("cannot tell the surface format (.off .obj .ply .stl)", path);
    PolyMesh mesh;
    std::vector<PolyMesh::VertexHandle> vh;
    vh.reserve(positions.size());
    for (const auto& p : positions) vh.push_back(mesh.add_vertex(PolyMesh::Point(p.x, p.y, p.z)));
    std::string messages;
    {
        CaptureOmerr capture;
        for (std::size_t t = 0; t < triangles.size(); ++t) {
            for (Index v : triangles[t])
                if (v >= positions.size())
                    throw Error("triangle " + std::to_string(t) + " has vertex " + std::to_string(v) + " of " +
                                std::to_string(positions.size()), path);
            const auto f = mesh.add_face(vh[triangles[t][0]], vh[triangles[t][1]], vh[triangles[t][2]]);
            if (!f.is_valid())
                throw Error("triangle " + std::to_string(t) + " makes the surface non-manifold; OpenMesh cannot store it", path);
        }
        messages = capture.text();
    }
    // OpenMesh picks the writer by the extension, so the temporary file keeps it.
    const std::filesystem::path target(path);
    std::string tmp_name(".");
    tmp_name.append(target.stem().string()).append(".tmp-").append(std::to_string(::getpid()));
    tmp_name.append(target.extension().string());
    const auto tmp = target.parent_path() / tmp_name;
    OpenMesh::IO::Options opt;
    const std::string ext = lower_extension(path);
    if (binary && (ext == ".stl" || ext == ".ply")) opt += OpenMesh::IO::Options::Binary;  // OFF/OBJ: text only
    bool ok = false;
    {
        CaptureOmerr capture;
        ok = OpenMesh::IO::write_mesh(mesh, tmp.string(), opt, 17);
        messages = capture.text();
    }
    std::error_code ec;
    if (!ok) {
        std::filesystem::remove(tmp, ec);
        throw Error("OpenMesh could not write the surface" + colon_then(messages), path);
    }
    std::filesystem::rename(tmp, target, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        throw Error("cannot move the written surface into place: " + ec.message(), path);
    }
}

Surface boundary_surface(const Grid& grid) { return boundary_surface(std::span<const Grid>(&grid, 1)); }

Surface boundary_surface(std::span<const Grid> grids, BoundaryMerge* merge) {
    // Every grid's boundary faces over one numbering (grid g's vertices after those of 0..g-1).
    std::vector<Index> first(grids.size() + 1, 0);
    for (std::size_t g = 0; g < grids.size(); ++g) first[g + 1] = first[g] + grids[g].topology.n_vertices();
    std::vector<Index> face_offsets{0}, face_vertices;
    std::vector<char> on_boundary(first.back(), 0);
    for (std::size_t g = 0; g < grids.size(); ++g) {
        const Topology& t = grids[g].topology;
        for (Index f = 0; f < t.n_faces(); ++f) {
            if (!t.is_boundary(FaceHandle(f))) continue;
            // Half-face 2f, the stored order, is outward from the one cell on a boundary face.
            for (Index v : t.face_vertices(FaceHandle(f))) {
                face_vertices.push_back(first[g] + v);
                on_boundary[first[g] + v] = 1;
            }
            face_offsets.push_back(static_cast<Index>(face_vertices.size()));
        }
    }
    auto position = [&](Index v) -> const glm::dvec3& {
        const std::size_t g = static_cast<std::size_t>(std::upper_bound(first.begin(), first.end(), v) - first.begin()) - 1;
        return grids[g].positions[v - first[g]];
    };
    // Coincident boundary points (blocks of a multi-block, partitions that repeat their
    // interface nodes) become one, the first of them; a face then listed twice (once from
    // each side of such an interface) lies inside the union and goes.
    std::vector<Index> rep(first.back());
    std::vector<std::pair<glm::dvec3, Index>> order;  // the boundary points, by position
    for (std::size_t g = 0; g < grids.size(); ++g)
        for (Index v = first[g]; v < first[g + 1]; ++v) {
            rep[v] = v;
            if (on_boundary[v]) order.push_back({grids[g].positions[v - first[g]], v});
        }
    std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
        const glm::dvec3 &p = a.first, &q = b.first;
        return p.x != q.x ? p.x < q.x : p.y != q.y ? p.y < q.y : p.z != q.z ? p.z < q.z : a.second < b.second;
    });
    std::size_t merged = 0;
    for (std::size_t i = 1; i < order.size(); ++i)
        if (order[i].first == order[i - 1].first) rep[order[i].second] = rep[order[i - 1].second], ++merged;
    order = {};
    std::size_t n_faces = face_offsets.size() - 1;
    std::size_t interior = 0, collapsed = 0;
    if (merged) {
        // A face whose corners merged along an edge (a collapsed axis) loses the repeats, and
        // goes when fewer than three corners are left.
        std::vector<Index> offsets{0}, vertices;
        for (std::size_t f = 0; f < n_faces; ++f) {
            const std::size_t start = vertices.size();
            for (Index k = face_offsets[f]; k < face_offsets[f + 1]; ++k) {
                const Index v = rep[face_vertices[k]];
                if (vertices.size() == start || vertices.back() != v) vertices.push_back(v);
            }
            while (vertices.size() - start > 1 && vertices.back() == vertices[start]) vertices.pop_back();
            if (vertices.size() - start < 3) {
                vertices.resize(start), ++collapsed;
                continue;
            }
            offsets.push_back(static_cast<Index>(vertices.size()));
        }
        face_offsets = std::move(offsets), face_vertices = std::move(vertices);
        n_faces = face_offsets.size() - 1;
    }
    std::vector<char> keep(n_faces, 1);
    if (merged) {
        std::vector<std::vector<Index>> keys(n_faces);
        for (std::size_t f = 0; f < n_faces; ++f) {
            keys[f].assign(face_vertices.begin() + face_offsets[f], face_vertices.begin() + face_offsets[f + 1]);
            std::sort(keys[f].begin(), keys[f].end());
        }
        std::vector<std::size_t> by_key(n_faces);
        std::iota(by_key.begin(), by_key.end(), std::size_t(0));
        std::sort(by_key.begin(), by_key.end(), [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
        for (std::size_t i = 0; i < n_faces;) {
            std::size_t j = i + 1;
            while (j < n_faces && keys[by_key[j]] == keys[by_key[i]]) ++j;
            if (j - i == 2) keep[by_key[i]] = keep[by_key[i + 1]] = 0, interior += 2;
            i = j;
        }
    }
    if (merge) *merge = {merged, interior, collapsed};
    std::vector<Index> new_index(first.back(), invalid_index);
    Surface s;
    for (std::size_t f = 0; f < n_faces; ++f) {
        if (!keep[f]) continue;
        const std::span<const Index> vs(face_vertices.data() + face_offsets[f], face_offsets[f + 1] - face_offsets[f]);
        for (Index v : vs) new_index[v] = 0;
        detail::triangulate_from_smallest(vs, [&](Index a, Index b, Index c) { s.triangles.push_back({a, b, c}); });
    }
    Index next = 0;
    for (Index v = 0; v < first.back(); ++v)
        if (new_index[v] != invalid_index) {
            new_index[v] = next++;
            s.positions.push_back(position(v));
        }
    for (auto& tri : s.triangles)
        for (Index& v : tri) v = new_index[v];
    return s;
}

}  // namespace polyvol
