// SPDX-License-Identifier: MIT
#pragma once
/// The decimation rule (paper section 3.1) and its result, a Mask over one grid.
///
/// A vertex is decimated when it is in the same bucket as every one of its neighbours,
/// unless it is grid-exterior (on a boundary face) or inside an importance region.
/// Neighbours are the vertices sharing a cell with it: Topology's CSR lists, or on a
/// curvilinear block the 26 (i +- 1, j +- 1, k +- 1) points, which is the same set there
/// (a vertex that is not exterior has all 8 hexahedra around it). A vertex with no
/// neighbour at all (in no cell) is decimated unless exterior or kept by a region.
/// A face is inactive when any of its vertices is decimated. Nothing is copied or
/// re-gridded: another level is another Mask.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "polyvol/decimate/buckets.hpp"
#include "polyvol/mesh/grid.hpp"
#include "polyvol/mesh/scene.hpp"
#include "polyvol/mesh/topology.hpp"

namespace polyvol {

/// Which vertices and faces stay. One byte per flag rather than a bit vector: threads
/// write disjoint ranges without atomics or races on shared words, the renderer tests a
/// face with one load, and a 10-million-tetrahedron mesh (about 20 M faces, 2 M vertices)
/// costs about 22 MB, 2 bytes a tetrahedron of the 100-byte budget.
struct Mask {
    std::vector<std::uint8_t> vertex_active;  ///< 1 = kept, one per vertex
    std::vector<std::uint8_t> face_active;    ///< 1 = kept, one per face
    std::size_t vertices_kept = 0;
    std::size_t faces_kept = 0;

    std::size_t n_vertices() const { return vertex_active.size(); }
    std::size_t n_faces() const { return face_active.size(); }
    /// Fraction of faces removed, 0..1 (0 for a grid without faces).
    double decimation() const;
    /// Fraction of vertices removed, 0..1.
    double vertex_decimation() const;
};

/// A region of world space whose vertices are never decimated.
struct ImportanceRegion {
    enum class Kind { box, sphere };
    Kind kind = Kind::box;
    glm::dvec3 min{0.0};  ///< box: lower corner; sphere: centre
    glm::dvec3 max{0.0};  ///< box: upper corner
    double radius = 0.0;  ///< sphere only
    /// Grid the region applies to; empty = every grid of the scene.
    std::string grid;

