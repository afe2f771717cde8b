// SPDX-License-Identifier: MIT
#include "render_reference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

namespace polyvol::test {

namespace {

/// The part of a ray inside one tetrahedron, with the field's values at its ends.
struct Interval {
    double t0, t1, v0, v1;
};

/// Clips the ray o + t d to a tetrahedron; false when it misses (or grazes it).
bool clip_tet(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3 p[4], const double v[4],
              Interval& out) {
    const glm::dmat3 M(p[1] - p[0], p[2] - p[0], p[3] - p[0]);
    if (std::abs(glm::determinant(M)) < 1e-300) return false;
    const glm::dmat3 Mi = glm::inverse(M);
    const glm::dvec3 a = Mi * (o - p[0]), b = Mi * d;  // barycentrics 1..3 are a + t b
    double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
    auto clip = [&](double alpha, double beta) {  // alpha + t beta >= 0
        if (beta == 0.0) {
            if (alpha < 0.0) hi = -1.0, lo = 1.0;
            return;
        }
        const double t = -alpha / beta;
        if (beta > 0.0) lo = std::max(lo, t);
        else hi = std::min(hi, t);
    };
    clip(a.x, b.x);
    clip(a.y, b.y);
    clip(a.z, b.z);
    clip(1.0 - a.x - a.y - a.z, -(b.x + b.y + b.z));
    lo = std::max(lo, 0.0);  // the ray starts at its origin: the eye, or the orthographic eye plane
    if (!(hi > lo)) return false;
    auto value = [&](double t) {
        const glm::dvec3 l = a + t * b;
        return v[0] * (1.0 - l.x - l.y - l.z) + v[1] * l.x + v[2] * l.y + v[3] * l.z;
    };
    out = {lo, hi, value(lo), value(hi)};
    return true;
}

bool hit_triangle(const glm::dvec3& o, const glm::dvec3& d, const std::array<glm::dvec3, 3>& tri,
                  double& t, double& cosang) {
    const glm::dvec3 e1 = tri[1] - tri[0], e2 = tri[2] - tri[0];
    const glm::dvec3 pv = glm::cross(d, e2);
    const double det = glm::dot(e1, pv);
    if (std::abs(det) < 1e-300) return false;
    const glm::dvec3 tv = o - tri[0];
    const double u = glm::dot(tv, pv) / det;
    if (u < 0.0 || u > 1.0) return false;
    const glm::dvec3 qv = glm::cross(tv, e1);
    const double v = glm::dot(d, qv) / det;
    if (v < 0.0 || u + v > 1.0) return false;
    t = glm::dot(e2, qv) / det;
    const glm::dvec3 n = glm::normalize(glm::cross(e1, e2));
    cosang = std::abs(glm::dot(n, glm::normalize(d)));
    return t > 0.0;
}

struct RayResult {
    glm::dvec3 color{0.0};
    double transmittance = 1.0;
    double xray = 0.0;
};

/// The ray o + t d for t >= t_start (where it meets the camera's near plane).
RayResult march(const ReferenceScene& scene, const glm::dvec3& o, const glm::dvec3& d, double t_start,
                const TransferFunction* tf, const XrayRamp* ramp, const ReferenceOptions& opt,
                double step) {
    RayResult r;
    // Per grid: the intervals of the ray inside each of its tetrahedra.
    std::vector<std::vector<Interval>> hits(scene.grids.size());
    double t_min = std::numeric_limits<double>::infinity(), t_max = -t_min;
    for (std::size_t g = 0; g < scene.grids.size(); ++g) {
        const Grid& grid = *scene.grids[g].grid;
        const auto& vals = scene.grids[g].values;
        for (Index c = 0; c < grid.topology.n_cells(); ++c) {
            const auto cv = grid.topology.cell_vertices(CellHandle(c));
            const glm::dvec3 p[4] = {grid.positions[cv[0]], grid.positions[cv[1]], grid.positions[cv[2]],
                                     grid.positions[cv[3]]};
            const double v[4] = {vals[cv[0]], vals[cv[1]], vals[cv[2]], vals[cv[3]]};
            Interval iv;
            if (clip_tet(o, d, p, v, iv) && iv.t1 > t_start) {
                if (iv.t0 < t_start) {  // the ray starts inside this tetrahedron
                    iv.v0 += (iv.v1 - iv.v0) * (t_start - iv.t0) / (iv.t1 - iv.t0);
                    iv.t0 = t_start;
                }
                hits[g].push_back(iv);
                t_min = std::min(t_min, iv.t0);
                t_max = std::max(t_max, iv.t1);
            }
        }
        std::sort(hits[g].begin(), hits[g].end(), [](const Interval& a, const Interval& b) { return a.t0 < b.t0; });
    }
    double t_wall = std::numeric_limits<double>::infinity(), wall_cos = 1.0;
    glm::dvec3 wall_rgb(0.0);
    for (std::size_t i = 0; i < scene.opaque.size(); ++i) {
        double t, c;
        if (hit_triangle(o, d, scene.opaque[i], t, c) && t >= t_start && t < t_wall) t_wall = t, wall_cos = c, wall_rgb = scene.opaque_rgb[i];
    }
    const double t_end = std::min(t_max, t_wall);
    if (t_end > t_min) {
        const int n = std::max(1, static_cast<int>(std::ceil((t_end - t_min) / step)));
        const double h = (t_end - t_min) / n;
        std::vector<std::size_t> cursor(scene.grids.size(), 0);
        std::vector<double> vals;
        std::vector<int> prio;
        for (int i = 0; i < n; ++i) {
            const double t = t_min + (i + 0.5) * h;
            vals.clear();
            prio.clear();
            for (std::size_t g = 0; g < scene.grids.size(); ++g) {
                auto& hv = hits[g];
                std::size_t& k = cursor[g];
                while (k < hv.size() && hv[k].t1 < t) ++k;
                for (std::size_t j = k; j < hv.size() && hv[j].t0 <= t; ++j) {
                    if (hv[j].t1 >= t) {
                        const double u = (t - hv[j].t0) / (hv[j].t1 - hv[j].t0);
                        vals.push_back(hv[j].v0 + (hv[j].v1 - hv[j].v0) * u);
                        prio.push_back(scene.grids[g].priority);
                        break;
                    }
                }
            }
            if (vals.empty()) continue;
            double s = 0.0;
            if (opt.overlap == OverlapRule::average) {
                for (double v : vals) s += v;
                s /= static_cast<double>(vals.size());
            } else if (opt.overlap == OverlapRule::priority) {
                std::size_t best = 0;
                for (std::size_t j = 1; j < vals.size(); ++j)
                    if (prio[j] > prio[best]) best = j;
                s = vals[best];
            }
            if (ramp) {
                if (opt.overlap == OverlapRule::sum) {
                    for (double v : vals) r.xray += ramp->at(v) * h;
                } else {
                    r.xray += ramp->at(s) * h;
                }
                continue;
            }
            double sigma = 0.0;
            glm::dvec3 emit(0.0);
            if (opt.overlap == OverlapRule::sum) {
                for (double v : vals) {
                    const double sg = tf->extinction_at(v);
                    sigma += sg;
                    emit += sg * tf->rgb_at(v);
                }
            } else {
                sigma = tf->extinction_at(s);
                emit = sigma * tf->rgb_at(s);
            }
            if (sigma <= 0.0) continue;
            const double a = -std::expm1(-sigma * h);
            r.color += r.transmittance * a * (emit / sigma);
            r.transmittance *= 1.0 - a;
        }
    }
    if (t_wall < std::numeric_limits<double>::infinity()) {
        if (!ramp) r.color += r.transmittance * (0.25 + 0.75 * wall_cos) * wall_rgb;
        r.transmittance = 0.0;
    }
    return r;
}

double scene_extent(const ReferenceScene& scene) {
    Bounds b;
    bool first = true;
    for (const auto& g : scene.grids) {
        const Bounds gb = g.grid->bounds();
        if (first) b = gb, first = false;
        b.min = glm::min(b.min, gb.min);
        b.max = glm::max(b.max, gb.max);
    }
    return glm::length(b.max - b.min);
}

template <class Out>
void for_each_ray(const Camera& camera, Out&& out) {
    const CameraFrame f = camera_frame(camera);
    for (int y = 0; y < camera.height; ++y)
        for (int x = 0; x < camera.width; ++x) {
            glm::dvec3 o, d;
            f.ray(x + 0.5, y + 0.5, o, d);
            out(x, y, o, d, f.near_ray_offset(d));
        }
}

}  // namespace

Image reference_render(const ReferenceScene& scene, const Camera& camera, const TransferFunction& tf,
                       const ReferenceOptions& options) {
    Image im;
    im.resize(camera.width, camera.height);
    const double step = scene_extent(scene) / options.steps;
    for_each_ray(camera, [&](int x, int y, const glm::dvec3& o, const glm::dvec3& d, double t_start) {
        const RayResult r = march(scene, o, d, t_start, &tf, nullptr, options, step);
        const glm::dvec3 c = r.color + r.transmittance * options.background;
        float* p = im.pixel(x, y);
        p[0] = static_cast<float>(c.x), p[1] = static_cast<float>(c.y), p[2] = static_cast<float>(c.z);
        p[3] = static_cast<float>(1.0 - r.transmittance);
    });
    return im;
}

XrayImage reference_xray(const ReferenceScene& scene, const Camera& camera, const XrayRamp& ramp,
                         const ReferenceOptions& options) {
    XrayImage im;
    im.resize(camera.width, camera.height);
    const double step = scene_extent(scene) / options.steps;
    for_each_ray(camera, [&](int x, int y, const glm::dvec3& o, const glm::dvec3& d, double t_start) {
        im.value[static_cast<std::size_t>(y) * im.width + x] =
            static_cast<float>(march(scene, o, d, t_start, nullptr, &ramp, options, step).xray);
    });
    return im;
}

Grid make_block(std::array<Index, 3> dims, glm::dvec3 lo, glm::dvec3 hi, double jitter,
                const std::function<double(const glm::dvec3&)>& f, std::vector<std::int32_t> iblank) {
    std::vector<glm::dvec3> pos;
    const glm::dvec3 cell = (hi - lo) / glm::dvec3(dims[0] - 1, dims[1] - 1, dims[2] - 1);
    std::uint32_t seed = 12345;
    auto rnd = [&] {
        seed = seed * 1664525u + 1013904223u;
        return (seed >> 8) / double(1 << 24) - 0.5;
    };
    for (Index k = 0; k < dims[2]; ++k)
        for (Index j = 0; j < dims[1]; ++j)
            for (Index i = 0; i < dims[0]; ++i) {
                glm::dvec3 p = lo + cell * glm::dvec3(i, j, k);
                const bool interior = i > 0 && j > 0 && k > 0 && i + 1 < dims[0] && j + 1 < dims[1] && k + 1 < dims[2];
                const glm::dvec3 r{rnd(), rnd(), rnd()};
                if (interior) p += jitter * cell * r;
                pos.push_back(p);
            }
    std::vector<double> values;
    for (const auto& p : pos) values.push_back(f(p));
    Grid g = make_curvilinear_grid("block", dims, std::move(pos), std::move(iblank));
    g.vertex_properties.add("density", std::move(values));
    return g;
}

std::vector<std::array<glm::dvec3, 3>> block_face_triangles(const Grid& block, int axis, Index index) {
    std::vector<std::array<glm::dvec3, 3>> out;
    const Topology& t = block.topology;
    const Index ni = block.dims[0], nj = block.dims[1];
    for (Index f = 0; f < t.n_faces(); ++f) {
        if (!t.is_boundary(FaceHandle(f))) continue;
        const auto fv = t.face_vertices(FaceHandle(f));
        bool on = true;
        for (Index v : fv) {
            const Index c[3] = {v % ni, (v / ni) % nj, v / (ni * nj)};
            if (c[axis] != index) on = false;
        }
        if (!on) continue;
        for (std::size_t i = 1; i + 1 < fv.size(); ++i)
            out.push_back({block.positions[fv[0]], block.positions[fv[i]], block.positions[fv[i + 1]]});
    }
    return out;
}

}  // namespace polyvol::test
