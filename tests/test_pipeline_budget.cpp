// SPDX-License-Identifier: MIT
// The frame budget: the cost model's fit, the controller's choice, the ladder, durations.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "polyvol/pipeline/budget.hpp"

namespace polyvol::pipeline {
namespace {

FrameStats frame(std::size_t faces, std::size_t fragments, double seconds) {
    FrameStats s;
    s.faces_drawn = faces;
    s.fragments = fragments;
    s.total_seconds = seconds;
    return s;
}

TEST(FrameCostModel, RecoversExactLinearCosts) {
    FrameCostModel m;
    const double a = 2e-7, b = 1e-8, c = 0.003;
    const double faces[] = {1000, 50000, 20000, 80000, 5000};
    const double frags[] = {400000, 100000, 900000, 300000, 50000};
    for (int i = 0; i < 5; ++i) m.add(faces[i], frags[i], a * faces[i] + b * frags[i] + c);
    EXPECT_NEAR(m.coefficients()[0], a, 1e-10);
    EXPECT_NEAR(m.coefficients()[1], b, 1e-11);
    EXPECT_NEAR(m.coefficients()[2], c, 1e-5);
    EXPECT_NEAR(m.predict(10000, 200000), a * 10000 + b * 200000 + c, 1e-5);
}

TEST(FrameCostModel, NeverFitsANegativeCost) {
    FrameCostModel m;
    // Time falls as faces rise: a negative face cost would fit; it is dropped instead.
    m.add(1000, 100000, 0.010);
    m.add(2000, 200000, 0.019);
    m.add(3000, 100000, 0.009);
    for (double k : m.coefficients()) EXPECT_GE(k, 0.0);
    EXPECT_EQ(m.samples(), 3u);
    EXPECT_THROW(m.add(1, 1, -1.0), Error);
}

TEST(FrameCostModel, KeepsOnlyTheLatestWindow) {
    FrameCostModel m;
    for (std::size_t i = 0; i < FrameCostModel::window + 10; ++i) m.add(100, 1000.0 + static_cast<double>(i), 0.001);
    EXPECT_EQ(m.samples(), FrameCostModel::window);
}

TEST(AutoWithinBudget, ChoosesAgainByTheMeasuredFrameWhereThereIsOne) {
    // A model of 1 microsecond a face drawn and nothing else (three samples on that line).
    FrameCostModel m;
    m.add(1000, 10, 0.001);
    m.add(2000, 70, 0.002);
    m.add(4000, 30, 0.004);
    ASSERT_NEAR(m.predict(3000, 0), 0.003, 1e-7);
    auto candidate = [](std::size_t faces, double error, bool judged, std::optional<double> measured) {
        AutoCandidate c;
        c.faces_drawn = faces;
        c.judged_error = error;
        c.eligible = judged;
        c.measured_seconds = measured;
        return c;
    };
    std::vector<AutoCandidate> c = {
        candidate(2000, 0.01, true, 0.0045),     // predicted 2 ms, but measured over a 3 ms budget
        candidate(2500, 0.02, true, {}),         // 2.5 ms: the least error that fits
        candidate(1000, 0.0, false, {}),         // fits, never judged (its error means nothing)
        candidate(2800, 0.015, true, {}),        // fits, judged only in part
        candidate(3500, 0.001, true, {}),        // predicted over
        candidate(1500, 0.03, true, 0.0029),     // measured within
    };
    c[3].judged_whole = false;
    const std::optional<std::size_t> best = choose_again_within(c, m, 0.003);
    ASSERT_TRUE(best);
    EXPECT_EQ(*best, 1u);
    const bool fits[] = {false, true, true, true, false, true};
    for (std::size_t i = 0; i < c.size(); ++i) {
        EXPECT_NEAR(c[i].predicted_seconds, m.predict(double(c[i].faces_drawn), 0.0), 1e-15) << i;
        EXPECT_NEAR(c[i].predicted_seconds, 1e-6 * double(c[i].faces_drawn), 1e-7) << i;
        EXPECT_EQ(c[i].fits, fits[i]) << i;
    }
    // Predictions scaled: 2.8 ms x 1.1 no longer fits, 2.5 ms x 1.1 does; measured frames decide alone.
    EXPECT_EQ(choose_again_within(c, m, 0.003, 1.1), std::optional<std::size_t>(1));
    EXPECT_FALSE(c[3].fits);
    EXPECT_TRUE(c[5].fits);
    EXPECT_EQ(choose_again_within(c, m, 0.003, 1.25), std::optional<std::size_t>(5));
    EXPECT_FALSE(c[1].fits);
    // Nothing judged whole fits: none.
    c[1].judged_error = 0.5;
    c[1].measured_seconds = 0.0031;
    c[5].eligible = false;
    EXPECT_FALSE(choose_again_within(c, m, 0.003));
}

TEST(BudgetController, ChoosesTheFinestLevelThatFits) {
    // Four levels keeping 100k, 50k, 20k, 5k faces; frames cost 1 us a face drawn, 10 ns a
    // fragment and 2 ms each; half the kept faces are drawn, 4 fragments a face drawn.
    BudgetController bc({100000, 50000, 20000, 5000});
    EXPECT_EQ(bc.choose(0.01).level, 0u);  // nothing measured: the finest level at full size
    const auto cost = [](double faces_drawn, double fragments) { return 1e-6 * faces_drawn + 1e-8 * fragments + 0.002; };
    bc.record(0, 1.0, frame(50000, 200000, cost(50000, 200000)));
    bc.record(3, 1.0, frame(2500, 10000, cost(2500, 10000)));
    bc.record(3, 0.5, frame(2500, 2500, cost(2500, 2500)));
    // Level 1 is predicted from level 0's shares: 25000 faces drawn, 100000 fragments.
    EXPECT_NEAR(bc.predict(1, 1.0), cost(25000, 100000), 1e-4);
    EXPECT_EQ(bc.choose(0.06).level, 0u);   // 0.054 s fits
    EXPECT_EQ(bc.choose(0.03).level, 1u);   // 0.028 s
    EXPECT_EQ(bc.choose(0.015).level, 2u);  // 0.0122 s
    const BudgetChoice low = bc.choose(0.0047);  // level 3 needs 0.0046 s at full size
    EXPECT_EQ(low.level, 3u);
    EXPECT_EQ(low.scale, 1.0);
    const BudgetChoice tiny = bc.choose(0.0001);  // nothing fits
    EXPECT_EQ(tiny.level, 3u);
    EXPECT_EQ(tiny.scale, BudgetController::scales.back());
    EXPECT_FALSE(tiny.fits);
    EXPECT_THROW(bc.record(4, 1.0, frame(1, 1, 0.001)), Error);
}

TEST(BudgetLadder, RemovesMoreAtEachStepAndKeepsItsRequests) {
    Grid g = make_curvilinear_grid("block", {12, 10, 8}, [] {
        std::vector<glm::dvec3> p;
        for (int k = 0; k < 8; ++k)
            for (int j = 0; j < 10; ++j)
                for (int i = 0; i < 12; ++i) p.emplace_back(i, j, k);
        return p;
    }());
    std::vector<double> f;
    for (const glm::dvec3& p : g.positions) f.push_back(std::sin(0.5 * p.x) + 0.3 * p.y * p.y + 0.1 * p.z);
    g.vertex_properties.add("density", f);
    Scene scene;
    scene.add(std::move(g));
    PreparedDecimation prepared(scene, "density");
    const BudgetLadder none = budget_ladder(prepared, {});
    ASSERT_GE(none.levels.size(), 2u);
    EXPECT_EQ(none.levels[0].decimation(), 0.0);
    EXPECT_EQ(none.requests[0].strategy, "");
    for (std::size_t l = 1; l < none.levels.size(); ++l) {
        EXPECT_LT(none.levels[l].faces_kept(), none.levels[l - 1].faces_kept());
        EXPECT_EQ(none.requests[l].strategy, "features");
        // Each level is what its request gives.
        EXPECT_EQ(prepared.level(none.requests[l]).faces_kept(), none.levels[l].faces_kept());
    }
    LevelRequest by_range;
    by_range.strategy = "uniform-range";
    by_range.buckets = 8;
    const BudgetLadder uniform = budget_ladder(prepared, by_range);
    EXPECT_EQ(uniform.requests[0].buckets, 8);
    for (std::size_t l = 1; l < uniform.levels.size(); ++l) EXPECT_EQ(uniform.requests[l].strategy, "uniform-range");
}

TEST(BudgetController, CountedLevelsAndSamplesWithoutFrames) {
    BudgetController bc({100000, 50000, 20000});
    const double a = 1e-7, b = 2e-8, c = 0.002;
    auto cost = [&](double f, double g) { return a * f + b * g + c; };
    // Samples of another ladder fit the model; the levels' counts are set without a frame.
    for (const auto& [f, g] : {std::pair{90000.0, 900000.0}, {90000.0, 225000.0}, {10000.0, 80000.0}, {10000.0, 20000.0}})
        bc.add_sample({f, g, cost(f, g)});
    bc.set_counts(0, 60000, 700000);
    bc.set_counts(1, 30000, 300000);
    bc.set_counts(2, 12000, 100000);
    for (std::size_t l = 0; l < 3; ++l) {
        const double f = l == 0 ? 60000 : l == 1 ? 30000 : 12000, g = l == 0 ? 700000 : l == 1 ? 300000 : 100000;
        EXPECT_NEAR(bc.predict(l, 1.0), cost(f, g), 1e-6) << l;  // the fit has a small ridge
        EXPECT_NEAR(bc.predict(l, 0.5), cost(f, 0.25 * g), 1e-6) << l;  // fragments follow the pixels
    }
    const BudgetChoice ch = bc.choose(cost(30000, 300000) + 1e-6);
    EXPECT_EQ(ch.level, 1u);
    EXPECT_EQ(ch.scale, 1.0);
    EXPECT_TRUE(ch.fits);
    EXPECT_THROW(bc.set_counts(3, 1, 1), Error);
    EXPECT_THROW(bc.set_counts(0, -1, 1), Error);
}

TEST(ParseDuration, MillisecondsOrSeconds) {
    EXPECT_DOUBLE_EQ(parse_duration_seconds("30ms"), 0.03);
    EXPECT_DOUBLE_EQ(parse_duration_seconds("30"), 0.03);
    EXPECT_DOUBLE_EQ(parse_duration_seconds("0.5s"), 0.5);
    EXPECT_THROW(parse_duration_seconds("fast"), Error);
    EXPECT_THROW(parse_duration_seconds("30min"), Error);
    EXPECT_THROW(parse_duration_seconds("-5ms"), Error);
    EXPECT_THROW(parse_duration_seconds("0"), Error);
    EXPECT_THROW(parse_duration_seconds("nanms"), Error);
}

}  // namespace
}  // namespace polyvol::pipeline
