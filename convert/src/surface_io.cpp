// SPDX-License-Identifier: MIT
// Triangle surfaces through OpenMesh, and the boundary surface of a grid.
#include "polyvol/convert/surface_io.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <glm/geometric.hpp>

#include "polyvol/convert/file_io.hpp"

#include "byte_buffer.hpp"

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
    if (lower_extension(path) == ".ply") check_ply_header(path);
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
    if (messages.find("complex") != std::string::npos)
        throw Error("the surface is not a manifold; OpenMesh dropped faces: " + messages, path);

    Surface s;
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

Surface boundary_surface(const Grid& grid) {
    const Topology& t = grid.topology;
    std::vector<Index> new_index(t.n_vertices(), invalid_index);
    std::vector<std::array<Index, 3>> triangles;
    for (Index f = 0; f < t.n_faces(); ++f) {
        if (!t.is_boundary(FaceHandle(f))) continue;
        // Half-face 2f, the stored order, is outward from the one cell on a boundary face.
        const auto vs = t.face_vertices(FaceHandle(f));
        for (Index v : vs) new_index[v] = 0;
        detail::triangulate_from_smallest(vs, [&](Index a, Index b, Index c) { triangles.push_back({a, b, c}); });
    }
    Surface s;
    Index next = 0;
    for (Index v = 0; v < t.n_vertices(); ++v)
        if (new_index[v] != invalid_index) {
            new_index[v] = next++;
            s.positions.push_back(grid.positions[v]);
        }
    for (auto& tri : triangles)
        for (Index& v : tri) v = new_index[v];
    s.triangles = std::move(triangles);
    return s;
}

}  // namespace polyvol
