// SPDX-License-Identifier: MIT
// The automatic strategy: its candidates, the judge's choice, and what it gives on the blunt fin.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <set>
#include <tuple>
#include <string>

#include "polyvol/pipeline.hpp"

namespace polyvol::pipeline {
namespace {

const std::string data_dir = POLYVOL_DATA_DIR;
const std::string fin = data_dir + "/bluntfinxyz.bin+" + data_dir + "/bluntfinq.bin";

Session& fin_session() {
    SceneRequest request;
    request.specs = {fin};
    static Session s(load_grids(request), SessionSetup("density"));
    return s;
}

/// auto with one of its aims: &LevelRequest::target, max_error or frame_budget.
LevelRequest auto_with(std::optional<double> LevelRequest::*aim, double value) {
    LevelRequest r;
    r.strategy = "auto";
    r.*aim = value;
    return r;
}

LevelRequest auto_at(double target) { return auto_with(&LevelRequest::target, target); }
LevelRequest auto_within(double seconds) { return auto_with(&LevelRequest::frame_budget, seconds); }

TEST(AutoStrategy, RefusesWhatItChoosesItself) {
    EXPECT_NO_THROW(auto_at(0.6).check("--strategy", false));
    LevelRequest r = auto_at(0.6);
    r.target.reset();
    EXPECT_THROW(r.check("--strategy", false), Error);
    r = auto_at(0.6);
    r.buckets = 4;
    EXPECT_THROW(r.check("--strategy", false), Error);
    r = auto_at(0.6);
    r.linear = 0.005;
    EXPECT_THROW(r.check("--strategy", false), Error);
    r = auto_at(0.6);
    r.use = {0};
    EXPECT_THROW(r.check("--strategy", false), Error);
    r = auto_at(1.5);
    EXPECT_THROW(r.check("--strategy", false), Error);
    // A maximum error instead of a target: not both, finite and not negative, auto only.
    r = auto_at(0.6);
    r.max_error = 0.05;
    EXPECT_THROW(r.check("--strategy", false), Error);
    r.target.reset();
    EXPECT_NO_THROW(r.check("--strategy", false));
    for (const double bad : {-0.01, std::nan(""), std::numeric_limits<double>::infinity()}) {
        r.max_error = bad;
        EXPECT_THROW(r.check("--strategy", false), Error) << bad;
    }
    LevelRequest features;
    features.strategy = "features";
    features.buckets = 4;
    features.max_error = 0.05;
    EXPECT_THROW(features.check("--strategy", false), Error);
    features.strategy.clear();
    features.buckets.reset();
    EXPECT_THROW(features.check("--decimate", false), Error);
    EXPECT_TRUE(auto_at(0.6).uses_local_fits());
    // The prepared decimation cannot render: auto goes through a session.
    EXPECT_THROW(fin_session().decimation().level(auto_at(0.6)), Error);
}

TEST(AutoStrategy, JudgesEveryCandidateNearTheTargetAndTakesTheLeastError) {
    Session& s = fin_session();
    AutoReport report;
    const LevelRequest chosen = s.resolve_auto(auto_at(0.6), &report);
    ASSERT_EQ(report.candidates.size(), 20u);  // 4 counted strategies x (plain + 4 relaxations)
    EXPECT_EQ(report.judge_size, 96);
    EXPECT_EQ(report.judge_views, 8);
    std::size_t eligible = 0;
    // Searched alone, in a preparation of its own (the session's reuses the searches auto made).
    SceneRequest request;
    request.specs = {fin};
    Scene scene = load_grids(request);
    PreparedDecimation fresh(scene, "density");
    const std::size_t reused = s.decimation().searches_reused();
    for (std::size_t i = 0; i < report.candidates.size(); ++i) {
        const AutoCandidate& c = report.candidates[i];
        // Each candidate is its strategy searched to the target (all five variants of a
        // strategy searched together): its own level says the same, N and decimation.
        const Level alone = fresh.level(c.request);
        const Level again = s.decimation().level(c.request);  // the search auto made, reused
        EXPECT_EQ(again.target->n, alone.target->n) << i;
        EXPECT_EQ(again.target->reached, alone.target->reached) << i;
        EXPECT_EQ(again.target->evaluations, alone.target->evaluations) << i;
        EXPECT_EQ(again.decimation(), alone.decimation()) << i;
        EXPECT_EQ(c.decimation, alone.decimation()) << i;
        EXPECT_EQ(std::optional<int>(c.buckets), alone.n) << i;
        EXPECT_EQ(c.decimation, alone.target->reached) << i;
        EXPECT_EQ(c.eligible, std::abs(c.decimation - 0.6) <= report.window) << i;
        if (!c.eligible) continue;
        ++eligible;
        EXPECT_GT(c.judged_error, 0.0);
        EXPECT_LE(report.candidates[report.chosen].judged_error, c.judged_error);
    }
    EXPECT_EQ(eligible, 9u);
    EXPECT_EQ(s.decimation().searches_reused(), reused + report.candidates.size());
    EXPECT_EQ(fresh.searches_reused(), 0u);
    EXPECT_TRUE(report.candidates[report.chosen].eligible);
    // The winner is judged over every view; a candidate the judge gave up on had a bound at
    // least the best error so far (checked above against the winner's).
    EXPECT_TRUE(report.candidates[report.chosen].judged_whole);
    EXPECT_EQ(chosen.strategy, report.candidates[report.chosen].request.strategy);
    EXPECT_EQ(chosen.linear, report.candidates[report.chosen].request.linear);
    EXPECT_EQ(chosen.target, std::optional<double>(0.6));
}

// level() reuses a target search only for the same strategy, relaxation, target and regions.
TEST(PreparedDecimationSearch, ReusesOnlyTheSameSearch) {
    SceneRequest request;
    request.specs = {fin};
    Scene scene = load_grids(request), other_scene = load_grids(request);
    PreparedDecimation p(scene, "density");
    LevelRequest r;
    r.strategy = "features";
    r.target = 0.6;
    const Level a = p.level(r);
    EXPECT_EQ(p.searches_reused(), 0u);
    EXPECT_EQ(p.level(r).target->n, a.target->n);
    EXPECT_EQ(p.searches_reused(), 1u);
    LevelRequest kept = r;  // a region kept whole: another search, another result
    kept.keep = {ImportanceRegion::box({-100, -100, -100}, {100, 100, 2.0})};
    LevelRequest kept_more = r;  // the same region but its upper corner
    kept_more.keep = {ImportanceRegion::box({-100, -100, -100}, {100, 100, 4.0})};
    LevelRequest relaxed = r;
    relaxed.linear = 0.005;
    LevelRequest lower = r;
    lower.target = 0.5;
    PreparedDecimation fresh(other_scene, "density");
    for (const LevelRequest& q : {kept, kept_more, relaxed, lower}) {
        const Level searched = p.level(q);
        const Level alone = fresh.level(q);
        EXPECT_EQ(searched.target->n, alone.target->n);
        EXPECT_EQ(searched.target->reached, alone.target->reached);
    }
    EXPECT_EQ(p.searches_reused(), 1u);
    EXPECT_NE(p.level(kept).target->reached, a.target->reached);
    EXPECT_NE(p.level(kept_more).target->reached, p.level(kept).target->reached);
    EXPECT_EQ(p.searches_reused(), 4u);
}

TEST(AutoStrategy, OnTheBluntFinBeatsEveryPaperStrategyAtSixtyPercent) {
    Session& s = fin_session();
    const Level level = s.decimate(auto_at(0.6));
    ASSERT_TRUE(level.automatic);
    const AutoCandidate& won = level.automatic->candidates[level.automatic->chosen];
    // Measured: uniform-histogram relaxed at 0.005 (N = 7), 59.3% of faces removed.
    EXPECT_EQ(won.request.label(), "uniform-histogram+linear");
    EXPECT_EQ(won.request.linear, std::optional<double>(0.005));
    EXPECT_EQ(level.n, std::optional<int>(7));
    EXPECT_EQ(level.faces(), 115816u);
    EXPECT_EQ(level.faces_kept(), 47123u);
    // The level is the winner's, mask for mask.
    const Level again = s.decimation().level(won.request);
    ASSERT_EQ(again.masks.size(), level.masks.size());
    EXPECT_EQ(again.masks[0].face_active, level.masks[0].face_active);
    EXPECT_EQ(again.boundaries, level.boundaries);
    // The full metric (32 pairs at 500 x 500): at most today's best at 60% (features + linear,
    // 0.043), and below plain features at the same target.
    const XrayError e = s.error(level, MetricRequest{});
    LevelRequest features;
    features.strategy = "features";
    features.target = 0.6;
    const XrayError ef = s.error(s.decimate(features), MetricRequest{});
    EXPECT_LE(e.error, 0.043);
    EXPECT_LT(e.error, ef.error);
}

TEST(AutoStrategy, WithAMaximumErrorRemovesTheMostFacesWithinIt) {
    Session& s = fin_session();
    const LevelRequest r = auto_with(&LevelRequest::max_error, 0.05);
    AutoReport report;
    const LevelRequest chosen = s.resolve_auto(r, &report);
    EXPECT_EQ(report.mode, "max-error");
    EXPECT_EQ(report.max_error, std::optional<double>(0.05));
    // The target bisected over 0..0.99 from 0.5, up after a step where a level judged so far
    // removes about the target or more within the limit, down otherwise, until the interval
    // is within the window.
    double lo = 0.0, hi = 0.99;
    ASSERT_FALSE(report.targets.empty());
    for (std::size_t k = 0; k < report.targets.size(); ++k) {
        const double t = report.targets[k];
        EXPECT_DOUBLE_EQ(t, k == 0 ? 0.5 : 0.5 * (lo + hi)) << k;
        bool within = false;  // among the levels judged by this step (searched for it or before)
        for (const AutoCandidate& c : report.candidates) {
            const bool judged_by_now = std::find(report.targets.begin(), report.targets.begin() + k + 1,
                                                 c.searched_for) != report.targets.begin() + k + 1;
            within |= judged_by_now && c.decimation >= t - report.window && c.judged_whole && c.judged_error <= 0.05;
        }
        (within ? lo : hi) = t;
    }
    EXPECT_LE(hi - lo, report.window);
    EXPECT_GT(2.0 * (hi - lo), report.window);  // it stopped at the first interval within the window
    // Measured on the blunt fin: the steps 0.5 up, 0.745 down, 0.6225 down, then up three times.
    EXPECT_EQ(report.targets.size(), 6u);
    EXPECT_DOUBLE_EQ(report.targets[1], 0.745);
    // Each level judged once.
    std::set<std::tuple<std::string, std::optional<double>, int>> levels;
    for (const AutoCandidate& c : report.candidates) {
        EXPECT_TRUE(c.eligible);
        EXPECT_TRUE(levels.insert({c.request.strategy, c.request.linear, c.buckets}).second) << c.request.label();
    }
    // The winner: judged whole within the limit, and no level judged whole within it removes more.
    const AutoCandidate& won = report.candidates[report.chosen];
    EXPECT_TRUE(won.judged_whole);
    EXPECT_LE(won.judged_error, 0.05);
    for (const AutoCandidate& c : report.candidates)
        if (c.judged_whole && c.judged_error <= 0.05) {
            EXPECT_LE(c.decimation, won.decimation) << c.request.label();
        }
    // Measured: features relaxed at 0.005, N = 8, 60.6% removed, judged 0.0441.
    EXPECT_EQ(won.request.label(), "features+linear");
    EXPECT_EQ(won.request.linear, std::optional<double>(0.005));
    EXPECT_EQ(won.buckets, 8);
    // The request returned is the winner's level at its N (no target to search again).
    EXPECT_EQ(chosen.strategy, "features");
    EXPECT_EQ(chosen.buckets, std::optional<int>(8));
    EXPECT_FALSE(chosen.target);
    const Level level = s.decimate(r);
    EXPECT_EQ(level.faces_kept(), 45648u);
    ASSERT_TRUE(level.automatic);
    EXPECT_EQ(level.decimation(), won.decimation);
    // The judged error is the paper's metric at the judge's size and views.
    MetricRequest small;
    small.size = report.judge_size;
    small.views = report.judge_views;
    EXPECT_NEAR(s.error(level, small).error, won.judged_error, 1e-12);
}

TEST(AutoStrategy, WithAMaximumErrorNoLevelMeetsSaysSo) {
    Session& s = fin_session();
    const LevelRequest r = auto_with(&LevelRequest::max_error, 1e-6);
    try {
        (void)s.resolve_auto(r);
        FAIL() << "no level of the blunt fin errs 1e-6";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("--max-error 1e-06: no candidate level errs that little"), std::string::npos)
            << e.what();
    }
}

RenderRequest fin_frame(const TransferFunction& tf) {
    RenderRequest f;
    f.tf = &tf;
    f.width = 160;
    f.height = 120;
    return f;
}

// Within a frame budget the choice depends on the machine's speed (the probe frames); what is
// checked is how it follows from what the report says it measured.
TEST(AutoStrategy, WithinAFrameBudgetTakesTheLeastErrorAmongTheLevelsPredictedToFit) {
    Session& s = fin_session();
    const TransferFunction tf = read_transfer_function(data_dir + "/bluntfin_density_tf.json");
    const RenderRequest frame = fin_frame(tf);
    // The undecimated frame's prediction, from a budget it cannot meet.
    AutoReport tight;
    const LevelRequest fastest = s.resolve_auto_within(auto_within(1e-9), frame, &tight);
    EXPECT_EQ(tight.mode, "budget");
    EXPECT_EQ(tight.probe_frames, 14u);  // two warm-up frames, four probes of three frames each
    EXPECT_EQ(tight.probes.size(), 4u);
    EXPECT_FALSE(tight.fits);
    EXPECT_FALSE(tight.none_chosen);
    ASSERT_FALSE(tight.candidates.empty());
    for (const AutoCandidate& c : tight.candidates) {
        EXPECT_FALSE(c.fits);
        EXPECT_LE(tight.candidates[tight.chosen].predicted_seconds, c.predicted_seconds);  // the fastest
    }
    EXPECT_EQ(fastest.strategy, tight.candidates[tight.chosen].request.strategy);
    EXPECT_EQ(fastest.buckets, std::optional<int>(tight.candidates[tight.chosen].buckets));
    // Nothing fits: the target went up at every step.
    EXPECT_GT(tight.targets.back(), 0.95);

    // A budget between the fastest level's prediction and the whole scene's.
    const double budget = 0.5 * (tight.candidates[tight.chosen].predicted_seconds + tight.full_predicted_seconds);
    AutoReport r;
    const LevelRequest chosen = s.resolve_auto_within(auto_within(budget), frame, &r);
    ASSERT_FALSE(r.none_chosen);
    const Camera cam = make_camera(s.scene().grid_bounds(), frame.camera, frame.width, frame.height);
    const auto seconds = [&](const AutoCandidate& c) {
        return c.measured_seconds.value_or(r.prediction_scale * c.predicted_seconds);
    };
    std::optional<std::size_t> least_error, quickest;
    std::size_t measured = 0;
    for (std::size_t i = 0; i < r.candidates.size(); ++i) {
        const AutoCandidate& c = r.candidates[i];
        // Each prediction: the counts of its frame (rendered here), through the cost model.
        s.show(s.decimation().level(c.at_n()));
        Image img;
        const FrameStats st = s.renderer().render(cam, tf, frame.options, img);
        EXPECT_EQ(c.faces_drawn, st.faces_drawn) << c.request.label();
        EXPECT_EQ(c.fragments, st.fragments) << c.request.label();
        EXPECT_DOUBLE_EQ(c.predicted_seconds, r.cost[0] * double(c.faces_drawn) + r.cost[1] * double(c.fragments) +
                                                  r.cost[2]);
        // What fits: the frame measured when the choice was checked on it, else the prediction (scaled by the
        // most the model missed a frame measured over the budget).
        EXPECT_EQ(c.fits, seconds(c) <= budget);
        if (c.measured_seconds) {
            ++measured;
            if (i != r.chosen) {
                EXPECT_GT(*c.measured_seconds, budget) << "a level is checked again only when over";
            }
        }
        if (c.fits && c.eligible && c.judged_whole &&
            (!least_error || c.judged_error < r.candidates[*least_error].judged_error))
            least_error = i;
        if (!quickest || seconds(c) < seconds(r.candidates[*quickest])) quickest = i;
    }
    s.show_all();
    EXPECT_GE(measured, 1u);
    EXPECT_LE(measured, std::size_t(AutoReport::budget_checks));
    EXPECT_EQ(r.probes.size(), 4u + measured);
    // Scaled only after a check over the budget (by each check's model, so not re-derived here).
    const bool over = std::any_of(r.candidates.begin(), r.candidates.end(), [&](const AutoCandidate& c) {
        return c.measured_seconds && *c.measured_seconds > budget;
    });
    if (over) {
        EXPECT_GE(r.prediction_scale, 1.0);
    } else {
        EXPECT_EQ(r.prediction_scale, 1.0);
    }
    const AutoCandidate& won = r.candidates[r.chosen];
    // The least judged error that fits; when the checks leave none, the fastest.
    EXPECT_EQ(r.chosen, r.fits ? *least_error : *quickest);
    if (r.fits) {
        EXPECT_TRUE(won.fits);
        EXPECT_TRUE(won.judged_whole);
    }
    EXPECT_EQ(chosen.strategy, won.at_n().strategy);
    EXPECT_EQ(chosen.linear, won.at_n().linear);
    EXPECT_EQ(chosen.buckets, won.at_n().buckets);
    EXPECT_EQ(chosen.boundaries, won.at_n().boundaries);
    EXPECT_EQ(chosen.isolated, won.at_n().isolated);
    // The bisection went down after every step where a level removing about the target or less fits (as predicted
    // then: `eligible`, since the check of the choice may have changed the model since); then the targets above
    // the least that fits.
    double lo = 0.0, hi = 0.99;
    std::size_t k = 0;
    for (; hi - lo > r.window; ++k) {
        ASSERT_LT(k, r.targets.size());
        const double t = r.targets[k];
        EXPECT_DOUBLE_EQ(t, k == 0 ? 0.5 : 0.5 * (lo + hi)) << k;
        bool fits = false;
        for (const AutoCandidate& c : r.candidates) {
            const bool by_now = std::find(r.targets.begin(), r.targets.begin() + k + 1, c.searched_for) !=
                                r.targets.begin() + k + 1;
            fits |= by_now && c.decimation <= t + r.window && c.eligible;
        }
        (fits ? hi : lo) = t;
    }
    for (const double above : AutoReport::budget_targets_above)
        if (hi + above < 0.99) {
            ASSERT_LT(k, r.targets.size());
            EXPECT_DOUBLE_EQ(r.targets[k++], hi + above);
        }
    EXPECT_EQ(k, r.targets.size());

    // A budget the whole scene meets: no decimation.
    AutoReport loose;
    EXPECT_TRUE(s.resolve_auto_within(auto_within(1000.0), frame, &loose).strategy.empty());
    EXPECT_TRUE(loose.none_chosen);
    EXPECT_TRUE(loose.candidates.empty());
    EXPECT_LE(loose.full_predicted_seconds, 1000.0);
}

TEST(AutoStrategy, WithinAFrameBudgetRefinesTheChosenBoundaries) {
    Session& s = fin_session();
    const TransferFunction tf = read_transfer_function(data_dir + "/bluntfin_density_tf.json");
    const RenderRequest frame = fin_frame(tf);
    AutoReport tight;
    s.resolve_auto_within(auto_within(1e-9), frame, &tight);
    // A budget some paper level fits (the probes of each call differ, so a budget between the fastest level's
    // prediction and the whole scene's may fit none: then one nearer the whole scene's).
    AutoReport r;
    LevelRequest chosen;
    double budget = 0.0;
    for (const double towards_full : {0.5, 0.7, 0.85, 0.95}) {
        budget = tight.candidates[tight.chosen].predicted_seconds +
                 towards_full * (tight.full_predicted_seconds - tight.candidates[tight.chosen].predicted_seconds);
        r = AutoReport{};
        chosen = s.resolve_auto_within(auto_within(budget), frame, &r);
        if (!r.none_chosen && std::any_of(r.candidates.begin(), r.candidates.end(), [](const AutoCandidate& c) {
                return c.refinement_round < 0 && c.eligible;
            }))
            break;
    }
    ASSERT_FALSE(r.none_chosen);
    // The paper strategies' best, where the refinement starts (what fitted when it was judged: before the
    // choice was checked on a frame).
    std::optional<std::size_t> paper_best;
    std::vector<std::vector<std::size_t>> rounds;
    for (std::size_t i = 0; i < r.candidates.size(); ++i) {
        const AutoCandidate& c = r.candidates[i];
        if (c.refinement_round < 0) {
            EXPECT_TRUE(rounds.empty()) << "the refinement comes after the strategies' levels";
            if (c.eligible && c.judged_whole && (!paper_best || c.judged_error < r.candidates[*paper_best].judged_error))
                paper_best = i;
            continue;
        }
        ASSERT_LE(std::size_t(c.refinement_round), rounds.size());
        if (std::size_t(c.refinement_round) == rounds.size()) rounds.emplace_back();
        rounds[std::size_t(c.refinement_round)].push_back(i);
        EXPECT_EQ(c.request.strategy, "user");
        if (c.request.isolated) {
            EXPECT_EQ(c.request.linear, std::optional<double>(AutoReport::refine_linear));
        }
        EXPECT_DOUBLE_EQ(c.decimation, s.decimation().level(c.request).decimation());
    }
    ASSERT_TRUE(paper_best);
    // The start: the paper best's boundaries with isolated removals, or with its own relaxation when those do not
    // fit (here, at 160 x 120, they join empty cells to visible ones: the frame draws more).
    ASSERT_GE(rounds.size(), 2u);
    ASSERT_GE(rounds[0].size(), 1u);
    ASSERT_LE(rounds[0].size(), 2u);
    const AutoCandidate& first = r.candidates[rounds[0][0]];
    // (Levels of equal error may be the same level reached by two strategies: the one judged first won.)
    for (std::size_t i = 0; i < rounds[0][0]; ++i) {
        const AutoCandidate& c = r.candidates[i];
        if (c.eligible && c.judged_whole && c.judged_error == r.candidates[*paper_best].judged_error &&
            s.decimation().level(c.at_n()).boundaries == first.request.boundaries)
            paper_best = i;
    }
    const std::vector<double> paper_boundaries = s.decimation().level(r.candidates[*paper_best].at_n()).boundaries;
    EXPECT_EQ(first.request.boundaries, paper_boundaries);
    EXPECT_TRUE(first.request.isolated);
    EXPECT_EQ(rounds[0].size() == 2, !first.eligible);  // eligible: judged, for it fitted
    const AutoCandidate& start = r.candidates[rounds[0].back()];
    EXPECT_EQ(start.request.boundaries, paper_boundaries);
    ASSERT_TRUE(start.eligible);
    if (!first.eligible) {
        EXPECT_FALSE(start.request.isolated);
        EXPECT_EQ(start.request.linear, r.candidates[*paper_best].request.linear);
    }
    for (std::size_t k = 1; k < rounds.size(); ++k)
        for (const std::size_t i : rounds[k]) {
            EXPECT_EQ(r.candidates[i].request.isolated, start.request.isolated);
            EXPECT_EQ(r.candidates[i].request.linear, start.request.linear);
        }
    // Each round moves one boundary from the last round's best: one of the evenly spaced
    // positions added, or one boundary taken out; it goes on while the best gains 1%.
    const Histogram& h = s.decimation().histogram();
    auto is_position = [&](double b) {
        for (int k = 1; k < AutoReport::refine_positions; ++k)
            if (b == h.min + (h.max - h.min) * k / AutoReport::refine_positions) return true;
        return false;
    };
    std::size_t best = rounds[0].back(), improved = 0, evaluated = rounds[0].size();
    for (std::size_t k = 1; k < rounds.size(); ++k) {
        const std::vector<double>& from = r.candidates[best].request.boundaries;
        std::optional<std::size_t> round_best;
        for (const std::size_t i : rounds[k]) {
            const std::vector<double>& b = r.candidates[i].request.boundaries;
            std::vector<double> added, removed;
            std::set_difference(b.begin(), b.end(), from.begin(), from.end(), std::back_inserter(added));
            std::set_difference(from.begin(), from.end(), b.begin(), b.end(), std::back_inserter(removed));
            EXPECT_EQ(added.size() + removed.size(), 1u) << k;
            if (added.size() == 1) {
                EXPECT_TRUE(is_position(added[0])) << added[0];
            }
            const AutoCandidate& c = r.candidates[i];
            if (c.eligible && c.judged_whole && (!round_best || c.judged_error < r.candidates[*round_best].judged_error))
                round_best = i;
        }
        // Every move of the round was made, unless the work cap cut it short.
        std::size_t positions_free = 0;
        for (int j = 1; j < AutoReport::refine_positions; ++j)
            positions_free += std::find(from.begin(), from.end(), h.min + (h.max - h.min) * j /
                                                                             AutoReport::refine_positions) == from.end();
        const std::size_t moves = positions_free + (from.size() > 1 ? from.size() : 0);
        if (r.refinement_capped && k + 1 == rounds.size()) {
            EXPECT_LE(rounds[k].size(), moves);
        } else {
            EXPECT_EQ(rounds[k].size(), moves) << k;
        }
        evaluated += rounds[k].size();
        const bool better = round_best && r.candidates[*round_best].judged_error <
                                              (1.0 - AutoReport::refine_gain) * r.candidates[best].judged_error;
        if (k + 1 < rounds.size()) {
            ASSERT_TRUE(better) << "a round follows only one that gained";
        }
        if (better) best = *round_best, ++improved;
    }
    EXPECT_EQ(improved, r.refinement_rounds);
    EXPECT_LE(evaluated, std::size_t(AutoReport::refine_face_work / 115816.0));
    // Before the choice was checked on a frame, the least judged error of all that fitted won, the refinement's
    // best or better; the check then takes the least error that still fits (the other test re-derives it).
    EXPECT_EQ(chosen.boundaries, r.candidates[r.chosen].at_n().boundaries);
    const bool rechosen = std::any_of(r.candidates.begin(), r.candidates.end(), [&](const AutoCandidate& c) {
        return c.measured_seconds && *c.measured_seconds > budget;
    });
    if (!rechosen) {
        EXPECT_TRUE(r.candidates[r.chosen].fits);
        for (const AutoCandidate& c : r.candidates)
            if (c.eligible && c.judged_whole) {
                EXPECT_LE(r.candidates[r.chosen].judged_error, c.judged_error);
            }
        EXPECT_LE(r.candidates[r.chosen].judged_error, r.candidates[best].judged_error);
        EXPECT_GE(r.chosen, rounds[0][0]);
    }
}

TEST(AutoStrategy, WithinAFrameBudgetRefusesWhatItCannotWeigh) {
    Session& s = fin_session();
    const TransferFunction tf = read_transfer_function(data_dir + "/bluntfin_density_tf.json");
    RenderRequest xray = fin_frame(tf);
    xray.tf = nullptr;
    xray.xray = XrayRamp{0.5, 1.5};
    EXPECT_THROW(s.resolve_auto_within(auto_within(0.02), xray), Error);
    EXPECT_THROW(s.resolve_auto_within(auto_at(0.6), fin_frame(tf)), Error);  // no budget
    EXPECT_THROW(s.decimate(auto_within(0.02)), Error);  // a budget needs the frame
    LevelRequest both = auto_within(0.02);
    both.target = 0.6;
    EXPECT_THROW(both.check("--decimate", true), Error);
    EXPECT_THROW(auto_within(0.0).check("--decimate", true), Error);
    EXPECT_NO_THROW(auto_within(0.02).check("--decimate", true));
}

// A field of known structure: f = |x - 4.5| on a 10 x 10 x 10 block of unit cells, linear on
// each side of a kink between the planes x = 4 and x = 5. The renderer draws a removed region
// linearly, so every interior vertex can go within no error but those of the two planes
// around the kink (their neighbourhoods bend); removing those merges the kink away (the span
// from x = 3 to x = 6 drawn at 1.5 where the field dips to 0.5). By hand: the faces kept are
// the 6 x 81 exterior ones, the 81 of each of the two planes and the 2 x 8 x 9 interior faces
// between them, 792 of the block's 3 x 10 x 81 = 2430.
Session kink_session() {
    std::vector<glm::dvec3> p;
    for (int k = 0; k < 10; ++k)
        for (int j = 0; j < 10; ++j)
            for (int i = 0; i < 10; ++i) p.emplace_back(i, j, k);
    Grid g = make_curvilinear_grid("kink", {10, 10, 10}, p);
    std::vector<double> f;
    for (const glm::dvec3& q : g.positions) f.push_back(std::abs(q.x - 4.5));
    g.vertex_properties.add("density", f);
    Scene scene;
    scene.add(std::move(g));
    return Session(std::move(scene), SessionSetup("density"));
}

TEST(AutoStrategy, OnAKinkedFieldRemovesAllButThePlanesAroundTheKink) {
    Session s = kink_session();
    const Level most = s.decimate(auto_with(&LevelRequest::max_error, 1e-4));
    EXPECT_EQ(most.faces(), 2430u);
    EXPECT_EQ(most.faces_kept(), 792u);
    ASSERT_TRUE(most.automatic);
    const AutoCandidate& won = most.automatic->candidates[most.automatic->chosen];
    EXPECT_LT(won.judged_error, 1e-4);
    // Every level judged that removes more merges the kink away: far past the limit.
    std::size_t removing_more = 0;
    for (const AutoCandidate& c : most.automatic->candidates)
        if (c.decimation > won.decimation) {
            ++removing_more;
            EXPECT_GT(c.judged_error, 0.01) << c.request.label() << " N=" << c.buckets;
        }
    EXPECT_GT(removing_more, 5u);
    // At that rate as a target: the same level, judged as good as exact.
    const Level at = s.decimate(auto_at(1.0 - 792.0 / 2430.0));
    EXPECT_EQ(at.faces_kept(), 792u);
    EXPECT_LT(at.automatic->candidates[at.automatic->chosen].judged_error, 1e-4);
}

TEST(AutoStrategy, WithoutACandidateInTheWindowTakesTheNearest) {
    Session& s = fin_session();
    AutoReport report;
    // 0.999: no strategy gets within 0.02 on the blunt fin; the nearest ones compete.
    (void)s.resolve_auto(auto_at(0.999), &report);
    double nearest = 1.0;
    for (const AutoCandidate& c : report.candidates) nearest = std::min(nearest, std::abs(c.decimation - 0.999));
    ASSERT_GT(nearest, report.window);
    for (const AutoCandidate& c : report.candidates)
        EXPECT_EQ(c.eligible, std::abs(c.decimation - 0.999) <= nearest + 1e-12);
    EXPECT_TRUE(report.candidates[report.chosen].eligible);
}

}  // namespace
}  // namespace polyvol::pipeline

