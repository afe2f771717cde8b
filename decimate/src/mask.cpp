// SPDX-License-Identifier: MIT
#include "polyvol/decimate/mask.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/parallel_sort.h>

namespace polyvol {

namespace {

constexpr std::size_t grain = 8192;

/// Sum of the flags; integer sums, so the same on any thread count or split.
std::size_t count_active(const std::vector<std::uint8_t>& flags) {
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, flags.size(), 65536), std::size_t(0),
        [&](const tbb::blocked_range<std::size_t>& r, std::size_t n) {
            for (std::size_t i = r.begin(); i < r.end(); ++i) n += flags[i];
            return n;
        },
        [](std::size_t a, std::size_t b) { return a + b; });
}

bool in_any(std::span<const ImportanceRegion> regions, const glm::dvec3& p) {
    for (const auto& r : regions)
        if (r.contains(p)) return true;
    return false;
}

std::vector<double> parse_numbers(std::string_view text, std::string_view whole) {
    std::vector<double> out;
    std::string s(text);
    const char* p = s.c_str();
    while (true) {
        char* end = nullptr;
        errno = 0;
        const double v = std::strtod(p, &end);
        if (end == p || errno == ERANGE || !std::isfinite(v))
            throw Error("importance region '" + std::string(whole) + "': '" + s + "' is not a list of numbers");
        out.push_back(v);
        p = end;
        if (*p == '\0') break;
        if (*p != ',')
            throw Error("importance region '" + std::string(whole) + "': numbers must be separated by commas");
        ++p;
    }
    return out;
}

}  // namespace

double Mask::decimation() const {
    return face_active.empty() ? 0.0 : 1.0 - double(faces_kept) / double(face_active.size());
}

double Mask::vertex_decimation() const {
    return vertex_active.empty() ? 0.0 : 1.0 - double(vertices_kept) / double(vertex_active.size());
}

ImportanceRegion ImportanceRegion::box(glm::dvec3 lo, glm::dvec3 hi, std::string grid) {
    ImportanceRegion r;
    r.kind = Kind::box;
    r.min = lo;
    r.max = hi;
    r.grid = std::move(grid);
    return r;
}

ImportanceRegion ImportanceRegion::sphere(glm::dvec3 centre, double radius, std::string grid) {
    ImportanceRegion r;
    r.kind = Kind::sphere;
    r.min = centre;
    r.max = centre;
    r.radius = radius;
    r.grid = std::move(grid);
    return r;
}

bool ImportanceRegion::contains(const glm::dvec3& p) const {
    if (kind == Kind::sphere) {
        const glm::dvec3 d = p - min;
        return glm::dot(d, d) <= radius * radius;
    }
    return p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y && p.z >= min.z && p.z <= max.z;
}

ImportanceRegion parse_region(std::string_view text) {
    std::string grid;
    std::string_view rest = text;
    if (!rest.starts_with("box:") && !rest.starts_with("sphere:")) {
        const auto at = rest.rfind('@');
        if (at == std::string_view::npos)
            throw Error("importance region '" + std::string(text) +
                        "': expected box:x0,y0,z0,x1,y1,z1 or sphere:cx,cy,cz,r, optionally GRID@ before");
        grid = std::string(rest.substr(0, at));
        rest = rest.substr(at + 1);
        if (grid.empty()) throw Error("importance region '" + std::string(text) + "': empty grid name before '@'");
    }
    if (rest.starts_with("box:")) {
        const auto v = parse_numbers(rest.substr(4), text);
        if (v.size() != 6)
            throw Error("importance region '" + std::string(text) + "': a box takes 6 numbers, got " +
                        std::to_string(v.size()));
        if (v[0] > v[3] || v[1] > v[4] || v[2] > v[5])
            throw Error("importance region '" + std::string(text) +
                        "': the box's first corner must not exceed its second in x, y or z");
        return ImportanceRegion::box({v[0], v[1], v[2]}, {v[3], v[4], v[5]}, grid);
    }
    if (rest.starts_with("sphere:")) {
        const auto v = parse_numbers(rest.substr(7), text);
        if (v.size() != 4)
            throw Error("importance region '" + std::string(text) + "': a sphere takes 4 numbers, got " +
                        std::to_string(v.size()));
        if (v[3] < 0.0) throw Error("importance region '" + std::string(text) + "': negative radius");
        return ImportanceRegion::sphere({v[0], v[1], v[2]}, v[3], grid);
    }
    throw Error("importance region '" + std::string(text) + "': the kind must be box: or sphere:");
}

