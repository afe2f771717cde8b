// SPDX-License-Identifier: MIT
#include "polyvol/mesh/topology.hpp"

#include <algorithm>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "polyvol/mesh/error.hpp"
#include "polyvol/mesh/huge_pages.hpp"
#include "polyvol/mesh/memory.hpp"


namespace polyvol {

namespace {

std::string list_vertices(std::span<const Index> v) {
    std::string s = "(";
    for (std::size_t i = 0; i < v.size(); ++i) {
        if (i) s += ' ';
        s += std::to_string(v[i]);
    }
    return s + ")";
}

/// Where a run of cells starts: its first cell, its first cell-face slot, and (for
/// polyhedra) how many polyhedra and polyhedron face rows come before it.
struct WalkStart {
    std::size_t cell, slot, poly, poly_row;
};

/// Walks the local faces of a run of cells in order, giving each one's vertex list.
/// The running number of a cell face is its slot in the cell-half-face array.
class CellFaceWalker {
public:
    explicit CellFaceWalker(const CellArrays& cells) : cells_(cells) {}

    /// Calls fn(slot, cell, local_face, vertices) for every face of the cells
    /// [start.cell, cell_end).
    template <class Fn>
    void for_range(WalkStart start, std::size_t cell_end, Fn&& fn) const {
        std::size_t poly = start.poly, poly_row = start.poly_row, slot = start.slot;
        Index buf[4];
        for (std::size_t c = start.cell; c < cell_end; ++c) {
            const CellType t = cells_.type[c];
            if (t == CellType::polyhedron) {
                const Index nf = cells_.polyhedron_face_count[poly++];
                for (Index lf = 0; lf < nf; ++lf) fn(slot++, c, lf, cells_.polyhedron_faces[poly_row++]);
                continue;
            }
            const CellDescriptor& d = descriptor(t);
            const auto cv = cells_.vertices[c];
            for (int lf = 0; lf < d.n_faces; ++lf) {
                const int n = d.face_size[lf];
                for (int k = 0; k < n; ++k) buf[k] = cv[d.faces[lf][k]];
                fn(slot++, c, static_cast<Index>(lf), std::span<const Index>(buf, n));
            }
        }
    }

private:
    const CellArrays& cells_;
};

/// A cell face keyed for matching: its smallest vertex picks the bucket, the next three
/// smallest (invalid_index for a triangle's third) are compared within it (operator< and
/// same_key compare records of one bucket).
struct FaceRecord {
    Index min;
    Index rest[3];
    Index slot;  // running number of the cell face
};

bool operator<(const FaceRecord& a, const FaceRecord& b) {
    if (a.rest[0] != b.rest[0]) return a.rest[0] < b.rest[0];
    if (a.rest[1] != b.rest[1]) return a.rest[1] < b.rest[1];
    if (a.rest[2] != b.rest[2]) return a.rest[2] < b.rest[2];
    return a.slot < b.slot;
}
bool same_key(const FaceRecord& a, const FaceRecord& b) {
    return a.rest[0] == b.rest[0] && a.rest[1] == b.rest[1] && a.rest[2] == b.rest[2];
}

Index min_vertex(std::span<const Index> v) { return *std::min_element(v.begin(), v.end()); }

void sorted_key(std::span<const Index> v, Index& min, Index out[3]) {
    // A sorting network: branch-free min/max instead of a general sort of 3 or 4 values.
    auto order = [](Index& a, Index& b) {
        const Index lo = std::min(a, b), hi = std::max(a, b);
        a = lo, b = hi;
    };
    Index s[4] = {v[0], v[1], v[2], v.size() == 4 ? v[3] : invalid_index};
    order(s[0], s[1]);
    order(s[2], s[3]);
    order(s[0], s[2]);
    order(s[1], s[3]);
    order(s[1], s[2]);
    min = s[0];
    out[0] = s[1];
    out[1] = s[2];
    out[2] = v.size() == 4 ? s[3] : invalid_index;
}

/// +1 when b runs the same way round as a, -1 when reversed, 0 when b is no cyclic
/// rotation of a either way (a bow-tie of the same vertices).
int relative_orientation(std::span<const Index> a, std::span<const Index> b) {
    const std::size_t n = a.size();
    if (b.size() != n) return 0;
    const std::size_t ia = std::min_element(a.begin(), a.end()) - a.begin();
    const std::size_t ib = std::min_element(b.begin(), b.end()) - b.begin();
    bool forward = true, backward = true;
    for (std::size_t k = 0; k < n; ++k) {
        const Index va = a[(ia + k) % n];
        if (b[(ib + k) % n] != va) forward = false;
        if (b[(ib + n - k) % n] != va) backward = false;
    }
    return forward ? 1 : backward ? -1 : 0;
}

/// The parallel builds below (faces, vertex neighbours) cut the cells into chunks, a few a
/// thread to balance the load without making the chunk x part table large, and the vertex
/// range into parts of 2^part_shift vertices.
constexpr int part_shift = 10;

struct ChunkCut {
    std::size_t n_chunks, cells_per_chunk;
};

ChunkCut cut_into_chunks(std::size_t n_cells) {
    const std::size_t n_chunks = std::clamp<std::size_t>(
        n_cells / 16384, 1, 8 * static_cast<std::size_t>(tbb::this_task_arena::max_concurrency()));
    return {n_chunks, std::max<std::size_t>(1, (n_cells + n_chunks - 1) / n_chunks)};
}

/// Turns chunk_part (chunk-major counts, n_chunks x n_parts) into each chunk's first write
/// position in each part, the parts laid out one after another and within a part the
/// chunks in order; returns where each part begins (n_parts + 1 entries).
std::vector<Index> part_starts(std::vector<Index>& chunk_part, std::size_t n_chunks, std::size_t n_parts) {
    std::vector<Index> part_begin(n_parts + 1, 0);
    Index running = 0;
    for (std::size_t p = 0; p < n_parts; ++p) {
        part_begin[p] = running;
        for (std::size_t k = 0; k < n_chunks; ++k) {
            const Index n = chunk_part[k * n_parts + p];
            chunk_part[k * n_parts + p] = running;
            running += n;
        }
    }
    part_begin[n_parts] = running;
    return part_begin;
}

void validate_cells(Index n_vertices, const CellArrays& cells) {
    if (cells.vertices.size() != cells.size())
        throw Error("cell arrays disagree: " + std::to_string(cells.size()) + " types for " +
                    std::to_string(cells.vertices.size()) + " vertex lists");
    std::size_t n_poly = 0, poly_rows = 0;
    for (std::size_t c = 0; c < cells.size(); ++c) {
        const auto cv = cells.vertices[c];
        const CellType t = cells.type[c];
        // a lambda, so the message is only built when a check fails
        const auto which = [&] {
            return "cell " + std::to_string(c) + " (" + std::string(cell_type_name(t)) + ")";
        };
        if (t == CellType::polyhedron) {
            if (n_poly >= cells.polyhedron_face_count.size())
                throw Error(which() + " has no face list");
            const Index nf = cells.polyhedron_face_count[n_poly++];
            if (nf < 4) throw Error(which() + " has " + std::to_string(nf) + " faces; at least 4 needed");
            if (cv.size() < 4) throw Error(which() + " has " + std::to_string(cv.size()) + " vertices; at least 4 needed");
            for (Index lf = 0; lf < nf; ++lf, ++poly_rows) {
                if (poly_rows >= cells.polyhedron_faces.size())
                    throw Error(which() + ": polyhedron face rows run out");
                const auto fv = cells.polyhedron_faces[poly_rows];
                if (fv.size() < 3)
                    throw Error(which() + " face " + std::to_string(lf) + " has fewer than 3 vertices");
                for (std::size_t a = 0; a < fv.size(); ++a) {
                    if (std::find(cv.begin(), cv.end(), fv[a]) == cv.end())
                        throw Error(which() + " face " + std::to_string(lf) + " uses vertex " +
                                    std::to_string(fv[a]) + " that is not in the cell");
                    for (std::size_t b = a + 1; b < fv.size(); ++b)
                        if (fv[a] == fv[b])
                            throw Error(which() + " face " + std::to_string(lf) + " repeats vertex " +
                                        std::to_string(fv[a]));
                }
            }
        } else if (static_cast<int>(cv.size()) != descriptor(t).n_vertices) {
            throw Error(which() + " has " + std::to_string(cv.size()) + " vertices; a " +
                        std::string(cell_type_name(t)) + " has " +
                        std::to_string(descriptor(t).n_vertices));
        }
        for (std::size_t a = 0; a < cv.size(); ++a) {
            if (cv[a] >= n_vertices)
                throw Error(which() + " uses vertex " + std::to_string(cv[a]) + " of only " +
                            std::to_string(n_vertices));
            for (std::size_t b = a + 1; b < cv.size(); ++b)
                if (cv[a] == cv[b])
                    throw Error(which() + " repeats vertex " + std::to_string(cv[a]) + " " +
                                list_vertices(cv));
        }
    }
    if (n_poly != cells.polyhedron_face_count.size() || poly_rows != cells.polyhedron_faces.size())
        throw Error("polyhedron face lists do not match the polyhedron cells");
}

}  // namespace

void CellArrays::add_polyhedron(const std::vector<std::vector<Index>>& faces) {
    std::vector<Index> verts;
    for (const auto& f : faces) {
        polyhedron_faces.push_back(f);
        for (Index v : f)
            if (std::find(verts.begin(), verts.end(), v) == verts.end()) verts.push_back(v);
    }
    polyhedron_face_count.push_back(static_cast<Index>(faces.size()));
    add(CellType::polyhedron, verts);
}

std::size_t CellArrays::bytes() const {
    return type.capacity() * sizeof(CellType) + vertices.bytes() + polyhedron_faces.bytes() +
           polyhedron_face_count.capacity() * sizeof(Index);
}

Topology Topology::from_cells(Index n_vertices, CellArrays cells) {
    validate_cells(n_vertices, cells);
    Topology t;
    t.n_vertices_ = n_vertices;
    const CellFaceWalker walker(cells);

    // The cells are walked in chunks, in parallel.
    const std::size_t n_cells = cells.size();
    const ChunkCut cut = cut_into_chunks(n_cells);  // not a structured binding: clang 14 cannot capture one
    const std::size_t n_chunks = cut.n_chunks, cells_per_chunk = cut.cells_per_chunk;
    std::vector<WalkStart> chunk_start(n_chunks + 1);

    // Cell-half-face slots: one per local face, rows aligned with the cells.
    std::vector<Index> slot_offsets;  // filled only when cells differ in face count
    std::size_t n_slots = 0;
    {
        bool uniform = true;
        std::size_t first = 0;
        std::vector<Index> offsets(n_cells + 1, 0);
        std::size_t poly = 0, poly_row = 0;
        for (std::size_t c = 0; c < n_cells; ++c) {
            if (c % cells_per_chunk == 0) chunk_start[c / cells_per_chunk] = {c, n_slots, poly, poly_row};
            const CellType ty = cells.type[c];
            std::size_t nf = descriptor(ty).n_faces;
            if (ty == CellType::polyhedron) nf = cells.polyhedron_face_count[poly++], poly_row += nf;
            if (c == 0) first = nf;
            uniform = uniform && nf == first;
            n_slots += nf;
            offsets[c + 1] = static_cast<Index>(n_slots);
        }
        for (std::size_t k = (n_cells + cells_per_chunk - 1) / cells_per_chunk; k <= n_chunks; ++k)
            chunk_start[k] = {n_cells, n_slots, poly, poly_row};
        if (!uniform) slot_offsets = std::move(offsets);
        if (n_slots >= invalid_index / 2)
            throw Error("mesh too large: " + std::to_string(n_slots) + " cell faces");
        // Per cell face: its bucket record, its half-face slot, about half a face (four
        // vertex indices, two half-face cells, an offset); per vertex a flag.
        const std::uint64_t estimate = saturating_add(saturating_mul(n_slots, sizeof(FaceRecord) + 4 * sizeof(Index)),
                                                      saturating_mul(n_vertices, 1));
        check_memory(estimate, "the faces of " + std::to_string(n_cells) + " cells over " +
                                   std::to_string(n_vertices) + " vertices");
    }

    // Cell faces of up to four vertices are matched by their smallest vertex: a counting
    // sort into parts of 1024 consecutive vertices (each chunk counts and writes its own
    // records, so no two threads touch one counter), then within each part, in parallel,
    // by vertex. Larger polygons, which only polyhedra have, are matched by their full
    // vertex set. The result is the serial order: by smallest vertex, the other three, slot.
    const std::size_t n_parts = (std::size_t(n_vertices) >> part_shift) + 1;
    std::vector<Index> chunk_part(n_chunks * n_parts, 0);  // counts, then write positions
    std::vector<std::vector<Index>> chunk_large(n_chunks);
    tbb::parallel_for(std::size_t(0), n_chunks, [&](std::size_t k) {
        Index* count = chunk_part.data() + k * n_parts;
        walker.for_range(chunk_start[k], chunk_start[k + 1].cell,
                         [&](std::size_t slot, std::size_t, Index, std::span<const Index> fv) {
                             if (fv.size() <= 4) ++count[min_vertex(fv) >> part_shift];
                             else chunk_large[k].push_back(static_cast<Index>(slot));
                         });
    });
    const std::vector<Index> part_begin = part_starts(chunk_part, n_chunks, n_parts);
    const std::size_t n_small = part_begin[n_parts];
    // Left uninitialised: every record is written by the fill pass below. One more at the
    // end, with no vertex, ends the last part's runs: a run never crosses a part's end,
    // since the next part's records have other smallest vertices.
    std::unique_ptr<FaceRecord[]> records(new FaceRecord[n_small + 1]);
    advise_huge_pages(records.get(), (n_small + 1) * sizeof(FaceRecord));
    records[n_small].min = invalid_index;
    tbb::parallel_for(std::size_t(0), n_chunks, [&](std::size_t k) {
        Index* fill = chunk_part.data() + k * n_parts;
        walker.for_range(chunk_start[k], chunk_start[k + 1].cell,
                         [&](std::size_t slot, std::size_t, Index, std::span<const Index> fv) {
                             if (fv.size() > 4) return;
                             Index min;
                             Index rest[3];
                             sorted_key(fv, min, rest);
                             FaceRecord& r = records[fill[min >> part_shift]++];
                             r.min = min, r.rest[0] = rest[0], r.rest[1] = rest[1], r.rest[2] = rest[2];
                             r.slot = static_cast<Index>(slot);
                         });
    });
    std::vector<Index>().swap(chunk_part);
    std::vector<Index> large_slots;
    for (const auto& l : chunk_large) large_slots.insert(large_slots.end(), l.begin(), l.end());
    std::vector<std::vector<Index>>().swap(chunk_large);

    // Slot -> (cell, local face): arithmetic when every cell has the same face count,
    // through a slot -> cell array otherwise.
    const std::size_t slots_per_cell = slot_offsets.empty() && n_cells ? n_slots / n_cells : 0;
    std::vector<Index> slot_cell;
    if (!slot_offsets.empty()) {
        slot_cell.resize(n_slots);
        for (std::size_t c = 0; c < n_cells; ++c)
            std::fill(slot_cell.begin() + slot_offsets[c], slot_cell.begin() + slot_offsets[c + 1], Index(c));
    }
    auto cell_of_slot = [&](Index s) -> Index {
        return slots_per_cell ? static_cast<Index>(s / slots_per_cell) : slot_cell[s];
    };
    // Polyhedron face rows by slot (only for polyhedra).
    std::vector<Index> poly_row_of_slot;
    if (!cells.polyhedron_faces.empty()) {
        poly_row_of_slot.assign(n_slots, invalid_index);
        Index row = 0;
        for (std::size_t c = 0; c < n_cells; ++c) {
            if (cells.type[c] != CellType::polyhedron) continue;
            const std::size_t first = slots_per_cell ? c * slots_per_cell : slot_offsets[c];
            const std::size_t last = slots_per_cell ? first + slots_per_cell : slot_offsets[c + 1];
            for (std::size_t slot = first; slot < last; ++slot) poly_row_of_slot[slot] = row++;
        }
    }
    auto slot_vertices = [&](Index s, Index* scratch) -> std::span<const Index> {
        const Index c = cell_of_slot(s);
        if (cells.type[c] == CellType::polyhedron) return cells.polyhedron_faces[poly_row_of_slot[s]];
        const CellDescriptor& d = descriptor(cells.type[c]);
        const std::size_t lf = slots_per_cell ? s % slots_per_cell : s - slot_offsets[c];
        const auto cv = cells.vertices[c];
        for (int k = 0; k < d.face_size[lf]; ++k) scratch[k] = cv[d.faces[lf][k]];
        return {scratch, static_cast<std::size_t>(d.face_size[lf])};
    };
    auto shared_by_three = [&](std::span<const Index> slots) {
        Index buf[4];
        const auto fv = slot_vertices(slots[0], buf);
        std::string who;
        for (Index s : slots) who += (who.empty() ? "" : ", ") + std::to_string(cell_of_slot(s));
        return Error("face " + list_vertices(fv) + " is shared by " + std::to_string(slots.size()) +
                     " cells (" + who + "); a face has at most two");
    };

    // Per part: sort by vertex, then each vertex's bucket (as the serial build did), and
    // count the faces, so the face arrays are allocated once, exactly. A part keeps its
    // first error; the lowest part's is thrown, which is the one a serial walk meets first.
    struct PartCount {
        Index faces = 0, values = 0, triangles = 0, quads = 0;
        std::optional<Error> error;
    };
    std::vector<PartCount> part_count(n_parts);
    tbb::enumerable_thread_specific<std::vector<FaceRecord>> sort_scratch;
    tbb::parallel_for(std::size_t(0), n_parts, [&](std::size_t p) {
        FaceRecord* const b = records.get() + part_begin[p];
        const std::size_t n = part_begin[p + 1] - part_begin[p];
        if (n == 0) return;
        const Index first_vertex = static_cast<Index>(p << part_shift);
        Index bucket[(1 << part_shift) + 1] = {};
        for (std::size_t i = 0; i < n; ++i) ++bucket[b[i].min - first_vertex + 1];
        for (int v = 0; v < (1 << part_shift); ++v) bucket[v + 1] += bucket[v];
        std::vector<FaceRecord>& sorted = sort_scratch.local();
        sorted.resize(n + 1);
        sorted[n].min = invalid_index;  // ends the part's last run
        {
            Index fill[1 << part_shift];
            std::copy(bucket, bucket + (1 << part_shift), fill);
            for (std::size_t i = 0; i < n; ++i) sorted[fill[b[i].min - first_vertex]++] = b[i];
        }
        for (int v = 0; v < (1 << part_shift); ++v) {
            FaceRecord* vb = sorted.data() + bucket[v];
            FaceRecord* ve = sorted.data() + bucket[v + 1];
            if (ve - vb <= 16) {  // buckets are small: insertion sort beats std::sort here
                for (FaceRecord* i = vb + 1; i < ve; ++i)
                    for (FaceRecord* j = i; j > vb && *j < *(j - 1); --j) std::swap(*j, *(j - 1));
            } else {
                std::sort(vb, ve);
            }
        }
        // Counted in the thread's own copy: the records past this part's end belong to
        // another part's task now.
        PartCount& pc = part_count[p];
        for (FaceRecord *r = sorted.data(), *e = r + n; r < e;) {
            FaceRecord* run = r + 1;
            while (run->min == r->min && same_key(*run, *r)) ++run;
            if (run - r > 2) {
                std::vector<Index> slots;
                for (FaceRecord* q = r; q < run; ++q) slots.push_back(q->slot);
                pc.error = shared_by_three(slots);
                return;
            }
            ++pc.faces;
            if (r->rest[2] == invalid_index) ++pc.triangles, pc.values += 3;
            else ++pc.quads, pc.values += 4;
            r = run;
        }
        std::copy(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n), b);
    });
    for (const PartCount& pc : part_count)
        if (pc.error) throw *pc.error;

