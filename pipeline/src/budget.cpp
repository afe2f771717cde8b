// SPDX-License-Identifier: MIT
// The frame budget's cost model and level choice.
#include "polyvol/pipeline/budget.hpp"

#include <algorithm>
#include <cmath>

#include "polyvol/mesh/error.hpp"
#include "polyvol/pipeline.hpp"

namespace polyvol::pipeline {

namespace {

/// Solves the k x k system m x = r (k <= 3) by Gaussian elimination with partial pivoting;
/// false when it is singular.
bool solve(std::array<std::array<double, 3>, 3> m, std::array<double, 3> r, std::size_t k, std::array<double, 3>& x) {
    for (std::size_t c = 0; c < k; ++c) {
        std::size_t p = c;
        for (std::size_t i = c + 1; i < k; ++i)
            if (std::abs(m[i][c]) > std::abs(m[p][c])) p = i;
        if (std::abs(m[p][c]) < 1e-300) return false;
        std::swap(m[p], m[c]);
        std::swap(r[p], r[c]);
        for (std::size_t i = c + 1; i < k; ++i) {
            const double f = m[i][c] / m[c][c];
            for (std::size_t j = c; j < k; ++j) m[i][j] -= f * m[c][j];
            r[i] -= f * r[c];
        }
    }
    for (std::size_t c = k; c-- > 0;) {
        double s = r[c];
        for (std::size_t j = c + 1; j < k; ++j) s -= m[c][j] * x[j];
        x[c] = s / m[c][c];
    }
    return true;
}

}  // namespace

void FrameCostModel::add(double faces_drawn, double fragments, double seconds) {
    if (!std::isfinite(faces_drawn) || !std::isfinite(fragments) || !std::isfinite(seconds) || seconds < 0.0)
        throw Error("a frame's cost must be finite and non-negative");
    samples_.push_back({faces_drawn, fragments, seconds});
    if (samples_.size() > window) samples_.pop_front();
    fit();
}

void FrameCostModel::fit() {
    // Columns scaled to similar magnitudes (faces and fragments run to millions), a small
    // ridge so that frames which do not vary a term leave it near 0, and any term whose
    // coefficient comes out negative dropped and the rest refitted: a cost is never negative.
    std::array<double, 3> scale{1.0, 1.0, 1.0};
    for (const Sample& s : samples_) {
        scale[0] = std::max(scale[0], s.faces);
        scale[1] = std::max(scale[1], s.fragments);
    }
    std::array<bool, 3> on{true, true, true};
    for (int attempt = 0; attempt < 3; ++attempt) {
        std::array<std::size_t, 3> cols{};
        std::size_t k = 0;
        for (std::size_t j = 0; j < 3; ++j)
            if (on[j]) cols[k++] = j;
        std::array<std::array<double, 3>, 3> m{};
        std::array<double, 3> r{};
        for (const Sample& s : samples_) {
            const std::array<double, 3> x{s.faces / scale[0], s.fragments / scale[1], 1.0};
            for (std::size_t i = 0; i < k; ++i) {
                for (std::size_t j = 0; j < k; ++j) m[i][j] += x[cols[i]] * x[cols[j]];
                r[i] += x[cols[i]] * s.seconds;
            }
        }
        const double ridge = 1e-6 * static_cast<double>(samples_.size());
        for (std::size_t i = 0; i < k; ++i) m[i][i] += ridge;
        std::array<double, 3> x{};
        coef_ = {0.0, 0.0, 0.0};
        if (!solve(m, r, k, x)) return;
        bool negative = false;
        for (std::size_t i = 0; i < k; ++i) {
            if (x[i] < 0.0) {
                on[cols[i]] = false;
                negative = true;
            }
            coef_[cols[i]] = x[i] / scale[cols[i]];
        }
        if (!negative) return;
        if (!on[0] && !on[1] && !on[2]) break;
    }
    // Everything came out negative: the mean time as the fixed cost.
    double mean = 0.0;
    for (const Sample& s : samples_) mean += s.seconds;
    coef_ = {0.0, 0.0, samples_.empty() ? 0.0 : mean / static_cast<double>(samples_.size())};
}

double FrameCostModel::predict(double faces_drawn, double fragments) const {
    return coef_[0] * faces_drawn + coef_[1] * fragments + coef_[2];
}

BudgetController::BudgetController(std::vector<std::size_t> faces_kept)
    : faces_kept_(std::move(faces_kept)), measured_(faces_kept_.size()) {
    if (faces_kept_.empty()) throw Error("a frame budget needs at least one level");
}

void BudgetController::record(std::size_t level, double scale, const FrameStats& stats) {
    if (level >= faces_kept_.size()) throw Error("no level " + std::to_string(level) + " in the budget's ladder");
    if (!(scale > 0.0)) throw Error("a frame's resolution scale must be positive");
    const double faces = static_cast<double>(stats.faces_drawn);
    const double fragments = static_cast<double>(stats.fragments);
    model_.add(faces, fragments, stats.total_seconds);
    measured_[level] = Measured{faces, fragments / (scale * scale)};
}

void BudgetController::add_sample(const CostSample& sample) {
    model_.add(sample.faces_drawn, sample.fragments, sample.seconds);
}

void BudgetController::set_counts(std::size_t level, double faces_drawn, double fragments) {
    if (level >= faces_kept_.size()) throw Error("no level " + std::to_string(level) + " in the budget's ladder");
    if (!(faces_drawn >= 0.0) || !(fragments >= 0.0)) throw Error("a level's counts must be non-negative");
    measured_[level] = Measured{faces_drawn, fragments};
}

double BudgetController::predict(std::size_t level, double scale) const {
    if (model_.samples() == 0) return 0.0;
    Measured m;
    if (measured_[level]) {
        m = *measured_[level];
    } else {
        // The nearest measured level by faces kept: its share of kept faces drawn, and its
        // fragments per face drawn.
        std::size_t best = faces_kept_.size();
        double best_gap = 0.0;
        for (std::size_t l = 0; l < faces_kept_.size(); ++l) {
            if (!measured_[l]) continue;
            const double gap = std::abs(static_cast<double>(faces_kept_[l]) - static_cast<double>(faces_kept_[level]));
            if (best == faces_kept_.size() || gap < best_gap) {
                best = l;
                best_gap = gap;
            }
        }
        const Measured& near = *measured_[best];
        const double kept_near = std::max<double>(1.0, static_cast<double>(faces_kept_[best]));
        const double share = near.faces_drawn / kept_near;
        m.faces_drawn = share * static_cast<double>(faces_kept_[level]);
        m.fragments = near.faces_drawn > 0.0 ? near.fragments * m.faces_drawn / near.faces_drawn : near.fragments;
    }
    return model_.predict(m.faces_drawn, m.fragments * scale * scale);
}

BudgetChoice BudgetController::choose(double budget_seconds) const {
    if (model_.samples() == 0) return {};
    for (const double s : scales)
        for (std::size_t l = 0; l < faces_kept_.size(); ++l) {
            const double t = predict(l, s);
            if (t <= budget_seconds) return {l, s, t, true};
        }
    const std::size_t last = faces_kept_.size() - 1;
    return {last, scales.back(), predict(last, scales.back()), false};
}

double parse_duration_seconds(const std::string& text) {
    std::size_t used = 0;
    double v = 0.0;
    try {
        v = std::stod(text, &used);
    } catch (const std::exception&) {
        throw Error("'" + text + "' is not a time (say 30ms or 0.03s)");
    }
    const std::string unit = text.substr(used);
    double seconds;
    if (unit.empty() || unit == "ms") seconds = v * 1e-3;
    else if (unit == "s") seconds = v;
    else throw Error("'" + text + "': the unit must be ms or s");
    if (!std::isfinite(seconds) || !(seconds > 0.0)) throw Error("'" + text + "' is not a positive time");
    return seconds;
}

BudgetLadder budget_ladder(PreparedDecimation& prepared, const LevelRequest& finest,
                           std::span<const double> tf_points) {
    BudgetLadder ladder;
    if (finest.strategy.empty()) {
        Level all;
        for (const Grid& g : prepared.scene().grids()) {
            Mask m;
            m.vertex_active.assign(static_cast<std::size_t>(g.topology.n_vertices()), 1);
            m.face_active.assign(static_cast<std::size_t>(g.topology.n_faces()), 1);
            m.vertices_kept = m.vertex_active.size();
            m.faces_kept = m.face_active.size();
            all.masks.push_back(std::move(m));
        }
        ladder.levels.push_back(std::move(all));
    } else {
        ladder.levels.push_back(prepared.level(finest, tf_points));
    }
    ladder.requests.push_back(finest);
    const bool is_counted = !finest.strategy.empty() && !finest.is_local() &&
                            strategy_takes_count(parse_strategy(finest.strategy));
    LevelRequest coarse;
    coarse.strategy = is_counted ? finest.strategy : "features";
    coarse.keep = finest.keep;
    for (const double target : ladder_targets) {
        if (target <= ladder.levels.back().decimation() + 0.05) continue;
        coarse.target = target;
        Level l = prepared.level(coarse, tf_points);
        if (l.faces_kept() < ladder.levels.back().faces_kept()) {
            ladder.levels.push_back(std::move(l));
            ladder.requests.push_back(coarse);
        }
    }
    return ladder;
}

std::vector<std::size_t> faces_kept(std::span<const Level> ladder) {
    std::vector<std::size_t> kept;
    for (const Level& l : ladder) kept.push_back(l.faces_kept());
    return kept;
}

namespace {

/// `request` at `scale` of its image size (at least a pixel each way).
RenderRequest at_scale(const RenderRequest& request, double scale) {
    RenderRequest p = request;
    p.width = std::max(1, static_cast<int>(std::lround(request.width * scale)));
    p.height = std::max(1, static_cast<int>(std::lround(request.height * scale)));
    return p;
}

}  // namespace

std::optional<std::size_t> choose_again_within(std::span<AutoCandidate> candidates, const FrameCostModel& model,
                                               double budget, double scale) {
    std::optional<std::size_t> best;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        AutoCandidate& c = candidates[i];
        c.predicted_seconds = model.predict(static_cast<double>(c.faces_drawn), static_cast<double>(c.fragments));
        c.fits = c.measured_seconds.value_or(scale * c.predicted_seconds) <= budget;
        if (c.fits && c.eligible && c.judged_whole && (!best || c.judged_error < candidates[*best].judged_error))
            best = i;
    }
    return best;
}

