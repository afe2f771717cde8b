// SPDX-License-Identifier: MIT
// TetGen through the polyvol-tetgen helper: request, run (posix_spawn + waitpid with a
// deadline), response. Nothing here links TetGen.
#include "polyvol/convert/tetgen.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <thread>

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "polyvol/convert/file_io.hpp"

extern char** environ;

namespace polyvol {

namespace wire = tetgen_wire;

namespace {

std::string fixed_number(double v) {
    char buf[400];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
    return std::string(buf, r.ptr);
}

void check_value(double v, const char* what) {
    if (!std::isfinite(v) || v < 0.0)
        throw Error(std::string("TetGen option ") + what + " must be finite and not negative, not " +
                    std::to_string(v));
}

bool is_executable(const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

/// Removes a directory tree when it goes out of scope.
struct TempDir {
    std::filesystem::path path;
    TempDir() {
        std::string pattern = (std::filesystem::temp_directory_path() / "polyvol-tetgen-XXXXXX").string();
        if (!::mkdtemp(pattern.data()))
            throw Error(std::string("cannot create a temporary directory for TetGen: ") + std::strerror(errno), pattern);
        path = pattern;
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
};

/// The last few lines of the helper's messages, for an error.
std::string log_tail(const std::filesystem::path& log) {
    std::vector<std::uint8_t> bytes;
    try {
        bytes = read_file_bytes(log.string());
    } catch (const Error&) {
        return {};
    }
    std::string s(bytes.begin(), bytes.end());
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    if (s.size() > 1500) s = "..." + s.substr(s.size() - 1500);
    return s.empty() ? std::string() : "; helper output: " + s;
}

std::string seconds_text(double s) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", s);
    return buf;
}

double signed_volume(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c, const glm::dvec3& d) {
    return glm::dot(glm::cross(b - a, c - a), d - a) / 6.0;
}

/// TetGen 1.5 leaves the attributes of the points it adds at 0: give every vertex of `refined`
/// from `first` on the values of `mesh` interpolated linearly (barycentric) at its place.
/// Tetrahedra are found through a uniform grid of buckets over their bounding boxes.
void interpolate_added_points(const Grid& mesh, std::size_t first, Grid& refined) {
    if (refined.n_vertices() <= first) return;
    const Bounds b = mesh.bounds();
    const Index n_tets = mesh.topology.n_cells();
    const int n = std::max(1, int(std::cbrt(double(n_tets) / 2.0)));
    const glm::dvec3 size = glm::max(b.max - b.min, glm::dvec3(1e-300));
    auto bucket_of = [&](const glm::dvec3& p) {
        glm::ivec3 c = glm::ivec3(glm::floor((p - b.min) / size * double(n)));
        return glm::clamp(c, glm::ivec3(0), glm::ivec3(n - 1));
    };
    auto flat = [&](glm::ivec3 c) { return std::size_t(c.x) + std::size_t(n) * (std::size_t(c.y) + std::size_t(n) * std::size_t(c.z)); };
    const std::size_t n_buckets = std::size_t(n) * std::size_t(n) * std::size_t(n);
    std::vector<Index> start(n_buckets + 1, 0), entries;
    auto for_each_bucket = [&](Index t, auto&& f) {
        const auto v = mesh.topology.cell_vertices(CellHandle(t));
        glm::dvec3 lo = mesh.positions[v[0]], hi = lo;
        for (int k = 1; k < 4; ++k) lo = glm::min(lo, mesh.positions[v[k]]), hi = glm::max(hi, mesh.positions[v[k]]);
        const glm::ivec3 a = bucket_of(lo), z = bucket_of(hi);
        for (int k = a.z; k <= z.z; ++k)
            for (int j = a.y; j <= z.y; ++j)
                for (int i = a.x; i <= z.x; ++i) f(flat({i, j, k}));
    };
    for (Index t = 0; t < n_tets; ++t) for_each_bucket(t, [&](std::size_t f) { ++start[f + 1]; });
    for (std::size_t f = 0; f < n_buckets; ++f) start[f + 1] += start[f];
    entries.resize(start[n_buckets]);
    std::vector<Index> cursor(start.begin(), start.end() - 1);
    for (Index t = 0; t < n_tets; ++t) for_each_bucket(t, [&](std::size_t f) { entries[cursor[f]++] = t; });
    auto bucket_range = [&](std::size_t f) { return std::pair<Index, Index>(start[f], start[f + 1]); };
    std::vector<std::vector<double>*> out;
    std::vector<const std::vector<double>*> in;
    for (const auto& name : mesh.vertex_properties.names()) {
        in.push_back(&mesh.vertex_properties.get<double>(name));
        out.push_back(refined.vertex_properties.find<double>(name));
    }
    for (std::size_t p = first; p < refined.n_vertices(); ++p) {
        const glm::dvec3 q = refined.positions[p];
        double best = -1e300;
        Index best_tet = invalid_index;
        double w[4] = {0, 0, 0, 0}, best_w[4] = {0, 0, 0, 0};
        const auto [begin, end] = bucket_range(flat(bucket_of(q)));
        for (Index e = begin; e < end; ++e) {
            const auto v = mesh.topology.cell_vertices(CellHandle(entries[e]));
            const glm::dvec3 &a = mesh.positions[v[0]], &b1 = mesh.positions[v[1]], &c = mesh.positions[v[2]],
                             &d = mesh.positions[v[3]];
            const double vol = signed_volume(a, b1, c, d);
            if (vol <= 0.0) continue;
            w[0] = signed_volume(q, b1, c, d) / vol;
            w[1] = signed_volume(a, q, c, d) / vol;
            w[2] = signed_volume(a, b1, q, d) / vol;
            w[3] = 1.0 - w[0] - w[1] - w[2];
            const double worst = std::min({w[0], w[1], w[2], w[3]});
            if (worst > best) {
                best = worst;
                best_tet = entries[e];
                std::copy(w, w + 4, best_w);
                if (worst >= 0.0) break;
            }
        }
        if (best_tet == invalid_index) continue;  // not reached: every point lies in the hull
        const auto v = mesh.topology.cell_vertices(CellHandle(best_tet));
        for (std::size_t f = 0; f < in.size(); ++f) {
            if (!out[f]) continue;
            double value = 0.0;
            for (int k = 0; k < 4; ++k) value += best_w[k] * (*in[f])[v[k]];
            (*out[f])[p] = value;
        }
    }
}

}  // namespace

std::string tetgen_switches(const TetgenOptions& o, bool surface) {
    check_value(o.max_radius_edge, "max_radius_edge");
    check_value(o.min_dihedral_degrees, "min_dihedral_degrees");
    check_value(o.max_volume, "max_volume");
    check_value(o.time_limit_seconds, "time_limit_seconds");
    if (o.max_radius_edge > 0.0 && o.max_radius_edge <= 1.0)
        throw Error("TetGen radius-edge bound must be above 1 (TetGen would not end), not " +
                    fixed_number(o.max_radius_edge));
    if (o.min_dihedral_degrees > 0.0 && o.max_radius_edge == 0.0)
        throw Error("TetGen minimum dihedral angle needs a radius-edge bound (quality meshing)");
    if (o.min_dihedral_degrees >= 70.0)
        throw Error("TetGen minimum dihedral angle must be below 70 degrees, not " +
                    fixed_number(o.min_dihedral_degrees));
    if (!surface && (o.max_radius_edge > 0.0 || o.max_volume > 0.0))
        throw Error("quality and volume bounds need a closed surface: TetGen 1.5 given them with a bare point "
                    "set removes every tetrahedron (or aborts); delaunay_tetrahedralize() refines inside the "
                    "convex hull in a second pass instead");
    std::string s;
    if (surface) s += 'p';
    s += 'z';
    if (o.quiet) s += 'Q';
    if (o.max_radius_edge > 0.0) {
        s += 'q' + fixed_number(o.max_radius_edge);
        if (o.min_dihedral_degrees > 0.0) s += '/' + fixed_number(o.min_dihedral_degrees);
    }
    if (o.max_volume > 0.0) s += 'a' + fixed_number(o.max_volume);
    return s;
}

std::string find_tetgen_helper(const TetgenOptions& options) {
    if (!options.helper.empty()) {
        if (!is_executable(options.helper))
            throw Error("the TetGen helper given is not an executable file", options.helper);
        return options.helper;
    }
    if (const char* env = std::getenv("POLYVOL_TETGEN"); env && *env) {
        if (!is_executable(env))
            throw Error(std::string("POLYVOL_TETGEN names no executable file: ") + env +
                        " (point it at polyvol-tetgen, or unset it)");
        return env;
    }
    std::vector<std::string> tried;
    std::error_code ec;
    const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const std::string beside = (self.parent_path() / "polyvol-tetgen").string();
        if (is_executable(beside)) return beside;
        tried.push_back(beside);
    }
#ifdef POLYVOL_TETGEN_BUILD_PATH
    if (is_executable(POLYVOL_TETGEN_BUILD_PATH)) return POLYVOL_TETGEN_BUILD_PATH;
    tried.push_back(POLYVOL_TETGEN_BUILD_PATH);
#endif
    std::string where;
    for (const auto& t : tried) where += (where.empty() ? "" : ", ") + t;
    throw Error("the TetGen helper polyvol-tetgen was not found (looked at " + where +
                "); build it with -DPOLYVOL_WITH_TETGEN=ON or set POLYVOL_TETGEN to its path");
}

wire::Message make_delaunay_request(std::span<const glm::dvec3> points, std::span<const PointScalars> values,
                                    const TetgenOptions& options) {
    if (points.size() < 4)
        throw Error("Delaunay tetrahedralization needs at least 4 points, not " + std::to_string(points.size()));
    if (points.size() > 0x7fffffffu) throw Error("too many points for TetGen: " + std::to_string(points.size()));
    for (const auto& v : values)
        if (v.values.size() != points.size())
            throw Error("point values '" + v.name + "' have " + std::to_string(v.values.size()) + " entries for " +
                        std::to_string(points.size()) + " points");
    for (std::size_t i = 0; i < points.size(); ++i)
        if (!std::isfinite(points[i].x) || !std::isfinite(points[i].y) || !std::isfinite(points[i].z))
            throw Error("point " + std::to_string(i) + " has a non-finite coordinate");
    // TetGen 1.5 fails an assertion when the bounding box is flat: say so first.
    glm::dvec3 low = points[0], high = points[0];
    for (const auto& p : points) low = glm::min(low, p), high = glm::max(high, p);
    for (int a = 0; a < 3; ++a)
        if (low[a] == high[a])
            throw Error(std::string("all ") + std::to_string(points.size()) + " points are coplanar (" + "xyz"[a] +
                        " = " + std::to_string(low[a]) + "); a Delaunay tetrahedralization needs a volume");
    // TetGen drops repeated points silently and leaves them out of every tetrahedron; their
    // values would be lost, so say so instead.
    std::vector<std::uint32_t> order(points.size());
    std::iota(order.begin(), order.end(), 0u);
    auto less = [&](std::uint32_t a, std::uint32_t b) {
        const auto &p = points[a], &q = points[b];
        return p.x != q.x ? p.x < q.x : p.y != q.y ? p.y < q.y : p.z < q.z;
    };
    std::sort(order.begin(), order.end(), less);
    for (std::size_t i = 1; i < order.size(); ++i)
        if (points[order[i - 1]] == points[order[i]]) {
            const auto a = std::min(order[i - 1], order[i]), b = std::max(order[i - 1], order[i]);
            const auto& p = points[a];
            throw Error("points " + std::to_string(a) + " and " + std::to_string(b) + " are equal (" +
                        std::to_string(p.x) + ", " + std::to_string(p.y) + ", " + std::to_string(p.z) +
                        "); remove repeated points before tetrahedralizing (polyvol tetrahedralize --merge-points keeps the first of each)");
        }

    wire::Message m;
    m.kind = wire::Kind::request;
    m.switches = tetgen_switches(options, false);
    m.points.reserve(3 * points.size());
    for (const auto& p : points) m.points.insert(m.points.end(), {p.x, p.y, p.z});
    m.n_attributes = static_cast<std::uint32_t>(values.size());
    m.attributes.resize(points.size() * values.size());
    for (std::size_t a = 0; a < values.size(); ++a)
        for (std::size_t i = 0; i < points.size(); ++i) m.attributes[i * values.size() + a] = values[a].values[i];
    m.corners = 0;
    return m;
}

wire::Message make_surface_request(const Surface& surface, const TetgenOptions& options) {
    if (surface.triangles.size() < 4 || surface.positions.size() < 4)
        throw Error("a closed surface needs at least 4 points and 4 triangles, not " +
                    std::to_string(surface.positions.size()) + " and " + std::to_string(surface.triangles.size()));
    if (surface.positions.size() > 0x7fffffffu || surface.triangles.size() > 0x7fffffffu)
        throw Error("surface too large for TetGen");
    wire::Message m;
    m.kind = wire::Kind::request;
    m.switches = tetgen_switches(options, true);
    m.points.reserve(3 * surface.positions.size());
    for (const auto& p : surface.positions) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw Error("surface point " + std::to_string(m.n_points()) + " has a non-finite coordinate");
        m.points.insert(m.points.end(), {p.x, p.y, p.z});
    }
    m.corners = 3;
    m.cells.reserve(3 * surface.triangles.size());
    for (std::size_t t = 0; t < surface.triangles.size(); ++t)
        for (Index v : surface.triangles[t]) {
            if (v >= surface.positions.size())
                throw Error("surface triangle " + std::to_string(t) + " has vertex " + std::to_string(v) +
                            " of " + std::to_string(surface.positions.size()));
            m.cells.push_back(static_cast<std::int32_t>(v));
        }
    return m;
}