    // Face numbers and value positions of each part; one face size throughout keeps the
    // face array uniform.
    std::size_t n_faces = 0, n_face_values = 0;
    std::size_t face_size0 = 0;
    bool faces_uniform = true;
    auto see_size = [&](std::size_t size) {
        if (face_size0 == 0) face_size0 = size;
        faces_uniform = faces_uniform && size == face_size0;
    };
    std::vector<Index> part_face(n_parts), part_value(n_parts);
    for (std::size_t p = 0; p < n_parts; ++p) {
        part_face[p] = static_cast<Index>(n_faces);
        part_value[p] = static_cast<Index>(n_face_values);
        if (part_count[p].triangles) see_size(3);
        if (part_count[p].quads) see_size(4);
        n_faces += part_count[p].faces;
        n_face_values += part_count[p].values;
    }
    const Index small_faces = static_cast<Index>(n_faces), small_values = static_cast<Index>(n_face_values);
    std::map<std::vector<Index>, std::vector<Index>> large_by_set;
    for (Index s : large_slots) {
        auto fv = cells.polyhedron_faces[poly_row_of_slot[s]];
        std::vector<Index> key(fv.begin(), fv.end());
        std::sort(key.begin(), key.end());
        large_by_set[key].push_back(s);
    }
    for (const auto& [key, slots] : large_by_set) {
        if (slots.size() > 2) throw shared_by_three(slots);
        see_size(key.size());
        ++n_faces;
        n_face_values += key.size();
    }
    if (n_face_values >= invalid_index)
        throw Error("mesh too large: " + std::to_string(n_face_values) + " face vertex indices");

