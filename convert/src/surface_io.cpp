// SPDX-License-Identifier: MIT
// Triangle surfaces through OpenMesh, and the boundary surface of a grid.
#include "polyvol/convert/surface_io.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>
#include <glm/geometric.hpp>

#include "polyvol/convert/file_io.hpp"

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

/// Rows of a polygon split into triangles from its smallest index (quads along the diagonal
/// through it), keeping the polygon's orientation.
/// ": messages", or nothing. (Not `": " + s`: GCC 12 warns falsely, -Wrestrict.)
std::string colon_then(const std::string& messages) {
    std::string s;
    if (!messages.empty()) s.append(": ").append(messages);
    return s;
}

template <class Out>
void triangulate_from_smallest(std::span<const Index> poly, Out&& out) {
    const std::size_t n = poly.size();
    const std::size_t s = static_cast<std::size_t>(std::min_element(poly.begin(), poly.end()) - poly.begin());
    for (std::size_t i = 1; i + 1 < n; ++i) out(poly[s], poly[(s + i) % n], poly[(s + i + 1) % n]);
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
        triangulate_from_smallest(std::span<const Index>(poly), [&](Index a, Index b, Index c) {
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
        triangulate_from_smallest(vs, [&](Index a, Index b, Index c) { triangles.push_back({a, b, c}); });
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