std::vector<ImportanceRegion> regions_for(std::span<const ImportanceRegion> keep, std::string_view grid_name) {
    std::vector<ImportanceRegion> out;
    for (const auto& r : keep)
        if (r.grid.empty() || r.grid == grid_name) out.push_back(r);
    return out;
}

void apply_face_rule(const Topology& t, Mask& mask) {
    const RaggedArray& fv = t.face_vertex_array();
    const std::size_t nf = t.n_faces();
    mask.face_active.assign(nf, 0);
    const std::uint8_t* active = mask.vertex_active.data();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nf, grain), [&](const tbb::blocked_range<std::size_t>& r) {
        if (fv.is_uniform()) {  // pure tetrahedral or hexahedral meshes: no offsets
            const std::size_t stride = nf ? fv.values().size() / nf : 0;
            const Index* v = fv.values().data() + r.begin() * stride;
            for (std::size_t f = r.begin(); f < r.end(); ++f, v += stride) {
                std::uint8_t keep = 1;
                for (std::size_t k = 0; k < stride; ++k) keep &= active[v[k]];
                mask.face_active[f] = keep;
            }
        } else {
            for (std::size_t f = r.begin(); f < r.end(); ++f) {
                std::uint8_t keep = 1;
                for (Index v : fv[f]) keep &= active[v];
                mask.face_active[f] = keep;
            }
        }
    });
    mask.faces_kept = count_active(mask.face_active);
}

std::array<std::size_t, 8> faces_kept_by_bits(const Topology& t, std::span<const std::uint8_t> vertex_bits) {
    if (vertex_bits.size() != t.n_vertices())
        throw Error("faces_kept_by_bits: " + std::to_string(vertex_bits.size()) + " vertex flags for " +
                    std::to_string(t.n_vertices()) + " vertices");
    const RaggedArray& fv = t.face_vertex_array();
    const std::uint8_t* bits = vertex_bits.data();
    const std::size_t stride = fv.is_uniform() && t.n_faces() ? fv.values().size() / t.n_faces() : 0;  // 0: ragged
    using Counts = std::array<std::size_t, 8>;
    return tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, t.n_faces(), grain), Counts{},
        [&](const tbb::blocked_range<std::size_t>& r, Counts c) {
            // Per face the AND of its vertices' bits; a histogram of the 256 values, then the
            // counts per bit (no branch per face and mask).
            std::array<std::size_t, 256> of_value{};
            if (stride == 3) {  // triangles (every face of a tetrahedral mesh): no offsets to read
                const Index* v = fv.values().data() + r.begin() * 3;
                for (std::size_t f = r.begin(); f < r.end(); ++f, v += 3) ++of_value[bits[v[0]] & bits[v[1]] & bits[v[2]]];
            } else if (stride) {
                const Index* v = fv.values().data() + r.begin() * stride;
                for (std::size_t f = r.begin(); f < r.end(); ++f, v += stride) {
                    std::uint8_t keep = 0xff;
                    for (std::size_t k = 0; k < stride; ++k) keep &= bits[v[k]];
                    ++of_value[keep];
                }
            } else {
                for (std::size_t f = r.begin(); f < r.end(); ++f) {
                    std::uint8_t keep = 0xff;
                    for (Index v : fv[f]) keep &= bits[v];
                    ++of_value[keep];
                }
            }
            for (std::size_t value = 1; value < 256; ++value)
                for (int j = 0; j < 8; ++j)
                    if (value >> j & 1) c[std::size_t(j)] += of_value[value];
            return c;
        },
        [](Counts a, const Counts& b) {
            for (std::size_t j = 0; j < 8; ++j) a[j] += b[j];
            return a;
        });
}

