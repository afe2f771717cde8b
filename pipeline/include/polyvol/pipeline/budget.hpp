// SPDX-License-Identifier: MIT
#pragma once
/// The frame budget: which decimation level (and, when that is not enough, which image
/// resolution) a frame should use to be rendered within a time, predicted from the frames
/// already measured on this scene. The web viewer uses it while the user drags; `polyvol
/// render --budget` uses it without a window.
///
/// The cost model is  seconds = a * faces_drawn + b * fragments + c  (set-up and binning
/// follow the faces, rasterising and compositing the fragments, c the fixed cost), fitted by
/// least squares with non-negative coefficients to the last frames measured. A level's faces
/// drawn and fragments are predicted from what was measured at that level (scaled by the
/// resolution: fragments follow the pixel count), else from the nearest measured level.
#include <array>
#include <cstddef>
#include <deque>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "polyvol/pipeline.hpp"
#include "polyvol/render/renderer.hpp"

namespace polyvol::pipeline {

class FrameCostModel {
public:
    /// How many of the latest frames the fit uses.
    static constexpr std::size_t window = 48;

    void add(double faces_drawn, double fragments, double seconds);
    /// Predicted seconds; with no frame measured, 0.
    double predict(double faces_drawn, double fragments) const;
    std::size_t samples() const { return samples_.size(); }
    /// a (seconds a face drawn), b (a fragment), c (a frame).
    const std::array<double, 3>& coefficients() const { return coef_; }

private:
    struct Sample {
        double faces, fragments, seconds;
    };
    void fit();
    std::deque<Sample> samples_;
    std::array<double, 3> coef_{0.0, 0.0, 0.0};
};

/// What the controller chose for a frame.
struct BudgetChoice {
    std::size_t level = 0;        ///< index into the ladder, 0 the finest
    double scale = 1.0;           ///< image resolution, 1 the full size
    double predicted_seconds = 0.0;
    bool fits = true;             ///< whether the prediction is within the budget
};

/// A ladder of levels, finest first (level 0 is what the user asked for; the others remove
/// more), and what frames measured at them did.
class BudgetController {
public:
    /// Resolution scales tried, largest first, once no level fits at full resolution.
    static constexpr std::array<double, 5> scales{1.0, 0.75, 0.5, 0.375, 0.25};

    /// faces_kept: per level of the ladder, the faces its mask keeps (non-increasing).
    explicit BudgetController(std::vector<std::size_t> faces_kept);

    std::size_t levels() const { return faces_kept_.size(); }
    /// Records a frame rendered at `level` and `scale`.
    void record(std::size_t level, double scale, const FrameStats& stats);
    /// A frame's cost for the model alone (a frame of another ladder, the same scene and view).
    void add_sample(const CostSample& sample);
    /// `level`'s faces drawn and fragments at scale 1 counted without a frame
    /// (Renderer::count_frame); a frame recorded at the level replaces them.
    void set_counts(std::size_t level, double faces_drawn, double fragments);
    /// The finest level at the largest scale predicted to take at most `budget_seconds`;
    /// the coarsest level at the smallest scale when nothing is. Before any frame is
    /// measured: level 0 at full size.
    BudgetChoice choose(double budget_seconds) const;
    /// The prediction for one level and scale.
    double predict(std::size_t level, double scale) const;
    const FrameCostModel& model() const { return model_; }

private:
    struct Measured {
        double faces_drawn = 0.0;
        double fragments = 0.0;  ///< at scale 1
    };
    std::vector<std::size_t> faces_kept_;
    std::vector<std::optional<Measured>> measured_;
    FrameCostModel model_;
};

/// "30ms", "0.03s", "30" (milliseconds) -> seconds. Throws polyvol::Error unless a
/// positive, finite time.
double parse_duration_seconds(const std::string& text);

/// The decimations (fractions of faces removed) a ladder adds beyond its finest level.
inline constexpr std::array<double, 5> ladder_targets{0.5, 0.7, 0.85, 0.93, 0.97};

/// A budget's ladder: `finest` (no decimation when its strategy is empty), then the levels
/// of ladder_targets that remove more, by finest's strategy when it has an N (else features)
/// and with its importance regions.
struct BudgetLadder {
    std::vector<Level> levels;
    std::vector<LevelRequest> requests;  ///< what gave each level (strategy "" for none)
};
BudgetLadder budget_ladder(PreparedDecimation& prepared, const LevelRequest& finest,
                           std::span<const double> tf_points = {});
std::vector<std::size_t> faces_kept(std::span<const Level> ladder);

struct BudgetProbe {
    std::size_t level;
    double scale;
    double seconds;
};

struct BudgetRender {
    std::vector<BudgetProbe> probes;  ///< frames measured to fit the model
    BudgetChoice choice;
    double decimation = 0.0;          ///< of the chosen level
    std::array<double, 3> coefficients{};
    RenderResult result;              ///< the chosen frame (at the chosen scale's size)
};

/// The automatic strategy's choice within `budget` made again after `model` changed: every
/// candidate predicted again from its counts, fitting by its measured frame where it has one
/// (AutoCandidate::measured_seconds) and by the prediction times `scale` elsewhere; returns the
/// least judged error among those judged whole (`eligible`) that fit, none when none does.
std::optional<std::size_t> choose_again_within(std::span<AutoCandidate> candidates, const FrameCostModel& model,
                                               double budget, double scale = 1.0);

/// The median of three frames of `request` at `scale` of its size with the session's current
/// masks (one frame on a shared machine can take twice as long, and the first after a mask
/// change also rebuilds the empty cells): the automatic strategy's probes, which predict many
/// levels' steady frames. `frames`, when given, counts the frames rendered.
CostSample probe_frame(Session& session, const RenderRequest& request, double scale, std::size_t* frames = nullptr);
/// Frames a process renders before it probes (unrecorded: the first frames fill the renderer's
/// buffer pools and fault fresh memory in; measured on the blunt fin at 500 x 500: 100, 60-90,
/// 40-60, then 38-40 ms).
inline constexpr int probe_warm_up_frames = 2;

/// Renders `request` (one frame) at the level of `ladder` and resolution predicted to fit
/// `budget_seconds`. Without `samples`: after a warm-up frame, one probe frame each of the
/// coarsest and finest level at full and half size fit the cost model. With `samples` (the
/// automatic strategy's probes of this scene and view, AutoReport::probes; colour frames): no
/// probes, and each level's faces drawn and fragments counted from the frame's face footprint.
BudgetRender render_within_budget(Session& session, const RenderRequest& request, std::span<const Level> ladder,
                                  double budget_seconds, const ColourFrameSink& on_frame = {},
                                  std::span<const CostSample> samples = {});

}  // namespace polyvol::pipeline