    std::vector<Index> slot_halfface;  // every slot is written below
    reserve_huge(slot_halfface, n_slots);
    slot_halfface.resize(n_slots);
    std::vector<Index> face_values;
    std::vector<Index> face_offsets;
    reserve_huge(face_values, n_face_values);
    face_values.resize(n_face_values);
    if (!faces_uniform) face_offsets.resize(n_faces + 1), face_offsets[0] = 0;
    reserve_huge(t.halfface_cell_, 2 * n_faces);
    t.halfface_cell_.resize(2 * n_faces);

    // Writes face f (at value position at) from slot s0, with s1 on its other side or
    // none; returns the error of two cells that do not use it in opposite orientations.
    auto emit_face = [&](Index f, Index at, Index s0, Index s1) -> std::optional<Error> {
        Index buf0[4], buf1[4];
        const auto fv = slot_vertices(s0, buf0);
        if (s1 != invalid_index) {
            const auto gv = slot_vertices(s1, buf1);
            const int o = relative_orientation(fv, gv);
            if (o != -1) {
                const std::string what =
                    o == 1 ? " use it with the same orientation: one of them is inverted or listed twice"
                           : " list its vertices in different cyclic orders";
                return Error("face " + list_vertices(fv) + ": cells " + std::to_string(cell_of_slot(s0)) +
                             " and " + std::to_string(cell_of_slot(s1)) + what);
            }
        }
        std::copy(fv.begin(), fv.end(), face_values.begin() + at);
        if (!faces_uniform) face_offsets[f + 1] = at + static_cast<Index>(fv.size());
        slot_halfface[s0] = 2 * f;
        t.halfface_cell_[2 * f] = cell_of_slot(s0);
        if (s1 != invalid_index) {
            slot_halfface[s1] = 2 * f + 1;
            t.halfface_cell_[2 * f + 1] = cell_of_slot(s1);
        } else {
            t.halfface_cell_[2 * f + 1] = invalid_index;
        }
        return std::nullopt;
    };
    tbb::parallel_for(std::size_t(0), n_parts, [&](std::size_t p) {
        const FaceRecord* r = records.get() + part_begin[p];
        const FaceRecord* const e = records.get() + part_begin[p + 1];
        Index f = part_face[p], at = part_value[p];
        while (r < e) {
            const bool pair = r[1].min == r->min && same_key(r[1], *r);
            if (auto error = emit_face(f, at, r->slot, pair ? r[1].slot : invalid_index)) {
                part_count[p].error = std::move(error);
                return;
            }
            at += r->rest[2] == invalid_index ? 3 : 4;
            ++f;
            r += pair ? 2 : 1;
        }
    });
    for (const PartCount& pc : part_count)
        if (pc.error) throw *pc.error;
    {
        Index f = small_faces, at = small_values;
        for (const auto& [key, slots] : large_by_set) {
            if (auto error = emit_face(f, at, slots[0], slots.size() == 2 ? slots[1] : invalid_index)) throw *error;
            ++f;
            at += static_cast<Index>(key.size());
        }
    }
    records.reset();  // free the scratch before the outputs are moved in
    for (std::size_t f = 0; f < n_faces; ++f) t.n_boundary_faces_ += t.halfface_cell_[2 * f + 1] == invalid_index;

