// SPDX-License-Identifier: MIT
// The paper's local-linearity baseline (section 3.1).
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "test_decimate_grids.hpp"

namespace polyvol {
namespace {

using V = std::vector<double>;

TEST(LocalBaseline, ALinearFieldLosesEveryInsideVertexOnEachCellType) {
    auto linear = [](const glm::dvec3& p) { return 2.0 * p.x + 3.0 * p.y - p.z + 1.0; };
    for (Grid g : {test::hex_block({5, 5, 5}), test::tet_block({5, 5, 5})}) {
        LocalOptions o;
        o.tolerance = 1e-9;
        const Mask m = decimate_local(g.topology, g.positions, test::field_of(g, linear), o);
        EXPECT_EQ(m.vertices_kept, 98u) << g.name;  // only the exterior
    }
    Grid mixed = test::mixed_block();
    LocalOptions o;
    o.tolerance = 1e-9;
    EXPECT_EQ(decimate_local(mixed.topology, mixed.positions, test::field_of(mixed, linear), o).vertices_kept, 27u);
}

TEST(LocalBaseline, ToleranceIsRelativeToTheRangeOfTheField) {
    // f = x^2 on the 5 x 5 x 5 block (range 0..16). Around an inside vertex the 26 neighbours
    // are symmetric, so the fit is a = x^2 + mean(dx^2) = x^2 + 18/26 with gradient 2x: the
    // worst residual is 18/26 at the vertex itself, relative to the range 18/26/16 = 0.04327.
    Grid g = test::hex_block({5, 5, 5});
    const V f = test::field_of(g, [](const glm::dvec3& p) { return p.x * p.x; });
    LocalOptions o;
    o.tolerance = 0.0433;
    EXPECT_EQ(decimate_local(g.topology, g.positions, f, o).vertices_kept, 98u);
    o.tolerance = 0.0432;
    EXPECT_EQ(decimate_local(g.topology, g.positions, f, o).vertices_kept, 125u);
    o.range = 32.0;  // a wider range (say, the scene's) halves the relative threshold
    o.tolerance = 0.0217;
    EXPECT_EQ(decimate_local(g.topology, g.positions, f, o).vertices_kept, 98u);
}

TEST(LocalBaseline, DecimatesLongRunsTheBucketRuleKeeps) {
    // A linear ramp through a bucket boundary: the local rule removes the whole inside (the
    // paper's holes along a line of sight), the bucket rule keeps the vertices at the boundary.
    Grid g = test::curvilinear_block({9, 5, 5});
    g.topology.build_vertex_neighbours();
    const V f = test::field_of(g, [](const glm::dvec3& p) { return p.x; });
    LocalOptions o;
    o.tolerance = 1e-9;
    const Mask local = decimate_local(g.topology, g.positions, f, o);
    const Mask buckets = decimate(g.topology, f, V{4.0});
    EXPECT_EQ(local.vertices_kept, 225u - 7u * 3u * 3u);
    EXPECT_EQ(buckets.vertices_kept, 225u - 5u * 3u * 3u);  // x = 3 and x = 4 stay
    EXPECT_GT(local.decimation(), buckets.decimation());
}

TEST(LinearRelaxed, RemovesTheBandTheBucketRuleKeepsWhereTheFieldIsLinear) {
    // The same ramp through the boundary x = 4: the bucket rule keeps the band x = 3, 4
    // (45 inside vertices); polyvol's linear relaxation removes them too, since their
    // neighbourhood is linear, leaving only the exterior (225 - 63 = 162). On both the
    // implicit 26-neighbourhood and the CSR of the same hexahedra.
    for (bool implicit : {true, false}) {
        Grid g = implicit ? test::curvilinear_block({9, 5, 5}) : test::hex_block({9, 5, 5});
        g.topology.build_vertex_neighbours();
        DecimateOptions bucket_options;
        if (implicit) bucket_options.block_dims = g.dims;
        LocalOptions o;
        o.tolerance = 1e-9;
        const V ramp = test::field_of(g, [](const glm::dvec3& p) { return p.x; });
        const Mask m = decimate_linear_relaxed(g.topology, g.positions, ramp, V{4.0}, bucket_options, o);
        EXPECT_EQ(m.vertices_kept, 162u) << (implicit ? "implicit" : "CSR");
        EXPECT_EQ(decimate(g.topology, ramp, V{4.0}, bucket_options).vertices_kept, 180u);
        // f = x^2 (range 0..64): around an inside vertex the worst residual is 18/26, 0.0108 of
        // the range. Below that tolerance nothing is linear and the bucket rule decides alone
        // (x = 1 and x = 2 straddle 4: 180 kept); above it every inside vertex goes.
        const V square = test::field_of(g, [](const glm::dvec3& p) { return p.x * p.x; });
        o.tolerance = 0.0105;
        EXPECT_EQ(decimate_linear_relaxed(g.topology, g.positions, square, V{4.0}, bucket_options, o).vertices_kept, 180u);
        o.tolerance = 0.0110;
        const Mask all = decimate_linear_relaxed(g.topology, g.positions, square, V{4.0}, bucket_options, o);
        EXPECT_EQ(all.vertices_kept, 162u);
        // Faces follow the face rule: every face with an inside vertex goes.
        std::size_t faces_kept = 0;
        for (Index f = 0; f < g.topology.n_faces(); ++f) {
            bool keep = true;
            for (Index v : g.topology.face_vertices(FaceHandle(f))) keep = keep && all.vertex_active[v];
            faces_kept += keep;
            EXPECT_EQ(all.face_active[f], keep);
        }
        EXPECT_EQ(all.faces_kept, faces_kept);
        EXPECT_THROW(remove_either(g.topology, Mask{}, all), Error);  // masks of another size
    }
}

TEST(IsolatedRemovals, TheCentreAloneGoesWhenItIsTheMostLinear) {
    // A linear field inside the 5 x 5 x 5 block, disturbed on the exterior: the centre (2, 2, 2)
    // is the one inside vertex whose neighbourhood is all inside, so its fit is exact and it
    // comes first; every other inside vertex is its neighbour, so isolated removals take it
    // alone: 1 vertex and its 12 faces. Without isolation all 27 inside vertices go. (The
    // disturbance is quadratic, so no other neighbourhood fits a plane.)
    Grid g = test::hex_block({5, 5, 5});
    V f = test::field_of(g, [](const glm::dvec3& p) { return 2.0 * p.x + 3.0 * p.y - p.z + 1.0; });
    for (std::size_t v = 0; v < f.size(); ++v)
        if (g.topology.is_exterior(VertexHandle(static_cast<Index>(v))))
            f[v] += 0.01 * glm::dot(g.positions[v], g.positions[v]);
    LocalOptions o;
    o.tolerance = 1.0;
    EXPECT_EQ(decimate_local(g.topology, g.positions, f, o).vertices_kept, 98u);
    o.isolated = true;
    const Mask lone = decimate_local(g.topology, g.positions, f, o);
    EXPECT_EQ(lone.vertices_kept, 124u);
    EXPECT_EQ(lone.vertex_active[2 + 5 * (2 + 5 * 2)], 0);
    EXPECT_EQ(lone.faces_kept, std::size_t(g.topology.n_faces()) - 12u);
    g.topology.drop_vertex_neighbours();
    const NeighbourhoodFits none{std::vector<double>(f.size(), 0.0)};
    EXPECT_THROW(decimate_local(g.topology, g.positions, f, none, o), Error);  // needs the neighbour lists
}

TEST(IsolatedRemovals, EachLinearVertexGoesUnlessANeighbourBeforeItWent) {
    // The rule exactly, on tetrahedra with a curved field: in order of (residual, index), a
    // vertex within the tolerance goes unless a neighbour earlier in that order went; vertices
    // in a region never go and hold nobody back.
    Grid g = test::tet_block({9, 9, 9});
    const V f = test::field_of(
        g, [](const glm::dvec3& p) { return std::sin(0.7 * p.x) * std::cos(0.4 * p.y) + 0.05 * p.z * p.z; });
    const NeighbourhoodFits fits = fit_neighbourhoods(g.topology, g.positions, f);
    const auto [lo, hi] = std::minmax_element(f.begin(), f.end());
    for (const bool region : {false, true}) {
        LocalOptions o;
        o.tolerance = 0.05;
        o.isolated = true;
        if (region) o.keep.push_back(ImportanceRegion::box({2, 2, 2}, {5, 5, 5}));
        const Mask m = decimate_local(g.topology, g.positions, f, fits, o);
        o.isolated = false;
        const Mask plain = decimate_local(g.topology, g.positions, f, fits, o);
        const double limit = 0.05 * (*hi - *lo);
        auto before = [&](Index u, Index v) {
            return fits.residual[u] < fits.residual[v] || (fits.residual[u] == fits.residual[v] && u < v);
        };
        std::size_t went = 0, held_back = 0;
        for (Index v = 0; v < g.topology.n_vertices(); ++v) {
            const bool in_region = !o.keep.empty() && o.keep[0].contains(g.positions[v]);
            if (!(fits.residual[v] <= limit) || in_region) {
                EXPECT_EQ(m.vertex_active[v], 1) << v;
                continue;
            }
            EXPECT_EQ(plain.vertex_active[v], 0) << v;
            bool earlier_went = false;
            for (const Index u : g.topology.vertex_neighbours(VertexHandle(v)))
                earlier_went = earlier_went || (before(u, v) && !m.vertex_active[u]);
            EXPECT_EQ(m.vertex_active[v], earlier_went ? 1 : 0) << v;
            (earlier_went ? held_back : went) += 1;
        }
        EXPECT_GT(went, 20u) << region;
        EXPECT_GT(held_back, 20u) << region;
        EXPECT_EQ(m.vertices_kept, std::size_t(g.topology.n_vertices()) - went);
    }
}

TEST(LocalBaseline, RegionsAndBadOptions) {
    Grid g = test::hex_block({5, 5, 5});
    const V f(125, 1.0);
    LocalOptions o;
    o.keep.push_back(ImportanceRegion::sphere({2, 2, 2}, 0.5));
    EXPECT_EQ(decimate_local(g.topology, g.positions, f, o).vertices_kept, 99u);
    o.tolerance = -1.0;
    EXPECT_THROW(decimate_local(g.topology, g.positions, f, o), Error);
    EXPECT_THROW(decimate_local(g.topology, g.positions, V(3, 1.0)), Error);
    g.topology.drop_vertex_neighbours();
    EXPECT_THROW(decimate_local(g.topology, g.positions, f), Error);
}

}  // namespace
}  // namespace polyvol
