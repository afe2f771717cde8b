// SPDX-License-Identifier: MIT
// Named typed properties and the scene: explicit failures, never silent defaults.
#include <gtest/gtest.h>

#include "mesh_fixtures.hpp"

using namespace polyvol;

TEST(Properties, AddFindGet) {
    Grid g = fixtures::two_tets();
    g.vertex_properties.add<double>("density", {1, 2, 3, 4, 5});
    g.cell_properties.add<std::int32_t>("material", {7, 9});
    ASSERT_NE(g.vertex_properties.find<double>("density"), nullptr);
    EXPECT_EQ(g.vertex_properties.get<double>("density")[4], 5.0);
    EXPECT_EQ(g.cell_properties.get<std::int32_t>("material")[1], 9);
    EXPECT_EQ(g.vertex_properties.find<double>("pressure"), nullptr);
    EXPECT_EQ(g.vertex_properties.find<glm::dvec3>("density"), nullptr);  // wrong type
    EXPECT_EQ(g.vertex_properties.names(), (std::vector<std::string>{"density"}));
}

TEST(Properties, WrongSizeIsAnError) {
    Grid g = fixtures::two_tets();
    try {
        g.vertex_properties.add<double>("density", {1, 2, 3});
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "vertex property 'density' has 3 values for 5 vertices");
    }
}

TEST(Properties, MissingNamesWhatThereIs) {
    Grid g = fixtures::two_tets();
    g.vertex_properties.add<double>("density", std::vector<double>(5, 1.0));
    g.vertex_properties.add<double>("energy", std::vector<double>(5, 2.0));
    try {
        (void)g.vertex_properties.get<double>("pressure");
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "no vertex property 'pressure' (there are: density, energy)");
    }
    EXPECT_THROW((void)g.vertex_properties.get<glm::dvec3>("density"), Error);
}

TEST(Properties, RemoveAndBytes) {
    Grid g = fixtures::two_tets();
    const std::size_t before = g.bytes();
    g.vertex_properties.add<glm::dvec3>("velocity", std::vector<glm::dvec3>(5, glm::dvec3(1.0)));
    EXPECT_EQ(g.bytes(), before + 5 * sizeof(glm::dvec3));
    g.vertex_properties.remove("velocity");
    EXPECT_FALSE(g.vertex_properties.contains("velocity"));
}

TEST(Ranges, SkipNonFinite) {
    const std::vector<double> v = {3.0, std::nan(""), -1.0, INFINITY, 2.5};
    const auto r = value_range(v);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->min, -1.0);
    EXPECT_EQ(r->max, 3.0);
    EXPECT_FALSE(value_range(std::vector<double>{std::nan("")}));
    const auto m = magnitude_range(std::vector<glm::dvec3>{{3, 4, 0}, {0, 0, 1}});
    EXPECT_EQ(m->min, 1.0);
    EXPECT_EQ(m->max, 5.0);
}

TEST(Scene, NamesAreUnique) {
    Scene s;
    s.add(fixtures::two_tets());
    s.add(fixtures::two_tets());
    s.add(fixtures::single_tet());
    ASSERT_EQ(s.size(), 3u);
    EXPECT_EQ(s.grids()[1].name, "two~2");
    EXPECT_EQ(s.grid("tet").topology.n_cells(), 1u);
    try {
        (void)s.grid("wing");
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "no grid 'wing' in the scene (there are: two, two~2, tet)");
    }
}

TEST(Bounds, OverlapIsClosed) {
    const Bounds a{{0, 0, 0}, {1, 1, 1}};
    const Bounds b{{1, 0, 0}, {2, 1, 1}};
    const Bounds c{{1.5, 0, 0}, {2, 1, 1}};
    EXPECT_TRUE(a.overlaps(b));
    EXPECT_FALSE(a.overlaps(c));
    const Grid g = fixtures::hex_wedge_pyramid();
    const Bounds gb = g.bounds();
    EXPECT_EQ(gb.min, glm::dvec3(0, 0, -1));
    EXPECT_EQ(gb.max, glm::dvec3(2, 1, 1));
}

TEST(ScalarField, OneRuleForScalarsVectorsAndComponents) {
    // Two vertices: a scalar, a vector (by its length, or one component by _x/_y/_z), a
    // tensor of 6 (one component by _K), a label (never a field).
    PropertySet set("vertex", "vertices");
    set.set_n_entities(2);
    set.add<double>("density", {1.5, 2.5});
    set.add<glm::dvec3>("velocity", {{3, 4, 0}, {0, -2, 0}});
    set.add<std::int32_t>("iblank", {1, 0});
    set.add_tuples("stress", TupleArray{6, {0, 1, 2, 3, 4, 5, 10, 11, 12, 13, 14, 15}});
    using From = ScalarField::From;
    const auto f = [&](std::string_view name) { return scalar_field(set, name); };
    const auto values = [&](std::string_view name) {
        const std::optional<ScalarField> field = f(name);
        return std::vector<double>(field->values.begin(), field->values.end());
    };
    ASSERT_TRUE(f("density"));
    EXPECT_EQ(values("density"), (std::vector<double>{1.5, 2.5}));
    EXPECT_EQ(f("density")->from, From::scalar);
    EXPECT_EQ(f("density")->values.data(), set.find<double>("density")->data());  // a view, not a copy
    EXPECT_EQ(values("velocity"), (std::vector<double>{5, 2}));
    EXPECT_EQ(f("velocity")->from, From::magnitude);
    EXPECT_EQ(values("velocity_x"), (std::vector<double>{3, 0}));
    EXPECT_EQ(values("velocity_y"), (std::vector<double>{4, -2}));
    EXPECT_EQ(values("velocity_z"), (std::vector<double>{0, 0}));
    EXPECT_EQ(f("velocity_y")->from, From::component);
    EXPECT_EQ(values("stress_0"), (std::vector<double>{0, 10}));
    EXPECT_EQ(values("stress_3"), (std::vector<double>{3, 13}));
    EXPECT_EQ(values("stress_5"), (std::vector<double>{5, 15}));
    EXPECT_EQ(f("stress_5")->from, From::component);
    for (const char* none : {"stress", "stress_6", "stress_03", "stress_", "stress_x", "velocity_w", "velocity_0",
                             "iblank", "iblank_0", "density_x", "_x", "pressure"})
        EXPECT_FALSE(f(none)) << none;
    // An array of the exact name comes first: a scalar "velocity_x" is itself.
    set.add<double>("velocity_x", {7, 8});
    EXPECT_EQ(values("velocity_x"), (std::vector<double>{7, 8}));
    EXPECT_EQ(f("velocity_x")->from, From::scalar);
}