wire::Message run_tetgen_helper(const wire::Message& request, const TetgenOptions& options) {
    // Check the switches (and the time limit) before anything is spawned.
    check_value(options.time_limit_seconds, "time_limit_seconds");
    const std::string helper = find_tetgen_helper(options);
    TempDir dir;
    const auto request_path = dir.path / "request.pvtg";
    const auto response_path = dir.path / "response.pvtg";
    const auto log_path = dir.path / "helper.log";
    {
        const auto bytes = wire::encode(request);
        std::FILE* f = std::fopen(request_path.c_str(), "wb");
        if (!f) throw Error(std::string("cannot write the TetGen request: ") + std::strerror(errno), request_path.string());
        const bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
        if (std::fclose(f) != 0 || !ok) throw Error("cannot write the TetGen request", request_path.string());
    }

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    std::string arg0 = helper, arg1 = request_path.string(), arg2 = response_path.string();
    char* argv[] = {arg0.data(), arg1.data(), arg2.data(), nullptr};
    pid_t pid = 0;
    const auto start = std::chrono::steady_clock::now();
    const int rc = posix_spawn(&pid, helper.c_str(), &actions, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw Error(std::string("cannot start the TetGen helper: ") + std::strerror(rc), helper);

    const bool limited = options.time_limit_seconds > 0.0;
    const auto deadline = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                      std::chrono::duration<double>(options.time_limit_seconds));
    int status = 0;
    auto pause = std::chrono::microseconds(500);
    for (;;) {
        const pid_t w = ::waitpid(pid, &status, WNOHANG);
        if (w == pid) break;
        if (w < 0 && errno != EINTR) throw Error(std::string("waiting for the TetGen helper: ") + std::strerror(errno), helper);
        if (limited && std::chrono::steady_clock::now() >= deadline) {
            ::kill(pid, SIGKILL);
            while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
            }
            throw Error("TetGen took longer than the time limit of " + seconds_text(options.time_limit_seconds) +
                        " s and was stopped; raise the limit (--time-limit) or simplify the input");
        }
        std::this_thread::sleep_for(pause);
        pause = std::min(pause * 2, std::chrono::microseconds(20000));
    }
    if (WIFSIGNALED(status)) {
        const int sig = WTERMSIG(status);
        // TetGen 1.5 asserts or crashes on some degenerate inputs instead of throwing.
        const char* hint = sig == SIGABRT || sig == SIGSEGV || sig == SIGFPE
                               ? "; TetGen crashed, which it does on degenerate input (coplanar or nearly "
                                 "coplanar points, a self-intersecting or non-closed surface)"
                               : "";
        throw Error("the TetGen helper was killed by signal " + std::to_string(sig) + " (" + strsignal(sig) + ")" +
                    hint + log_tail(log_path));
    }
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (code != wire::exit_code::ok)
        throw Error("TetGen failed: " + wire::exit_code_meaning(code) + " (helper exit code " + std::to_string(code) +
                    ")" + log_tail(log_path));

    std::vector<std::uint8_t> bytes;
    try {
        bytes = read_file_bytes(response_path.string());
    } catch (const Error&) {
        throw Error("the TetGen helper exited normally but wrote no response" + log_tail(log_path), helper);
    }
    try {
        wire::Message response = wire::decode(bytes);
        if (response.kind != wire::Kind::response || response.corners != 4)
            throw wire::FormatError("not a tetrahedral response", 8);
        return response;
    } catch (const wire::FormatError& e) {
        throw Error(std::string("malformed response from the TetGen helper: ") + e.what(), helper);
    }
}