    static ImportanceRegion box(glm::dvec3 lo, glm::dvec3 hi, std::string grid = {});
    static ImportanceRegion sphere(glm::dvec3 centre, double r, std::string grid = {});
    /// Closed: points on the surface are inside.
    bool contains(const glm::dvec3& p) const;
};

/// Parses "box:x0,y0,z0,x1,y1,z1" or "sphere:cx,cy,cz,r", optionally prefixed "GRID@".
/// Throws polyvol::Error saying what is wrong.
ImportanceRegion parse_region(std::string_view text);

struct DecimateOptions {
    /// Vertices inside any of these are kept (their `grid` field is ignored here).
    std::vector<ImportanceRegion> keep;
    /// positions: n_vertices x 3; needed only when `keep` is not empty.
    std::span<const glm::dvec3> positions;
    /// Curvilinear block dimensions: when set (all > 0 and their product is n_vertices),
    /// neighbours are the implicit 26-neighbourhood and no CSR is needed.
    std::array<Index, 3> block_dims{0, 0, 0};
};

/// The rule's vertex flags alone (1 = kept), without the face rule: what decimate_buckets
/// keeps, for searches that combine several vertex rules before counting faces.
std::vector<std::uint8_t> vertices_kept_by_buckets(const Topology& topology, std::span<const Bucket> buckets,
                                                   const DecimateOptions& options = {});

/// The bucket rule prepared for many boundary sets (a target search tries a hundred): per
/// vertex whether the rule keeps it whatever the boundaries (exterior, a non-finite value in
/// reach, an importance region), and for the others the least and greatest value of the
/// vertex and its neighbours. The neighbours share the vertex's bucket exactly when no
/// boundary lies in (least, greatest], since bucket_of is monotone; with the vertices in
/// order of their least value, one sweep through the boundaries then does the work of
/// bucketing the field and scanning every neighbour list.
struct BucketRuleRanges {
    std::vector<std::uint8_t> always_kept;  ///< per vertex
    std::vector<Index> by_least;            ///< the other vertices, by least value (then index)
    std::vector<double> least, greatest;    ///< of vertex by_least[i]
};

/// The ranges of `values` under the neighbourhoods vertices_kept_by_buckets uses (the
/// implicit 26-neighbourhood or the CSR). Throws polyvol::Error as vertices_kept_by_buckets.
BucketRuleRanges bucket_rule_ranges(const Topology& topology, std::span<const double> values,
                                    const DecimateOptions& options = {});

/// vertices_kept_by_buckets(topology, bucket_of(values, boundaries), options), the same flags,
/// from the ranges, into `kept` (resized; a buffer reused across calls). Throws
/// polyvol::Error when the boundaries are not valid (check_boundaries).
void vertices_kept_by_ranges(const BucketRuleRanges& ranges, std::span<const double> boundaries,
                             std::vector<std::uint8_t>& kept);

/// A target search's face counts prepared once for all its boundary sets: the counts
/// faces_kept_by_bits gives for the vertex bits `own[v]` where vertices_kept_by_ranges keeps
/// v (0 elsewhere). What no boundary set changes is counted once: a face with a vertex no
/// boundary set keeps (own bits 0, or a neighbourhood of one value) counts for no bit, and a
/// face whose vertices the rule keeps whatever the boundaries counts the AND of their own
/// bits every time. Only the other faces are looked at per boundary set, over their
/// undecided vertices, numbered in the order of their least value (the sweep's).
struct FaceRuleSearch {
    std::vector<double> least, greatest;  ///< per undecided vertex, by least value
    /// The faces still undecided, grouped by the AND of the own bits of all their vertices
    /// (group g: faces group_start[g] .. group_start[g + 1], bits group_bits[g]); per face
    /// `stride` undecided vertices, padded with least.size() (a vertex the pass keeps).
    std::size_t stride = 0;
    std::vector<Index> face_vertices;
    std::vector<std::uint8_t> group_bits;
    std::vector<std::size_t> group_start{0};
    std::array<std::size_t, 8> constant{};  ///< per bit: faces kept whatever the boundaries
    std::size_t n_faces() const { return group_start.back(); }
};

/// Throws polyvol::Error when `own` or the ranges do not have one entry a vertex.
FaceRuleSearch face_rule_search(const Topology& topology, const BucketRuleRanges& ranges,
                                std::span<const std::uint8_t> own);

/// faces_kept_by_bits of the rule under each of `boundary_sets` (see FaceRuleSearch), one
/// result a set: per 64 sets, one sweep per set over the undecided vertices (a bit each) and
/// one pass over the faces. `kept` is a buffer reused across calls. Throws polyvol::Error
/// when a set of boundaries is not valid.
std::vector<std::array<std::size_t, 8>> faces_kept_by_ranges(const FaceRuleSearch& search,
                                                             std::span<const std::vector<double>> boundary_sets,
                                                             std::vector<std::uint64_t>& kept);

/// The rule over per-vertex buckets (bucket_of). Throws polyvol::Error when the sizes
/// disagree or neighbours are needed and not built (Topology::build_vertex_neighbours).
Mask decimate_buckets(const Topology& topology, std::span<const Bucket> buckets,
                      const DecimateOptions& options = {});

/// The rule over a field: bucket_of(values, boundaries), then decimate_buckets.
Mask decimate(const Topology& topology, std::span<const double> values,
              std::span<const double> boundaries, const DecimateOptions& options = {});

/// Whether the rule can use a grid's implicit 26-neighbourhood: a curvilinear block with
/// all its (ni-1)(nj-1)(nk-1) hexahedra (no IBLANK holes). Otherwise it needs the CSR.
bool uses_implicit_neighbours(const Grid& grid);

/// Builds the vertex-neighbour CSR of every grid of the scene that needs it (all but whole
/// curvilinear blocks), so the Grid and Scene forms of decimate() can run on it.
void prepare_neighbours(Scene& scene);

/// The rule's options for one grid: the regions whose `grid` is empty or this grid's name,
/// the grid's positions, and the implicit neighbourhood when uses_implicit_neighbours().
DecimateOptions decimate_options(const Grid& grid, std::span<const ImportanceRegion> keep);

/// Throws polyvol::Error when a region names a grid the scene does not have.
void check_region_grids(const Scene& scene, std::span<const ImportanceRegion> keep);

/// One grid: the field by name and decimate_options(grid, keep).
Mask decimate(const Grid& grid, std::string_view field, std::span<const double> boundaries,
              std::span<const ImportanceRegion> keep = {});

/// Every grid of a scene with one set of boundaries; masks in the scene's grid order.
/// Throws polyvol::Error when a region names a grid the scene does not have.
std::vector<Mask> decimate(const Scene& scene, std::string_view field,
                           std::span<const double> boundaries,
                           std::span<const ImportanceRegion> keep = {});

/// Fraction of faces removed over several masks together.
double decimation(std::span<const Mask> masks);

/// The face rule for up to 8 vertex masks in one pass: bit j of vertex_bits[v] says whether
/// mask j keeps vertex v; element j of the result counts the faces mask j keeps (all of
/// their vertices kept), as apply_face_rule would. Throws polyvol::Error when the sizes
/// disagree.
std::array<std::size_t, 8> faces_kept_by_bits(const Topology& topology, std::span<const std::uint8_t> vertex_bits);

/// Keeps the faces whose vertices are all active (the face rule), counting them; shared
/// by every method that decides vertices (the bucket rule and the local baseline).
void apply_face_rule(const Topology& topology, Mask& mask);

/// The regions of `keep` that apply to the grid named `grid_name`.
std::vector<ImportanceRegion> regions_for(std::span<const ImportanceRegion> keep,
                                          std::string_view grid_name);

}  // namespace polyvol