Mask decimate_buckets(const Topology& t, std::span<const Bucket> buckets, const DecimateOptions& o) {
    Mask mask;
    mask.vertex_active = vertices_kept_by_buckets(t, buckets, o);
    mask.vertices_kept = count_active(mask.vertex_active);
    apply_face_rule(t, mask);
    return mask;
}

namespace {

/// The bucket rule's inputs checked (`n` per-vertex `what`, the regions' positions, the
/// neighbourhood); true when it uses the implicit 26-neighbourhood of a complete block.
bool check_rule_inputs(const Topology& t, std::size_t n, const char* what, const DecimateOptions& o) {
    const std::size_t nv = t.n_vertices();
    if (n != nv)
        throw Error("decimate: " + std::to_string(n) + " " + what + " for " + std::to_string(nv) + " vertices");
    if (!o.keep.empty() && o.positions.size() != nv)
        throw Error("decimate: importance regions need the " + std::to_string(nv) + " vertex positions, got " +
                    std::to_string(o.positions.size()));
    const auto [ni, nj, nk] = o.block_dims;
    const bool implicit = ni > 0 && nj > 0 && nk > 0 && std::size_t(ni) * nj * nk == nv &&
                          std::size_t(t.n_cells()) == std::size_t(ni - 1) * (nj - 1) * (nk - 1);
    if (!implicit && !t.has_vertex_neighbours())
        throw Error("decimate: the vertex neighbours are not built (call Topology::build_vertex_neighbours())");
    return implicit;
}

}  // namespace

std::vector<std::uint8_t> vertices_kept_by_buckets(const Topology& t, std::span<const Bucket> buckets,
                                                   const DecimateOptions& o) {
    const std::size_t nv = t.n_vertices();
    const bool implicit = check_rule_inputs(t, buckets.size(), "bucket values", o);
    const auto [ni, nj, nk] = o.block_dims;

    std::vector<std::uint8_t> kept(nv, 0);
    const std::uint8_t* exterior = t.vertex_exterior().data();
    const Bucket* b = buckets.data();
    const std::span<const ImportanceRegion> regions(o.keep);

    if (implicit) {
        const std::size_t sj = ni, sk = std::size_t(ni) * nj;
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nk), [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t k = r.begin(); k < r.end(); ++k)
                for (std::size_t j = 0; j < nj; ++j)
                    for (std::size_t i = 0; i < ni; ++i) {
                        const std::size_t v = i + sj * j + sk * k;
                        std::uint8_t keep = exterior[v] || b[v] == nonfinite_bucket;
                        // Not exterior on a complete block means strictly inside: 26 neighbours.
                        if (!keep && i > 0 && j > 0 && k > 0 && i + 1 < ni && j + 1 < nj && k + 1 < nk) {
                            const Bucket bv = b[v];
                            for (int dk = -1; dk <= 1 && !keep; ++dk)
                                for (int dj = -1; dj <= 1 && !keep; ++dj) {
                                    const Bucket* row = b + (v + dk * std::ptrdiff_t(sk) + dj * std::ptrdiff_t(sj));
                                    keep = (row[-1] != bv) | (row[0] != bv) | (row[1] != bv);
                                }
                        }
                        if (!keep && !regions.empty()) keep = in_any(regions, o.positions[v]);
                        kept[v] = keep;
                    }
        });
    } else {
        const Index* offsets = t.neighbour_offsets().data();
        const Index* nbr = t.neighbour_indices().data();
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, grain), [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t v = r.begin(); v < r.end(); ++v) {
                std::uint8_t keep = exterior[v] || b[v] == nonfinite_bucket;
                if (!keep) {
                    const Bucket bv = b[v];
                    for (Index k = offsets[v]; k < offsets[v + 1]; ++k) keep |= b[nbr[k]] != bv;
                }
                if (!keep && !regions.empty()) keep = in_any(regions, o.positions[v]);
                kept[v] = keep;
            }
        });
    }
    return kept;
}