Grid grid_from_tetgen_response(const wire::Message& r, std::string name, std::span<const std::string> value_names) {
    if (r.kind != wire::Kind::response || r.corners != 4)
        throw Error("TetGen response for '" + name + "' carries no tetrahedra");
    if (r.n_attributes != value_names.size())
        throw Error("TetGen response for '" + name + "' has " + std::to_string(r.n_attributes) +
                    " values per point, expected " + std::to_string(value_names.size()));
    if (r.n_cells() == 0)
        throw Error("TetGen made no tetrahedra for '" + name + "' (are the points coplanar?)");
    const std::size_t n = r.n_points();
    std::vector<glm::dvec3> positions(n);
    for (std::size_t i = 0; i < n; ++i) positions[i] = {r.points[3 * i], r.points[3 * i + 1], r.points[3 * i + 2]};
    std::vector<Index> tets(r.cells.size());
    for (std::size_t t = 0; t < r.n_cells(); ++t) {
        Index* v = tets.data() + 4 * t;
        for (int c = 0; c < 4; ++c) v[c] = static_cast<Index>(r.cells[4 * t + std::size_t(c)]);
        if (signed_volume(positions[v[0]], positions[v[1]], positions[v[2]], positions[v[3]]) < 0.0)
            std::swap(v[1], v[2]);
    }
    CellArrays cells;
    cells.type.assign(r.n_cells(), CellType::tetrahedron);
    cells.vertices = RaggedArray::uniform(4, std::move(tets));
    Grid g(std::move(name), std::move(positions), std::move(cells));
    for (std::size_t a = 0; a < value_names.size(); ++a) {
        std::vector<double> values(n);
        for (std::size_t i = 0; i < n; ++i) values[i] = r.attributes[i * value_names.size() + a];
        g.vertex_properties.add(value_names[a], std::move(values));
    }
    return g;
}