CostSample probe_frame(Session& session, const RenderRequest& request, double scale, std::size_t* frames) {
    RenderRequest p = at_scale(request, scale);
    p.frames = 3;
    p.orbit = 0.0;
    p.keep_xray = false;
    const RenderResult r = session.render(p);
    if (frames) *frames += r.frames.size();
    // The frames of one view and mask draw alike: their counts are the first's.
    const FrameStats& st = r.frames.front();
    return {static_cast<double>(st.faces_drawn), static_cast<double>(st.fragments), r.median_frame_seconds()};
}

BudgetRender render_within_budget(Session& session, const RenderRequest& request, std::span<const Level> ladder,
                                  double budget_seconds, const ColourFrameSink& on_frame,
                                  std::span<const CostSample> samples) {
    if (!(budget_seconds > 0.0) || !std::isfinite(budget_seconds)) throw Error("--budget must be a positive time");
    if (ladder.empty()) throw Error("a frame budget needs at least one level");
    if (request.frames != 1) throw Error("--budget renders one frame; --frames must be 1");
    BudgetController controller(faces_kept(ladder));
    BudgetRender out;
    std::size_t shown = ladder.size();  // the level the renderer's masks hold
    if (!samples.empty()) {
        if (!request.tf) throw Error("a frame budget's counted levels need a transfer function (a colour frame)");
        for (const CostSample& s : samples) controller.add_sample(s);
        Renderer& rd = session.renderer();
        const Camera cam = make_camera(session.scene().grid_bounds(), request.camera, request.width, request.height);
        const FaceFootprint footprint = rd.face_footprint(cam);
        // The finest last: it is most often the one chosen, and left shown its empty cells
        // (which count_frame builds) need no rebuilding for the frame.
        for (std::size_t l = ladder.size(); l-- > 0;) {
            session.show(ladder[l]);
            shown = l;
            const FrameCounts n = rd.count_frame(footprint, *request.tf, request.options);
            controller.set_counts(l, static_cast<double>(n.faces_drawn), static_cast<double>(n.fragments));
        }
    } else {
        RenderRequest probe = request;
        probe.keep_xray = false;
        // Probe frames that vary faces and fragments apart, so both costs can be told: the
        // finest and coarsest levels at full size, and at half size (fragments a quarter, faces
        // alike). One frame each: the one frame this renders is as cold as they are (measured
        // on a 1M-tet block, medians of three predicted it 15-18 % low, single frames 5-8 %).
        const std::size_t coarsest = ladder.size() - 1;
        // A first, unrecorded frame fills the renderer's buffer pools.
        const std::pair<std::size_t, double> probes[] = {{0, 0.5}, {coarsest, 1.0}, {coarsest, 0.5}, {0, 1.0}};
        session.show(ladder[0]);
        (void)session.render(probe);
        for (const auto& [l, scale] : probes) {
            const RenderRequest p = at_scale(probe, scale);
            session.show(ladder[l]);
            shown = l;
            const RenderResult r = session.render(p);
            controller.record(l, scale, r.frames.front());
            out.probes.push_back({l, scale, r.frames.front().total_seconds});
        }
    }
    out.choice = controller.choose(budget_seconds);
    const RenderRequest chosen = at_scale(request, out.choice.scale);
    // Shown again, its masks would count as new and the frame rebuild their empty cells.
    if (shown != out.choice.level) session.show(ladder[out.choice.level]);
    out.result = session.render(chosen, on_frame);
    out.decimation = ladder[out.choice.level].decimation();
    out.coefficients = controller.model().coefficients();
    return out;
}

}  // namespace polyvol::pipeline