BucketRuleRanges bucket_rule_ranges(const Topology& t, std::span<const double> values, const DecimateOptions& o) {
    const std::size_t nv = t.n_vertices();
    const bool implicit = check_rule_inputs(t, values.size(), "field values", o);
    const auto [ni, nj, nk] = o.block_dims;
    BucketRuleRanges r;
    std::vector<double> least(nv), greatest(nv);
    r.always_kept.resize(nv);
    const std::uint8_t* exterior = t.vertex_exterior().data();
    const double* s = values.data();
    const std::span<const ImportanceRegion> regions(o.keep);
    // As vertices_kept_by_buckets: the vertex itself, then its neighbours; a non-finite value
    // among them (nonfinite_bucket) keeps it.
    auto finish = [&](std::size_t v, double lo, double hi, bool finite) {
        least[v] = lo;
        greatest[v] = hi;
        r.always_kept[v] = exterior[v] || !finite || (!regions.empty() && in_any(regions, o.positions[v]));
    };
    if (implicit) {
        const std::size_t sj = ni, sk = std::size_t(ni) * nj;
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nk), [&](const tbb::blocked_range<std::size_t>& rk) {
            for (std::size_t k = rk.begin(); k < rk.end(); ++k)
                for (std::size_t j = 0; j < nj; ++j)
                    for (std::size_t i = 0; i < ni; ++i) {
                        const std::size_t v = i + sj * j + sk * k;
                        double lo = s[v], hi = s[v];
                        bool finite = std::isfinite(s[v]);
                        // Not exterior on a complete block means strictly inside: 26 neighbours
                        // (the rule looks at no others).
                        if (!exterior[v] && i > 0 && j > 0 && k > 0 && i + 1 < ni && j + 1 < nj && k + 1 < nk)
                            for (int dk = -1; dk <= 1; ++dk)
                                for (int dj = -1; dj <= 1; ++dj)
                                    for (int di = -1; di <= 1; ++di) {
                                        const double x = s[v + dk * std::ptrdiff_t(sk) + dj * std::ptrdiff_t(sj) + di];
                                        finite = finite && std::isfinite(x);
                                        lo = std::min(lo, x);
                                        hi = std::max(hi, x);
                                    }
                        finish(v, lo, hi, finite);
                    }
        });
    } else {
        const Index* offsets = t.neighbour_offsets().data();
        const Index* nbr = t.neighbour_indices().data();
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nv, grain), [&](const tbb::blocked_range<std::size_t>& rv) {
            for (std::size_t v = rv.begin(); v < rv.end(); ++v) {
                double lo = s[v], hi = s[v];
                bool finite = std::isfinite(s[v]);
                for (Index k = offsets[v]; k < offsets[v + 1]; ++k) {
                    const double x = s[nbr[k]];
                    finite = finite && std::isfinite(x);
                    lo = std::min(lo, x);
                    hi = std::max(hi, x);
                }
                finish(v, lo, hi, finite);
            }
        });
    }
    // The vertices the boundaries decide (all their values finite), by least value.
    for (std::size_t v = 0; v < nv; ++v)
        if (!r.always_kept[v]) r.by_least.push_back(static_cast<Index>(v));
    tbb::parallel_sort(r.by_least.begin(), r.by_least.end(), [&](Index a, Index b) {
        return least[a] < least[b] || (least[a] == least[b] && a < b);
    });
    r.least.resize(r.by_least.size());
    r.greatest.resize(r.by_least.size());
    for (std::size_t i = 0; i < r.by_least.size(); ++i) {
        r.least[i] = least[r.by_least[i]];
        r.greatest[i] = greatest[r.by_least[i]];
    }
    return r;
}

