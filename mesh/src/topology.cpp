// SPDX-License-Identifier: MIT
#include "polyvol/mesh/topology.hpp"

#include <algorithm>
#include <map>
#include <memory>
#include <string>

#include "polyvol/mesh/error.hpp"
#include "polyvol/mesh/huge_pages.hpp"
#include "polyvol/mesh/memory.hpp"


namespace polyvol {

namespace {

std::string list_vertices(std::span<const Index> v) {
    std::string s = "(";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? " " : "") + std::to_string(v[i]);
    return s + ")";
}

/// Walks the local faces of every cell in order, giving each one's vertex list.
/// The running number of a cell face is its slot in the cell-half-face array.
class CellFaceWalker {
public:
    explicit CellFaceWalker(const CellArrays& cells) : cells_(cells) {}

    /// Calls fn(cell, local_face, vertices) for every face of every cell.
    template <class Fn>
    void for_each(Fn&& fn) const {
        std::size_t poly = 0, poly_row = 0;
        Index buf[4];
        for (std::size_t c = 0; c < cells_.size(); ++c) {
            const CellType t = cells_.type[c];
            if (t == CellType::polyhedron) {
                const Index nf = cells_.polyhedron_face_count[poly++];
                for (Index lf = 0; lf < nf; ++lf) fn(c, lf, cells_.polyhedron_faces[poly_row++]);
                continue;
            }
            const CellDescriptor& d = descriptor(t);
            const auto cv = cells_.vertices[c];
            for (int lf = 0; lf < d.n_faces; ++lf) {
                const int n = d.face_size[lf];
                for (int k = 0; k < n; ++k) buf[k] = cv[d.faces[lf][k]];
                fn(c, static_cast<Index>(lf), std::span<const Index>(buf, n));
            }
        }
    }

private:
    const CellArrays& cells_;
};

/// A cell face keyed for matching: its smallest vertex picks the bucket, the next three
/// smallest (invalid_index for a triangle's third) are compared within it.
struct FaceRecord {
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

void sorted_rest(std::span<const Index> v, Index out[3]) {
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

    // Cell-half-face slots: one per local face, rows aligned with the cells.
    std::vector<Index> slot_offsets;  // filled only when cells differ in face count
    std::size_t n_slots = 0;
    {
        bool uniform = true;
        std::size_t first = 0;
        std::vector<Index> offsets(cells.size() + 1, 0);
        std::size_t poly = 0;
        for (std::size_t c = 0; c < cells.size(); ++c) {
            const CellType ty = cells.type[c];
            const std::size_t nf = ty == CellType::polyhedron ? cells.polyhedron_face_count[poly++]
                                                              : descriptor(ty).n_faces;
            if (c == 0) first = nf;
            uniform = uniform && nf == first;
            n_slots += nf;
            offsets[c + 1] = static_cast<Index>(n_slots);
        }
        if (!uniform) slot_offsets = std::move(offsets);
        if (n_slots >= invalid_index / 2)
            throw Error("mesh too large: " + std::to_string(n_slots) + " cell faces");
        // Per cell face: its bucket record, its half-face slot, about half a face (four
        // vertex indices, two half-face cells, an offset); per vertex a bucket start and a flag.
        const std::uint64_t estimate = saturating_add(saturating_mul(n_slots, sizeof(FaceRecord) + 4 * sizeof(Index)),
                                                      saturating_mul(n_vertices, sizeof(Index) + 1));
        check_memory(estimate, "the faces of " + std::to_string(cells.size()) + " cells over " +
                                   std::to_string(n_vertices) + " vertices");
    }

    // Bucket the cell faces of up to four vertices by smallest vertex (a counting sort);
    // larger polygons, which only polyhedra have, are matched by their full vertex set.
    std::vector<Index> bucket_begin(std::size_t(n_vertices) + 1, 0);
    std::vector<Index> large_slots;
    std::size_t slot = 0;
    walker.for_each([&](std::size_t, Index, std::span<const Index> fv) {
        if (fv.size() <= 4) ++bucket_begin[min_vertex(fv) + 1];
        else large_slots.push_back(static_cast<Index>(slot));
        ++slot;
    });
    for (std::size_t v = 0; v < n_vertices; ++v) bucket_begin[v + 1] += bucket_begin[v];
    // Left uninitialised: every record is written by the fill pass below.
    std::unique_ptr<FaceRecord[]> records(new FaceRecord[bucket_begin[n_vertices]]);
    advise_huge_pages(records.get(), bucket_begin[n_vertices] * sizeof(FaceRecord));
    {
        std::vector<Index> fill(bucket_begin.begin(), bucket_begin.end() - 1);
        slot = 0;
        walker.for_each([&](std::size_t, Index, std::span<const Index> fv) {
            if (fv.size() <= 4) {
                FaceRecord& r = records[fill[min_vertex(fv)]++];
                sorted_rest(fv, r.rest);
                r.slot = static_cast<Index>(slot);
            }
            ++slot;
        });
    }

    // Slot -> (cell, local face): arithmetic when every cell has the same face count,
    // through a slot -> cell array otherwise.
    const std::size_t slots_per_cell = slot_offsets.empty() && cells.size() ? n_slots / cells.size() : 0;
    std::vector<Index> slot_cell;
    if (!slot_offsets.empty()) {
        slot_cell.resize(n_slots);
        for (std::size_t c = 0; c < cells.size(); ++c)
            std::fill(slot_cell.begin() + slot_offsets[c], slot_cell.begin() + slot_offsets[c + 1], Index(c));
    }
    auto cell_of_slot = [&](Index s) -> Index {
        return slots_per_cell ? static_cast<Index>(s / slots_per_cell) : slot_cell[s];
    };
    // Polyhedron face rows by slot (only for polyhedra).
    std::vector<Index> poly_row_of_slot;
    if (!cells.polyhedron_faces.empty()) {
        poly_row_of_slot.assign(n_slots, invalid_index);
        slot = 0;
        Index row = 0;
        walker.for_each([&](std::size_t c, Index, std::span<const Index>) {
            if (cells.type[c] == CellType::polyhedron) poly_row_of_slot[slot] = row++;
            ++slot;
        });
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

    // Sort each bucket and count faces first, so the face arrays are allocated once, exactly.
    std::size_t n_faces = 0, n_face_values = 0;
    std::size_t face_size0 = 0;
    bool faces_uniform = true;
    auto count_face = [&](std::size_t size) {
        if (n_faces == 0) face_size0 = size;
        faces_uniform = faces_uniform && size == face_size0;
        ++n_faces;
        n_face_values += size;
    };
    for (std::size_t v = 0; v < n_vertices; ++v) {
        FaceRecord* b = records.get() + bucket_begin[v];
        FaceRecord* e = records.get() + bucket_begin[v + 1];
        if (e - b <= 16) {  // buckets are small: insertion sort beats std::sort here
            for (FaceRecord* i = b + 1; i < e; ++i)
                for (FaceRecord* j = i; j > b && *j < *(j - 1); --j) std::swap(*j, *(j - 1));
        } else {
            std::sort(b, e);
        }
        for (FaceRecord* r = b; r < e;) {
            FaceRecord* run = r + 1;
            while (run < e && same_key(*run, *r)) ++run;
            if (run - r > 2) {
                std::vector<Index> slots;
                for (FaceRecord* q = r; q < run; ++q) slots.push_back(q->slot);
                throw shared_by_three(slots);
            }
            count_face(r->rest[2] == invalid_index ? 3 : 4);
            r = run;
        }
    }
    std::map<std::vector<Index>, std::vector<Index>> large_by_set;
    for (Index s : large_slots) {
        auto fv = cells.polyhedron_faces[poly_row_of_slot[s]];
        std::vector<Index> key(fv.begin(), fv.end());
        std::sort(key.begin(), key.end());
        large_by_set[key].push_back(s);
    }
    for (const auto& [key, slots] : large_by_set) {
        if (slots.size() > 2) throw shared_by_three(slots);
        count_face(key.size());
    }

    std::vector<Index> slot_halfface;  // every slot is written by emit_face
    reserve_huge(slot_halfface, n_slots);
    slot_halfface.resize(n_slots);
    std::vector<Index> face_values;
    std::vector<Index> face_offsets;
    reserve_huge(face_values, n_face_values);
    if (!faces_uniform) face_offsets.reserve(n_faces + 1), face_offsets.push_back(0);
    reserve_huge(t.halfface_cell_, 2 * n_faces);

    auto emit_face = [&](Index s0, Index s1) {
        const Index f = static_cast<Index>(t.halfface_cell_.size() / 2);
        Index buf0[4], buf1[4];
        const auto fv = slot_vertices(s0, buf0);
        if (s1 != invalid_index) {
            const auto gv = slot_vertices(s1, buf1);
            const int o = relative_orientation(fv, gv);
            if (o != -1) {
                const std::string what =
                    o == 1 ? " use it with the same orientation: one of them is inverted or listed twice"
                           : " list its vertices in different cyclic orders";
                throw Error("face " + list_vertices(fv) + ": cells " + std::to_string(cell_of_slot(s0)) +
                            " and " + std::to_string(cell_of_slot(s1)) + what);
            }
        }
        for (Index v : fv) face_values.push_back(v);
        if (!faces_uniform) face_offsets.push_back(static_cast<Index>(face_values.size()));
        slot_halfface[s0] = 2 * f;
        t.halfface_cell_.push_back(cell_of_slot(s0));
        if (s1 != invalid_index) {
            slot_halfface[s1] = 2 * f + 1;
            t.halfface_cell_.push_back(cell_of_slot(s1));
        } else {
            t.halfface_cell_.push_back(invalid_index);
            ++t.n_boundary_faces_;
        }
    };
    for (std::size_t v = 0; v < n_vertices; ++v) {
        const FaceRecord* b = records.get() + bucket_begin[v];
        const FaceRecord* e = records.get() + bucket_begin[v + 1];
        for (const FaceRecord* r = b; r < e;) {
            const bool pair = r + 1 < e && same_key(r[1], *r);
            emit_face(r->slot, pair ? r[1].slot : invalid_index);
            r += pair ? 2 : 1;
        }
    }
    for (const auto& [key, slots] : large_by_set)
        emit_face(slots[0], slots.size() == 2 ? slots[1] : invalid_index);
    records.reset();  // free the scratch before the outputs are moved in
    std::vector<Index>().swap(bucket_begin);

    t.face_vertices_ = faces_uniform ? RaggedArray::uniform(face_size0, std::move(face_values))
                                     : RaggedArray::from_offsets(std::move(face_offsets),
                                                                 std::move(face_values));
    t.cell_halffaces_ = slot_offsets.empty()
                            ? RaggedArray::uniform(cells.size() ? n_slots / cells.size() : 0,
                                                   std::move(slot_halfface))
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
    // vertex -> cells, as CSR by counting sort
    std::vector<Index> vc_begin(nv + 1, 0);
    const auto& cv_values = cells_.vertices.values();
    for (Index v : cv_values) ++vc_begin[v + 1];
    for (std::size_t v = 0; v < nv; ++v) vc_begin[v + 1] += vc_begin[v];
    std::vector<Index> vc;
    reserve_huge(vc, vc_begin[nv]);
    vc.resize(vc_begin[nv]);
    {
        std::vector<Index> fill(vc_begin.begin(), vc_begin.end() - 1);
        for (Index c = 0; c < n_cells(); ++c)
            for (Index v : cells_.vertices[c]) vc[fill[v]++] = c;
    }
    // Gather with a stamp per vertex instead of sorting every gathered list.
    std::vector<Index> stamp(nv, invalid_index);
    neighbour_offsets_.assign(nv + 1, 0);
    neighbour_indices_.clear();
    reserve_huge(neighbour_indices_, vc.size() * 3 / 2);
    for (std::size_t v = 0; v < nv; ++v) {
        const std::size_t begin = neighbour_indices_.size();
        stamp[v] = static_cast<Index>(v);
        for (Index k = vc_begin[v]; k < vc_begin[v + 1]; ++k)
            for (Index u : cells_.vertices[vc[k]])
                if (stamp[u] != v) {
                    stamp[u] = static_cast<Index>(v);
                    neighbour_indices_.push_back(u);
                }
        std::sort(neighbour_indices_.begin() + begin, neighbour_indices_.end());
        neighbour_offsets_[v + 1] = static_cast<Index>(neighbour_indices_.size());
    }
    neighbour_indices_.shrink_to_fit();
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