Grid delaunay_tetrahedralize(std::span<const glm::dvec3> points, std::span<const PointScalars> values,
                             const TetgenOptions& options, std::string name) {
    const auto start = std::chrono::steady_clock::now();
    std::vector<std::string> names;
    for (const auto& v : values) names.push_back(v.name);
    TetgenOptions plain = options;
    plain.max_radius_edge = plain.min_dihedral_degrees = plain.max_volume = 0.0;
    auto request = make_delaunay_request(points, values, plain);
    Grid delaunay = grid_from_tetgen_response(run_tetgen_helper(request, plain), name, names);
    if (options.max_radius_edge == 0.0 && options.max_volume == 0.0) return delaunay;

    // TetGen refines only inside a closed surface: the second pass meshes the convex hull
    // (the boundary of the first) with every point inside it, under the bounds.
    TetgenOptions refine = options;
    if (options.time_limit_seconds > 0.0) {
        const double used = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (used >= options.time_limit_seconds)
            throw Error("TetGen took longer than the time limit of " + seconds_text(options.time_limit_seconds) +
                        " s and was stopped; raise the limit (--time-limit) or simplify the input");
        refine.time_limit_seconds = options.time_limit_seconds - used;
    }
    request.switches = tetgen_switches(refine, true);
    request.corners = 3;
    request.cells.clear();
    const Topology& t = delaunay.topology;
    for (Index f = 0; f < t.n_faces(); ++f)
        if (t.is_boundary(FaceHandle(f)))
            for (Index v : t.face_vertices(FaceHandle(f))) request.cells.push_back(static_cast<std::int32_t>(v));
    Grid refined = grid_from_tetgen_response(run_tetgen_helper(request, refine), std::move(name), names);
    if (!names.empty()) interpolate_added_points(delaunay, points.size(), refined);
    return refined;
}

Grid tetrahedralize_surface(const Surface& surface, const TetgenOptions& options, std::string name) {
    const auto response = run_tetgen_helper(make_surface_request(surface, options), options);
    return grid_from_tetgen_response(response, std::move(name), {});
}

}  // namespace polyvol