namespace {

/// Vertices [begin, end) in order of their least value (`least`, `greatest` their
/// neighbourhoods' ranges): visit(i, kept) with kept iff a boundary lies in (least, greatest],
/// since bucket_of is monotone. In that order the first boundary above the least value only
/// moves forward: one sweep through the boundaries, from where the range starts.
template <class Visit>
inline void sweep_ranges(const double* least, const double* greatest, std::size_t begin, std::size_t end,
                         const double* b, std::size_t nb, Visit&& visit) {
    if (begin >= end) return;
    std::size_t pos = static_cast<std::size_t>(std::upper_bound(b, b + nb, least[begin]) - b);
    for (std::size_t i = begin; i < end; ++i) {
        while (pos < nb && b[pos] <= least[i]) ++pos;
        visit(i, pos < nb && b[pos] <= greatest[i]);
    }
}

}  // namespace

void vertices_kept_by_ranges(const BucketRuleRanges& r, std::span<const double> boundaries,
                             std::vector<std::uint8_t>& kept) {
    check_boundaries(boundaries);
    kept.assign(r.always_kept.begin(), r.always_kept.end());
    const double* b = boundaries.data();
    const std::size_t nb = boundaries.size();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, r.by_least.size(), grain), [&](const tbb::blocked_range<std::size_t>& ri) {
        sweep_ranges(r.least.data(), r.greatest.data(), ri.begin(), ri.end(), b, nb,
                     [&](std::size_t i, bool k) { kept[r.by_least[i]] = static_cast<std::uint8_t>(k); });
    });
}

FaceRuleSearch face_rule_search(const Topology& t, const BucketRuleRanges& r, std::span<const std::uint8_t> own) {
    const std::size_t nv = t.n_vertices();
    if (own.size() != nv || r.always_kept.size() != nv)
        throw Error("face_rule_search: " + std::to_string(own.size()) + " vertex bits and " +
                    std::to_string(r.always_kept.size()) + " ranges for " + std::to_string(nv) + " vertices");
    // Per vertex: its number among the undecided, or one of two marks.
    constexpr Index never = invalid_index, always = invalid_index - 1;
    std::vector<Index> number(nv);
    for (std::size_t v = 0; v < nv; ++v) number[v] = r.always_kept[v] && own[v] ? always : never;
    FaceRuleSearch s;
    for (std::size_t i = 0; i < r.by_least.size(); ++i) {
        // A neighbourhood of one value spans no boundary; own bits 0 keep it for no variant.
        if (!(r.least[i] < r.greatest[i]) || !own[r.by_least[i]]) continue;
        number[r.by_least[i]] = static_cast<Index>(s.least.size());
        s.least.push_back(r.least[i]);
        s.greatest.push_back(r.greatest[i]);
    }
    const Index pad = static_cast<Index>(s.least.size());
    // Two passes over the faces, so that nothing but the result is a face's size or more:
    // the first counts (per face the AND of its own bits, 0 for a face out of the search:
    // one that no boundary set keeps, or that every one keeps, counted here), the second
    // writes each undecided face's vertices where its group puts it.
    const RaggedArray& fv = t.face_vertex_array();
    const std::size_t n_faces = t.n_faces();
    std::vector<std::uint8_t> bits_of(n_faces);
    for (std::size_t f = 0; f < n_faces; ++f) {
        std::uint8_t bits = 0xff;
        std::size_t undecided = 0;
        bool dropped = false;
        for (Index v : fv[f]) {
            bits &= own[v];
            dropped |= number[v] == never;
            undecided += number[v] != never && number[v] != always;
        }
        if (dropped) continue;
        if (undecided == 0) {
            for (int j = 0; j < 8; ++j) s.constant[std::size_t(j)] += bits >> j & 1;
            continue;
        }
        bits_of[f] = bits;  // 0: kept for no variant, whatever the boundaries
        if (bits) s.stride = std::max(s.stride, undecided);
    }
    std::array<std::size_t, 257> first{};  // counting sort by bits, face order kept in a group
    for (std::uint8_t b : bits_of)
        if (b) ++first[std::size_t(b) + 1];
    for (std::size_t b = 0; b < 256; ++b) first[b + 1] += first[b];
    for (std::size_t b = 1; b < 256; ++b)
        if (first[b + 1] > first[b]) {
            s.group_bits.push_back(static_cast<std::uint8_t>(b));
            s.group_start.push_back(first[b + 1]);
        }
    s.face_vertices.assign(first[256] * s.stride, pad);
    for (std::size_t f = 0; f < n_faces; ++f) {
        if (!bits_of[f]) continue;
        Index* out = s.face_vertices.data() + first[bits_of[f]]++ * s.stride;
        for (Index v : fv[f])
            if (number[v] != always) *out++ = number[v];
    }
    return s;
}

