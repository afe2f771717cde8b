// SPDX-License-Identifier: MIT
#pragma once
/// The paper's first, purely local method (section 3.1), kept as a baseline: it decimates a
/// vertex whose neighbourhood is nearly linear. The paper found it leaves holes (long runs
/// of decimated vertices along a view) and bleeding at strong transfer-function changes;
/// it is here so the error metric can show that.
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "polyvol/decimate/mask.hpp"

namespace polyvol {

struct LocalOptions {
    /// Relative tolerance: a vertex goes when every residual is <= tolerance * range,
    /// range = max - min of the finite values of the field over the grid (or `range`).
    double tolerance = 0.01;
    /// When > 0, the value range the tolerance is relative to (e.g. a scene's range).
    double range = 0.0;
    std::vector<ImportanceRegion> keep;  ///< as DecimateOptions::keep
    /// Isolated removals ("--isolated"): no two neighbours both go by the fit. Vertices are
    /// taken most linear first (least residual, then least index), each going unless a
    /// neighbour already went. Why: the span drawn across a removed vertex runs between the
    /// faces around it, so a lone removal errs by at most its own residual, while a run of
    /// neighbours each linear within the tolerance can join a region over which the field is
    /// far from linear (their errors add up). Needs the vertex-neighbour CSR.
    bool isolated = false;
};

/// The plane fit of every vertex's neighbourhood, shared by the local baseline, the linear
/// relaxation and the automatic strategy (the fits do not depend on the boundaries).
struct NeighbourhoodFits {
    /// max |f(p_u) - value_u| over u = v and its neighbours for the least-squares plane f of
    /// v's neighbours; +inf where v has no fit (exterior, fewer than 4 neighbours, a
    /// non-finite value, neighbours in one plane).
    std::vector<double> residual;
};

/// Fits every vertex's neighbourhood (see NeighbourhoodFits). Needs the CSR; throws
/// polyvol::Error when it is not built or the sizes disagree.
NeighbourhoodFits fit_neighbourhoods(const Topology& topology, std::span<const glm::dvec3> positions,
                                     std::span<const double> values);

/// For each vertex v that is not exterior and not in a region: fit
///   f(x) = a + g . (x - p_v)     (4 unknowns: a, g)
/// by least squares to the values at v's neighbours (CSR), and decimate v when
///   max |f(p_u) - value_u| over u = v and its neighbours <= tolerance * range.
/// A vertex with fewer than 4 neighbours, a non-finite value in its neighbourhood, or a
/// singular fit (neighbours in one plane) is kept. Faces follow the face rule.
/// positions: n_vertices x 3. Needs the vertex neighbours built; throws polyvol::Error
/// when they are not, sizes disagree or tolerance < 0.
Mask decimate_local(const Topology& topology, std::span<const glm::dvec3> positions,
                    std::span<const double> values, const LocalOptions& options = {});
/// The same over fits made before (a search over tolerances fits once).
Mask decimate_local(const Topology& topology, std::span<const glm::dvec3> positions,
                    std::span<const double> values, const NeighbourhoodFits& fits, const LocalOptions& options);

/// polyvol's own relaxation of the bucket rule, beyond the paper ("--linear TOL"): a vertex
/// goes when the bucket rule removes it (same bucket as every neighbour) or the local fit
/// does (its neighbourhood is linear within options.tolerance); it stays only when both keep
/// it. Why: the renderer draws the span across removed faces with the scalar linear between
/// the faces that remain, which reproduces a linear field exactly, while the bucket rule
/// alone keeps a band of vertices wherever a boundary crosses the field, linear there or
/// not. Exterior vertices and regions stay (both rules keep them). Works with the boundaries
/// of any strategy; needs the CSR (for the fits); `bucket_options` gives the bucket rule its
/// neighbourhood (CSR or block_dims) and regions.
/// = remove_either(topology, decimate(...bucket_options), decimate_local(...options)).
Mask decimate_linear_relaxed(const Topology& topology, std::span<const glm::dvec3> positions,
                             std::span<const double> values, std::span<const double> boundaries,
                             const DecimateOptions& bucket_options, const LocalOptions& options);
/// The same over fits made before (a session fits once per field).
Mask decimate_linear_relaxed(const Topology& topology, std::span<const glm::dvec3> positions,
                             std::span<const double> values, std::span<const double> boundaries,
                             const DecimateOptions& bucket_options, const NeighbourhoodFits& fits,
                             const LocalOptions& options);

/// Two masks of one grid united by their removals: a vertex stays only when both keep it;
/// faces follow the face rule. The plane fits do not depend on the boundaries, so a search
/// over boundaries (a target rate) fits once and unites each bucket mask with that one.
/// Throws polyvol::Error when the masks are not of the topology's size.
Mask remove_either(const Topology& topology, Mask a, const Mask& b);

}  // namespace polyvol