    t.face_vertices_ = faces_uniform ? RaggedArray::uniform(face_size0, std::move(face_values))
                                     : RaggedArray::from_offsets(std::move(face_offsets),
                                                                 std::move(face_values));
    t.cell_halffaces_ = slot_offsets.empty()
                            ? RaggedArray::uniform(n_cells ? n_slots / n_cells : 0, std::move(slot_halfface))
                            : RaggedArray::from_offsets(std::move(slot_offsets), std::move(slot_halfface));

    t.vertex_exterior_.assign(n_vertices, 0);
    for (Index f = 0; f < t.n_faces(); ++f)
        if (t.is_boundary(FaceHandle(f)))
            for (Index v : t.face_vertices(FaceHandle(f))) t.vertex_exterior_[v] = 1;
    t.cells_ = std::move(cells);
    return t;
}

void Topology::build_vertex_neighbours() {
    if (has_vertex_neighbours()) return;
    const std::size_t nv = n_vertices_;
    const std::size_t n_cells = cells_.size();
    // In parallel, as from_cells does: chunks of cells list each cell once in every part
    // of 1024 vertices it touches (in cell order); each part then finds its vertices' cells
    // (vertex -> cells, CSR) and gathers their neighbours, with a stamp per vertex
    // instead of sorting every gathered list. The result is the serial one.
    constexpr Index part_size = Index(1) << part_shift;
    const std::size_t n_parts = (nv >> part_shift) + 1;
    const ChunkCut cut = cut_into_chunks(n_cells);  // not a structured binding: clang 14 cannot capture one
    const std::size_t n_chunks = cut.n_chunks, cells_per_chunk = cut.cells_per_chunk;
    auto for_cell_parts = [&](std::size_t k, auto&& fn) {  // fn(cell, part), each pair once
        const std::size_t end = std::min(n_cells, (k + 1) * cells_per_chunk);
        for (std::size_t c = k * cells_per_chunk; c < end; ++c) {
            const auto cv = cells_.vertices[c];
            for (std::size_t i = 0; i < cv.size(); ++i) {
                const Index p = cv[i] >> part_shift;
                bool first = true;
                for (std::size_t j = 0; j < i && first; ++j) first = (cv[j] >> part_shift) != p;
                if (first) fn(static_cast<Index>(c), p);
            }
        }
    };
    std::vector<Index> chunk_part(n_chunks * n_parts, 0);  // counts, then write positions
    tbb::parallel_for(std::size_t(0), n_chunks, [&](std::size_t k) {
        Index* count = chunk_part.data() + k * n_parts;
        for_cell_parts(k, [&](Index, Index p) { ++count[p]; });
    });
    const std::vector<Index> part_begin = part_starts(chunk_part, n_chunks, n_parts);
    // Left uninitialised: every entry is written by the fill pass below.
    std::unique_ptr<Index[]> part_cells(new Index[part_begin[n_parts]]);
    advise_huge_pages(part_cells.get(), part_begin[n_parts] * sizeof(Index));
    tbb::parallel_for(std::size_t(0), n_chunks, [&](std::size_t k) {
        Index* fill = chunk_part.data() + k * n_parts;
        for_cell_parts(k, [&](Index c, Index p) { part_cells[fill[p]++] = c; });
    });
    std::vector<Index>().swap(chunk_part);

    // Per part: its vertices' cells (ascending), then each vertex's neighbours, into a
    // list of the part's own; the lists are joined once their sizes are known.
    std::vector<std::vector<Index>> part_neighbours(n_parts);
    neighbour_offsets_.assign(nv + 1, 0);
    tbb::enumerable_thread_specific<std::vector<Index>> stamps([nv] { return std::vector<Index>(nv, invalid_index); });
    tbb::parallel_for(std::size_t(0), n_parts, [&](std::size_t p) {
        const Index first_vertex = static_cast<Index>(p << part_shift);
        const Index n_here = static_cast<Index>(std::min<std::size_t>(part_size, nv - std::min<std::size_t>(nv, first_vertex)));
        if (n_here == 0) return;
        const std::span<const Index> cells_here(part_cells.get() + part_begin[p], part_begin[p + 1] - part_begin[p]);
        std::vector<Index> begin(n_here + 1, 0);
        for (Index c : cells_here)
            for (Index v : cells_.vertices[c])
                if (v - first_vertex < n_here) ++begin[v - first_vertex + 1];
        for (Index v = 0; v < n_here; ++v) begin[v + 1] += begin[v];
        std::vector<Index> vc(begin[n_here]);
        {
            std::vector<Index> fill(begin.begin(), begin.end() - 1);
            for (Index c : cells_here)
                for (Index v : cells_.vertices[c])
                    if (v - first_vertex < n_here) vc[fill[v - first_vertex]++] = c;
        }
        std::vector<Index>& stamp = stamps.local();
        std::vector<Index>& out = part_neighbours[p];
        out.reserve(vc.size() * 3 / 2);
        for (Index local = 0; local < n_here; ++local) {
            const Index v = first_vertex + local;
            const std::size_t list_begin = out.size();
            stamp[v] = v;
            for (Index k = begin[local]; k < begin[local + 1]; ++k)
                for (Index u : cells_.vertices[vc[k]])
                    if (stamp[u] != v) {
                        stamp[u] = v;
                        out.push_back(u);
                    }
            std::sort(out.begin() + list_begin, out.end());
            neighbour_offsets_[v + 1] = static_cast<Index>(out.size() - list_begin);
        }
    });
    part_cells.reset();
    for (std::size_t v = 0; v < nv; ++v) neighbour_offsets_[v + 1] += neighbour_offsets_[v];
    reserve_huge(neighbour_indices_, neighbour_offsets_[nv]);  // empty until now: built once
    neighbour_indices_.resize(neighbour_offsets_[nv]);
    tbb::parallel_for(std::size_t(0), n_parts, [&](std::size_t p) {
        const std::size_t first_vertex = std::min<std::size_t>(nv, p << part_shift);
        std::copy(part_neighbours[p].begin(), part_neighbours[p].end(),
                  neighbour_indices_.begin() + neighbour_offsets_[first_vertex]);
        std::vector<Index>().swap(part_neighbours[p]);
    });
}

void Topology::drop_vertex_neighbours() {
    std::vector<Index>().swap(neighbour_offsets_);  // `= {}` would keep the capacity
    std::vector<Index>().swap(neighbour_indices_);
}

std::array<std::size_t, n_cell_types> Topology::cell_type_counts() const {
    std::array<std::size_t, n_cell_types> counts{};
    for (CellType t : cells_.type) ++counts[static_cast<int>(t)];
    return counts;
}

std::size_t Topology::bytes() const {
    return cells_.bytes() + cell_halffaces_.bytes() + face_vertices_.bytes() +
           halfface_cell_.capacity() * sizeof(Index) + vertex_exterior_.capacity() +
           neighbour_offsets_.capacity() * sizeof(Index) + neighbour_indices_.capacity() * sizeof(Index);
}

}  // namespace polyvol