namespace {

/// Bit-sliced counters of 64 lanes (carry-save): add() counts the set bits of a word lane
/// by lane in a few operations whatever the lanes; up to 2^16 - 1 words between flushes.
struct LaneCounters {
    std::array<std::uint64_t, 16> level{};
    std::size_t added = 0;
    void add(std::uint64_t word) {
        for (std::size_t i = 0; word; ++i) {
            const std::uint64_t carry = level[i] & word;
            level[i] ^= word;
            word = carry;
        }
        ++added;
    }
    /// Adds lane j's count to out[j] (j < lanes) and clears.
    void flush(std::size_t* out, std::size_t lanes) {
        for (std::size_t j = 0; j < lanes; ++j) {
            std::size_t n = 0;
            for (std::size_t i = 0; i < level.size(); ++i) n |= std::size_t((level[i] >> j) & 1) << i;
            out[j] += n;
        }
        level = {};
        added = 0;
    }
};

template <std::size_t STRIDE>
void count_kept_faces_by_lane(const Index* v, std::size_t stride, const std::uint64_t* kept, std::size_t b,
                              std::size_t e, LaneCounters& counters, std::size_t* out, std::size_t lanes) {
    const std::size_t s = STRIDE ? STRIDE : stride;
    for (std::size_t f = b; f < e; ++f) {
        const Index* fv = v + f * s;
        std::uint64_t keep = ~std::uint64_t{0};
        for (std::size_t k = 0; k < s; ++k) keep &= kept[fv[k]];
        counters.add(keep);
        if (counters.added == 65535) counters.flush(out, lanes);
    }
}

}  // namespace

std::vector<std::array<std::size_t, 8>> faces_kept_by_ranges(const FaceRuleSearch& s,
                                                             std::span<const std::vector<double>> sets,
                                                             std::vector<std::uint64_t>& kept) {
    for (const auto& b : sets) check_boundaries(b);
    std::vector<std::array<std::size_t, 8>> out(sets.size());
    const std::size_t nu = s.least.size();
    for (std::size_t first = 0; first < sets.size(); first += 64) {
        const std::size_t lanes = std::min<std::size_t>(64, sets.size() - first);
        kept.assign(nu + 1, 0);
        kept[nu] = ~std::uint64_t{0};  // the padding vertex
        // Bit j of a vertex: set first + j keeps it (the sweep of vertices_kept_by_ranges).
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nu, grain), [&](const tbb::blocked_range<std::size_t>& ri) {
            for (std::size_t j = 0; j < lanes; ++j) {
                const std::vector<double>& bs = sets[first + j];
                const std::uint64_t bit = std::uint64_t{1} << j;
                sweep_ranges(s.least.data(), s.greatest.data(), ri.begin(), ri.end(), bs.data(), bs.size(),
                             [&](std::size_t i, bool k) { kept[i] |= k ? bit : 0; });
            }
        });
        // Per group of faces (one set of own bits), each lane's count.
        using LaneCounts = std::vector<std::size_t>;  // group-major: group * 64 + lane
        const std::size_t n_groups = s.group_bits.size();
        const Index* v = s.face_vertices.data();
        const std::uint64_t* k = kept.data();
        const LaneCounts counts = tbb::parallel_reduce(
            tbb::blocked_range<std::size_t>(0, s.n_faces(), grain), LaneCounts(n_groups * 64, 0),
            [&](const tbb::blocked_range<std::size_t>& r, LaneCounts c) {
                std::size_t g = static_cast<std::size_t>(
                    std::upper_bound(s.group_start.begin(), s.group_start.end(), r.begin()) - s.group_start.begin() - 1);
                for (std::size_t f = r.begin(); f < r.end(); ++g) {
                    const std::size_t e = std::min(r.end(), s.group_start[g + 1]);
                    LaneCounters counters;
                    std::size_t* to = c.data() + g * 64;
                    switch (s.stride) {
                        case 1: count_kept_faces_by_lane<1>(v, 1, k, f, e, counters, to, lanes); break;
                        case 2: count_kept_faces_by_lane<2>(v, 2, k, f, e, counters, to, lanes); break;
                        case 3: count_kept_faces_by_lane<3>(v, 3, k, f, e, counters, to, lanes); break;
                        case 4: count_kept_faces_by_lane<4>(v, 4, k, f, e, counters, to, lanes); break;
                        default: count_kept_faces_by_lane<0>(v, s.stride, k, f, e, counters, to, lanes); break;
                    }
                    counters.flush(to, lanes);
                    f = e;
                }
                return c;
            },
            [](LaneCounts a, const LaneCounts& b) {
                for (std::size_t i = 0; i < a.size(); ++i) a[i] += b[i];
                return a;
            });
        for (std::size_t j = 0; j < lanes; ++j) {
            std::array<std::size_t, 8>& o = out[first + j];
            o = s.constant;
            for (std::size_t g = 0; g < n_groups; ++g)
                for (int b = 0; b < 8; ++b)
                    if (s.group_bits[g] >> b & 1) o[std::size_t(b)] += counts[g * 64 + j];
        }
    }
    return out;
}