namespace polyvol::pipeline {
namespace {

TEST(ColourError, IsTheRmsOfTheColourImagesFromTheMetricsViews) {
    Session& s = fin_session();
    const TransferFunction tf = read_transfer_function(data_dir + "/bluntfin_density_tf.json");
    ColourErrorRequest request;
    request.tf = &tf;
    request.views = 3;
    request.size = 64;
    LevelRequest features;
    features.strategy = "features";
    features.buckets = 4;
    const Level level = s.decimate(features);

    const ColourError e = s.colour_error(level, request);
    ASSERT_EQ(e.view_errors.size(), 3u);
    // Independently: the same cameras, rendered here, compared channel by channel.
    const auto directions = hemisphere_view_directions();
    Renderer& r = s.renderer();
    double mse = 0.0;
    for (int v = 0; v < 3; ++v) {
        Image full, dec;
        const Camera cam = error_view_camera(s.scene().grid_bounds(), directions[std::size_t(v)], 64);
        s.show_all();
        r.render(cam, tf, request.render, full);
        s.show(level);
        r.render(cam, tf, request.render, dec);
        double sum = 0.0;
        for (std::size_t i = 0; i < full.rgba.size(); ++i)
            if (i % 4 != 3) sum += (double(full.rgba[i]) - dec.rgba[i]) * (double(full.rgba[i]) - dec.rgba[i]);
        const double rms = std::sqrt(sum / (3.0 * 64 * 64));
        EXPECT_NEAR(e.view_errors[std::size_t(v)], rms, 1e-12) << v;
        mse += rms * rms;
    }
    EXPECT_NEAR(e.error, std::sqrt(mse / 3.0), 1e-12);
    EXPECT_GT(e.error, 0.0);
    // The reference is kept: a second call renders the decimated images only.
    const ColourError again = s.colour_error(level, request);
    EXPECT_EQ(again.reference_seconds, 0.0);
    EXPECT_EQ(again.view_errors, e.view_errors);
    // The undecimated scene has no error.
    s.show_all();
    Level all;
    for (const Grid& g : s.scene().grids()) {
        Mask m;
        m.vertex_active.assign(std::size_t(g.topology.n_vertices()), 1);
        m.face_active.assign(std::size_t(g.topology.n_faces()), 1);
        all.masks.push_back(std::move(m));
    }
    EXPECT_EQ(s.colour_error(all, request).error, 0.0);
    request.tf = nullptr;
    EXPECT_THROW(s.colour_error(level, request), Error);
}

}  // namespace
}  // namespace polyvol::pipeline