Mask decimate(const Topology& t, std::span<const double> values, std::span<const double> boundaries,
              const DecimateOptions& o) {
    if (values.size() != t.n_vertices())
        throw Error("decimate: " + std::to_string(values.size()) + " field values for " +
                    std::to_string(t.n_vertices()) + " vertices");
    const auto buckets = bucket_of(values, boundaries);
    return decimate_buckets(t, buckets, o);
}

bool uses_implicit_neighbours(const Grid& g) {
    const auto [ni, nj, nk] = g.dims;
    return g.kind == GridKind::curvilinear && ni > 1 && nj > 1 && nk > 1 &&
           std::size_t(ni) * nj * nk == g.topology.n_vertices() &&
           std::size_t(g.topology.n_cells()) == std::size_t(ni - 1) * (nj - 1) * (nk - 1);
}

void prepare_neighbours(Scene& scene) {
    for (Grid& g : scene.grids())
        if (!uses_implicit_neighbours(g)) g.topology.build_vertex_neighbours();
}

DecimateOptions decimate_options(const Grid& grid, std::span<const ImportanceRegion> keep) {
    DecimateOptions o;
    o.keep = regions_for(keep, grid.name);
    o.positions = grid.positions;
    if (uses_implicit_neighbours(grid)) o.block_dims = grid.dims;
    return o;
}

void check_region_grids(const Scene& scene, std::span<const ImportanceRegion> keep) {
    for (const auto& r : keep)
        if (!r.grid.empty()) (void)scene.grid(r.grid);  // throws naming the grids there are
}

Mask decimate(const Grid& grid, std::string_view field, std::span<const double> boundaries,
              std::span<const ImportanceRegion> keep) {
    return decimate(grid.topology, field_values(grid, field), boundaries, decimate_options(grid, keep));
}

std::vector<Mask> decimate(const Scene& scene, std::string_view field, std::span<const double> boundaries,
                           std::span<const ImportanceRegion> keep) {
    check_region_grids(scene, keep);
    std::vector<Mask> masks;
    for (const Grid& g : scene.grids()) masks.push_back(decimate(g, field, boundaries, keep));
    return masks;
}

double decimation(std::span<const Mask> masks) {
    std::size_t faces = 0, kept = 0;
    for (const auto& m : masks) faces += m.n_faces(), kept += m.faces_kept;
    return faces ? 1.0 - double(kept) / double(faces) : 0.0;
}

}  // namespace polyvol
