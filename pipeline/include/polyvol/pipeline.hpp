// SPDX-License-Identifier: MIT
#pragma once
/// polyvol::pipeline — the one front door for every front end (the `polyvol` command, the
/// web viewer, the Python module). It puts convert/, decimate/ and render/ together; nothing
/// above it holds pipeline logic. Depends on those three and mesh/.
///
/// A session of work, in the order a front end calls it:
///
///   Scene scene = pipeline::load_grids({{"grid.xyz+grid.q"}});        // specs -> one scene
///   pipeline::Session s(std::move(scene), pipeline::SessionSetup("density"));
///   pipeline::Level lv = s.decimate({.strategy = "features", .buckets = 4});
///   s.show(lv);                                                      // masks on, no recompute
///   pipeline::RenderResult r = s.render({.tf = &tf, .width = 500, .height = 500}, on_frame);
///   XrayError e = s.error(lv, {});                                   // the paper's metric
///
/// - Scenes: load() / load_grids() read specs ("grid.xyz+grid.q", "mesh.vtu", ...) with the
///   PLOT3D layout options, optionally split curvilinear blocks into tetrahedra; wall_flags()
///   turns "k=1" / "2:jmax" specs into per-face opaque flags.
/// - Levels: a LevelRequest (strategy and its N, a target fraction, user boundaries, the
///   linear relaxation, the local baseline, importance regions) checked by check(), turned
///   into a Level (one Mask per grid, the boundaries, timings) by a PreparedDecimation, which
///   builds the field values, the scene-wide histogram and the neighbour lists once and reuses
///   them for every level. Levels are plain values: keep as many as you like and show() any.
/// - Rendering: a RenderRequest (camera from an orbit or eye/centre/up, transfer function or
///   x-ray ramp, render options, size, frames of a turntable) gives a RenderResult (per-frame
///   FrameStats, the x-ray images and their shared normalisation).
/// - Quality: the paper's x-ray error metric of a level (MetricRequest -> XrayError, with the
///   free-stream ramps), and the sweep over strategies (SweepRequest -> SweepRow per level).
/// - Reports: polyvol/pipeline/report.hpp gives the JSON every command prints with --json.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

#include "polyvol/convert/scene_io.hpp"
#include "polyvol/decimate.hpp"
#include "polyvol/mesh/scene.hpp"
#include "polyvol/render.hpp"

namespace polyvol::pipeline {

/// Called with (done, total) as long work advances; may be empty.
using Progress = std::function<void(std::size_t done, std::size_t total)>;

// ---------------------------------------------------------------------------------- scenes

struct SceneRequest {
    std::vector<std::string> specs;  ///< input specs, one grid file each, '+' before its data files
    LoadOptions load;                ///< forced format, PLOT3D layout, gamma
    bool tetrahedra = false;         ///< split every curvilinear block into 5 tetrahedra a hexahedron
};

/// Every spec read into one scene (grids and surfaces). Throws polyvol::Error naming the file.
Scene load(const SceneRequest& request);
/// load(), for work on grids: an error when the scene has none; with `tetrahedra` each
/// curvilinear block split (surfaces kept).
Scene load_grids(const SceneRequest& request);

/// Walls from specs: "k=1" (every curvilinear grid), "N:k=1" (grid N, from 1); per grid one
/// flag per face, empty for a grid without walls. Throws polyvol::Error naming the spec.
std::vector<std::vector<std::uint8_t>> wall_flags(const Scene& scene, std::span<const std::string> specs);

/// The field a command works on: the requested one, else the transfer function's, else
/// "density".
std::string field_for(const std::string& requested, const TransferFunction* tf);

/// Limits the threads of every parallel step while it lives (0: all cores).
class ThreadLimit {
public:
    explicit ThreadLimit(int threads);
    ~ThreadLimit();
    ThreadLimit(const ThreadLimit&) = delete;
    ThreadLimit& operator=(const ThreadLimit&) = delete;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// ---------------------------------------------------------------------------------- levels

/// What decimation to do: one of the paper's bucket strategies (or the local baseline) with
/// its parameter. Option names in messages are the command line's.
struct LevelRequest {
    /// uniform-range, uniform-histogram, curvature, features, tf, user, local or auto; "" = none.
    std::string strategy;
    std::optional<int> buckets;        ///< N of the counted strategies
    std::vector<double> boundaries;    ///< the user strategy's, ascending
    std::vector<int> use;              ///< keep only these boundaries (indices from 0)
    std::optional<double> target;      ///< wanted fraction of faces removed: searches N
    std::vector<ImportanceRegion> keep;  ///< regions kept whole
    std::optional<double> tolerance;   ///< the local baseline's (default 0.01 of the range)
    std::optional<double> linear;      ///< polyvol's linear relaxation of a bucket strategy
    /// With linear or local: no two neighbours both go by the plane fit, the most linear
    /// first (LocalOptions::isolated)
    bool isolated = false;
    /// auto, instead of a target: the most faces removed with a judged error at most this
    std::optional<double> max_error;
    /// auto, instead of a target: the least judged error among the levels predicted to render
    /// a frame within this many seconds (render --budget; Session::resolve_auto_within)
    std::optional<double> frame_budget;
    /// auto: the metric's x-ray ramps it judges candidates by (free stream given, or the Q
    /// file's at gamma).
    std::optional<double> free_stream;
    double gamma = 1.4;

    /// Throws polyvol::Error for impossible combinations; `flag` names the strategy option in
    /// messages ("--strategy", "--decimate"), `has_tf` whether a transfer function was given.
    void check(const std::string& flag, bool has_tf) const;
    bool is_local() const { return strategy == "local"; }
    bool is_auto() const { return strategy == "auto"; }
    /// Plane fits to neighbourhoods (the local baseline, linear, auto): needs every grid's CSR.
    bool uses_local_fits() const { return is_local() || is_auto() || linear.has_value(); }
    /// A name for reports: the strategy, "+linear" when relaxed, "+isolated" when its
    /// plane-fit removals are isolated.
    std::string label() const { return strategy + (linear ? "+linear" : "") + (isolated ? "+isolated" : ""); }
    double local_tolerance() const { return tolerance.value_or(0.01); }
};

/// The names LevelRequest::strategy takes (for the front ends' option checks and menus).
std::span<const std::string_view> level_strategy_names();

/// One candidate of the automatic strategy: a paper strategy at a target, relaxed or not.
struct AutoCandidate {
    LevelRequest request;
    double searched_for = 0.0;  ///< the target its search was given
    int buckets = 0;            ///< the N its target search found
    double decimation = 0.0;
    double judged_error = 0.0;  ///< the paper's metric at the judge's size and views
    /// false: the judge stopped once this candidate could not win (or, with a maximum error,
    /// once it was past it), and judged_error is the lower bound it had reached
    bool judged_whole = true;
    bool eligible = false;      ///< its decimation within AutoReport::window of its target: judged
    /// Within a frame budget: the frame's faces drawn and fragments (Renderer::count_frame),
    /// the seconds the cost model predicts from them, and whether that is within the budget.
    std::size_t faces_drawn = 0, fragments = 0;
    double predicted_seconds = 0.0;
    /// Within a frame budget, when its frame was rendered to check the choice (a probe): the
    /// seconds measured, which then decide `fits` instead of the prediction.
    std::optional<double> measured_seconds;
    bool fits = false;
    /// Within a frame budget, a level of the boundary refinement: the round that made it
    /// (0 its start: the chosen level's boundaries with isolated removals, or with its own
    /// relaxation when those do not fit); -1 otherwise.
    int refinement_round = -1;
    /// Its level at the N found: the same masks as its target request's, without its search
    /// (a refinement's request has no target: itself).
    LevelRequest at_n() const {
        LevelRequest r = request;
        if (r.target) {
            r.target.reset();
            r.buckets = buckets;
        }
        return r;
    }
};

/// One frame's cost, for the frame budget's cost model (pipeline/budget.hpp).
struct CostSample {
    double faces_drawn = 0.0, fragments = 0.0, seconds = 0.0;
};

/// How the automatic strategy chose: every candidate, and which won.
struct AutoReport {
    /// "target": the least judged error near the target; "max-error": the most faces removed
    /// with a judged error at most max_error, the target bisected (AutoReport::targets);
    /// "budget": the least judged error among the levels predicted to fit frame_budget.
    std::string mode = "target";
    std::optional<double> max_error;
    std::optional<double> frame_budget;
    /// Within a frame budget: the cost model (seconds a face drawn, a fragment, a frame) fitted
    /// to the probe frames, the undecimated frame's prediction (candidate "none"), and whether
    /// any level fits (when none does, the fastest is chosen).
    std::array<double, 3> cost{0.0, 0.0, 0.0};
    std::vector<CostSample> probes;  ///< what the cost model was fitted to
    std::size_t probe_frames = 0;    ///< frames rendered for them (warm-up included)
    double full_predicted_seconds = 0.0;
    bool none_chosen = false;  ///< the undecimated scene fits: no decimation
    bool fits = true;
    /// Within a frame budget, beyond the bisection: targets this far above the least
    /// decimation found to fit are searched too (their levels fit and may err less).
    static constexpr std::array<double, 3> budget_targets_above{0.04, 0.08, 0.12};
    /// Within a frame budget, after the strategies' levels: the boundary refinement. From the
    /// chosen level's boundaries with isolated linear removals at refine_linear (they take
    /// faces from smooth visible regions at a bounded error, which buys room in the budget;
    /// with the chosen level's own relaxation when that start does not fit), each round
    /// makes the one move that lowers the judged error most while the frame still fits: one
    /// of refine_positions - 1 values evenly spaced over the range added as a boundary, or one
    /// boundary taken out; up to refine_rounds rounds, while a round gains refine_gain.
    static constexpr double refine_linear = 0.05;
    static constexpr int refine_positions = 32;
    static constexpr int refine_rounds = 8;
    static constexpr double refine_gain = 0.01;
    /// The refinement evaluates levels of at most this many faces in all (levels x the
    /// scene's faces): every move on the blunt fin, a round's first 28 levels at a million
    /// tetrahedra, its start and two more at ten million (each costs a bucket rule, a count
    /// and a judgement of the whole scene).
    static constexpr double refine_face_work = 6e7;
    /// Within a frame budget, the choice checked: the chosen level's frame probed; when it is
    /// over the budget the probe joins the cost model, every level is predicted again (and
    /// scaled, prediction_scale) and the least judged error that fits is chosen, up to this many
    /// probes.
    static constexpr int budget_checks = 3;
    /// After a check over the budget, unmeasured levels fit by their prediction times this: the
    /// most the refitted model under-predicts a frame measured (1 before any check fails).
    double prediction_scale = 1.0;
    std::size_t refinement_rounds = 0;  ///< rounds that lowered the error
    bool refinement_capped = false;     ///< stopped at refine_face_work
    std::vector<double> targets;  ///< the targets searched, in order
    std::vector<AutoCandidate> candidates;
    std::size_t chosen = 0;     ///< index into candidates
    double window = 0.02;       ///< candidates this close to their target compete
    int judge_size = 96, judge_views = 8;
    /// What the judge's views kept rasterised for all the candidates took
    /// (Renderer::keep_views; at most Session::judge_kept_view_bytes).
    std::size_t kept_view_bytes = 0;
    double seconds = 0.0;        ///< the whole choice: search_seconds + judge_seconds
    double search_seconds = 0.0; ///< the candidates' target searches
    double judge_seconds = 0.0;  ///< rendering and comparing the candidates (and the reference)
};

/// One decimation level over a scene: a mask per grid, and how it was reached.
struct Level {
    std::vector<Mask> masks;         ///< one per grid, in the scene's order
    std::vector<double> boundaries;  ///< empty for the local baseline
    std::optional<int> n;            ///< the strategy's N, where it has one
    std::optional<TargetResult> target;
    std::optional<AutoReport> automatic;  ///< the automatic strategy's candidates and choice
    double search_seconds = 0.0;     ///< the target search (auto: every candidate's, and judging them)
    double seconds = 0.0;            ///< the rule itself (its second run with time_warm_run)
    double seconds_first_run = 0.0;  ///< its first run, which may also start the thread pool

    double decimation() const { return polyvol::decimation(masks); }
    std::size_t faces() const;
    std::size_t faces_kept() const;
    std::size_t vertices() const;
    std::size_t vertices_kept() const;
    /// Fraction of vertices removed over all grids, 0..1.
    double vertex_decimation() const;
};

/// A scene and field prepared for decimation: each grid's field values and the histogram
/// over all grids, built once; the vertex-neighbour lists built the first time a level needs
/// them (the bucket rule uses a whole block's implicit 26-neighbourhood; plane fits need the
/// lists everywhere). The scene must outlive it.
class PreparedDecimation {
public:
    PreparedDecimation(Scene& scene, std::string field);

    const Scene& scene() const { return scene_; }
    const std::string& field() const { return field_; }
    const Histogram& histogram() const { return histogram_; }
    std::span<const double> values(std::size_t grid) const { return grids_[grid].values; }

    /// The level a request gives (check() it first). `tf_points`: the transfer function's
    /// control-point values, for the tf strategy. `time_warm_run` runs the rule a second time
    /// to time it warm (as the commands report), at twice the cost.
    Level level(const LevelRequest& request, std::span<const double> tf_points = {}, bool time_warm_run = false);
    /// The target searches of `request` (its target and regions kept) for each counted
    /// strategy named in `strategies`, plain or relaxed as each entry of `linears` says
    /// (nullopt, or a tolerance; at most 8), run together: the plane fits thresholded once per
    /// tolerance, the strategies on both cores, and for each boundary set the bucket rule once
    /// and one face pass counting every variant. Element [k][i] is what level() finds for the
    /// request with strategy strategies[k] and linear linears[i].
    std::vector<std::vector<TargetResult>> find_targets(const LevelRequest& request,
                                                        std::span<const std::string> strategies,
                                                        std::span<const std::optional<double>> linears);
    /// How many grid neighbour lists this object has built (each at most once).
    std::size_t neighbour_builds() const { return neighbour_builds_; }
    /// How many target searches level() took from an earlier find_targets instead of
    /// searching again (the same strategy, relaxation, target and regions: the same result).
    std::size_t searches_reused() const { return searches_reused_; }

private:
    /// A target search done, kept for level() to reuse.
    struct Searched {
        std::string strategy;
        std::optional<double> linear;
        bool isolated = false;
        double target = 0.0;
        std::vector<ImportanceRegion> keep;
        TargetResult result;
    };
    const TargetResult* searched(const LevelRequest& request) const;
    struct PerGrid {
        Grid* grid;
        std::vector<double> values;
    };
    void need_neighbour_lists();
    std::vector<DecimateOptions> options_for(std::span<const ImportanceRegion> keep) const;
    std::vector<Mask> rule(std::span<const double> boundaries, std::span<const DecimateOptions> options) const;
    /// The local fit's masks; isolated ones are kept for the next call with the same
    /// tolerance and regions (they cost a sort, and a search asks for them per boundary set).
    std::vector<Mask> local(double tolerance, bool isolated, std::span<const DecimateOptions> options);
    std::vector<Mask> linear_relaxed(std::span<const double> boundaries, double tolerance, bool isolated,
                                     std::span<const DecimateOptions> options);
    /// Every grid's plane fits, made once (they depend on the field only).
    const std::vector<NeighbourhoodFits>& fits();

    Scene& scene_;
    std::string field_;
    std::vector<PerGrid> grids_;
    Histogram histogram_;
    bool all_lists_ = false;
    std::size_t neighbour_builds_ = 0;
    std::vector<NeighbourhoodFits> fits_;
    struct IsolatedRemovals {
        double tolerance = 0.0;
        std::vector<std::vector<ImportanceRegion>> keep;  // per grid
        std::vector<Mask> masks;
    };
    std::optional<IsolatedRemovals> isolated_;  // the last isolated local masks
    std::vector<Searched> searched_;  // the last few, oldest first
    std::size_t searches_reused_ = 0;
};

/// The kept faces of every grid as one polygon set over all grids' points, with the field,
/// as polydata (.vtk legacy or .vtp XML, by the extension).
void write_kept_faces(const std::string& path, const PreparedDecimation& prepared, const Level& level);

// ------------------------------------------------------------------------------- rendering

/// Where the camera is: an orbit around the scene's centre, or an explicit eye.
struct CameraRequest {
    double azimuth = 30.0, elevation = 20.0;  ///< degrees, y up
    double zoom = 1.0;                        ///< 1 fits the bounding sphere
    bool perspective = false;
    double fov = 30.0;                        ///< perspective vertical field of view, degrees
    double near = 0.0;                        ///< near plane (0: the renderer's default)
    std::optional<glm::dvec3> eye, centre, up;  ///< eye replaces the orbit; centre and up need it
};

/// The camera of `request` over `bounds`, `extra_azimuth` degrees further round the orbit.
/// Throws polyvol::Error when centre or up is given without eye.
Camera make_camera(const Bounds& bounds, const CameraRequest& request, int width, int height,
                   double extra_azimuth = 0.0);

struct RenderRequest {
    const TransferFunction* tf = nullptr;  ///< colour; or
    std::optional<XrayRamp> xray;          ///< x-ray through this ramp
    CameraRequest camera;
    int width = 500, height = 500;
    RenderOptions options;
    int frames = 1;          ///< frames of a turntable
    double orbit = 360.0;    ///< degrees of azimuth the frames cover
    bool keep_xray = true;   ///< keep the x-ray frames (they share one normalisation)
};

struct RenderResult {
    std::vector<FrameStats> frames;
    std::vector<XrayImage> xray;     ///< with keep_xray
    double xray_normalisation = 1.0; ///< the largest value of the kept x-ray frames
    double median_frame_seconds() const;
    std::vector<double> frame_seconds() const;
    std::size_t fragments_all_frames() const;
};

/// Each colour frame as it is rendered (frame number from 0), so a front end can write it.
using ColourFrameSink = std::function<void(int frame, const Image& image)>;

/// The memory guard before rendering `frames_kept` images of width x height; `what` says
/// what in the message.
void check_render_memory(const Scene& scene, int width, int height, int frames_kept, const std::string& what);

// ----------------------------------------------------------------------------------- metric

struct MetricRequest {
    std::optional<double> free_stream;  ///< splits the two ramps (default: the Q file's)
    double gamma = 1.4;                 ///< for the Q file's free stream
    int views = max_error_views;
    int size = 500;
    RenderOptions render;               ///< overlap rule etc.
};

/// The metric's ramps: for CFD data one falling over the values below free stream and one
/// rising over those above (paper, section 4); without a free stream one over the range.
struct MetricRamps {
    std::vector<XrayRamp> ramps;
    std::vector<std::string> names;   ///< "below", "above" or "range"
    std::optional<double> free_stream;
    std::string free_stream_source;   ///< "--free-stream", "Q file (Mach M)" or ""
};

/// The free stream is `given` when set, else the PLOT3D Q file's for `field` (from the first
/// grid with a Mach attribute), else none; a side with no values is left out. Throws
/// polyvol::Error when a given free stream is not finite or the field is constant.
MetricRamps metric_ramps(const Scene& scene, const std::string& field, const Histogram& range,
                         std::optional<double> given, double gamma);
/// views 1..16 and size 8..8192, naming --views and --size.
void check_metric_size(int views, int size);

/// The colour-image error with the user's transfer function, beside the paper's x-ray metric:
/// the decimated and the full scene rendered in colour from the metric's views (the same
/// orthographic cameras), compared by RMS over the rgb channels of every pixel (background
/// included: it is the same in both); the global error is sqrt(mean of the views' MSE).
struct ColourErrorRequest {
    const TransferFunction* tf = nullptr;
    int views = max_error_views;
    int size = 500;
    RenderOptions render;
};

struct ColourError {
    double error = 0.0;
    double max_view_error = 0.0;
    std::vector<double> view_errors;  ///< RMS per view, in the hemisphere's order
    double reference_seconds = 0.0;   ///< the full scene's images (0 when kept from before)
    double render_seconds = 0.0;      ///< the decimated images
};

/// Each pair's full, decimated and difference images (PNG, each pair on its reference's
/// scale) into `dir` (created): view01_below_full.png, ... `decimated` as XrayError::views.
/// Returns how many files it wrote.
std::size_t write_error_images(const std::string& dir, const XrayErrorMetric& metric,
                               std::span<const XrayImage> decimated, double difference_gain);

// ------------------------------------------------------------------------------------ sweep

/// One level of a sweep: the request, and its parameter for reports ("N=8", "tol=0.01").
struct SweepLevel {
    LevelRequest request;
    std::string parameter;
};

struct SweepRequest {
    /// Entries: a strategy; "S+linear" for S relaxed at linear_tolerance ("S+isolated": with
    /// isolated removals, LevelRequest::isolated); "S:P" fixes S's N
    /// (or local's tolerance) to P.
    /// "auto" takes the targets (or "auto:T", or 0.2 .. 0.9 without targets); "auto-error" is
    /// auto with each of max_errors as its maximum error (or "auto-error:E").
    std::vector<std::string> strategies{"uniform-range", "uniform-histogram", "curvature",        "features", "tf",
                                        "local",         "features+linear",   "curvature+linear", "auto"};
    std::vector<int> buckets{2, 3, 4, 6, 8, 12, 16, 24};  ///< the counted strategies' N values
    std::vector<double> tolerances{0.002, 0.005, 0.01, 0.02, 0.04};  ///< the local baseline's
    double linear_tolerance = 0.005;
    std::vector<double> targets;       ///< instead of buckets: wanted decimations
    std::vector<double> max_errors{0.02, 0.03, 0.05, 0.08};  ///< the auto-error entry's
    std::vector<int> tf_use;           ///< thinning of the tf strategy's boundaries
};

/// The levels of a sweep, checked. Throws polyvol::Error naming --strategies etc.
std::vector<SweepLevel> plan_sweep(const SweepRequest& request);

/// One row of a sweep (strategy "none" is the undecimated scene).
struct SweepRow {
    std::string strategy;
    std::string parameter;
    std::size_t boundaries = 0;
    double decimation = 0.0;
    std::size_t faces = 0, faces_kept = 0;
    double decimation_seconds = 0.0;
    double frame_seconds = 0.0;
    double speedup = 1.0;
    double error = 0.0, max_view_error = 0.0, mean_ssim = 1.0, min_psnr = 0.0;
    double colour_error = 0.0;  ///< with the timed transfer function, over the metric's views
    double xray_seconds = 0.0;  ///< rendering the decimated x-ray images
};

/// How a sweep times its colour frames.
struct SweepTiming {
    const TransferFunction* tf = nullptr;
    CameraRequest camera;     ///< an orbit view at zoom 1
    int width = 500, height = 500;
    int frames = 5;           ///< timed after a warm-up; the median is kept
    bool skip_empty = true;
};

// ---------------------------------------------------------------------------------- session

struct SessionSetup {
    SessionSetup() = default;
    explicit SessionSetup(std::string field_name) : field(std::move(field_name)) {}

    std::string field = "density";
    CellData cell_data = CellData::average_to_vertices;
    std::vector<std::string> walls;  ///< wall specs (wall_flags)
};

class FrameCostModel;  // polyvol/pipeline/budget.hpp

/// A loaded scene with one field: decimate it to any number of levels, show one, render it,
/// measure it. The decimation and the renderer are built on first use.
class Session {
public:
    Session(Scene scene, SessionSetup setup);
    /// A session over a scene shared with other sessions (the web viewer's tabs: each has its
    /// own field, levels and renderer). Building a level's neighbour lists writes to the
    /// scene's grids: callers that decimate from several threads serialise decimate().
    Session(std::shared_ptr<Scene> scene, SessionSetup setup);
    ~Session();
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;
    /// The most the automatic strategy's judge keeps of its views for all its candidates
    /// (Renderer::keep_views); they are let go once it has judged.
    static constexpr std::size_t judge_kept_view_bytes = std::size_t{512} << 20;

    const Scene& scene() const { return *scene_; }
    const std::string& field() const { return setup_.field; }

    PreparedDecimation& decimation();
    /// decimation().level(request, tf_points, time_warm_run); for the automatic strategy the
    /// level of resolve_auto()'s choice, with its report in Level::automatic.
    Level decimate(const LevelRequest& request, std::span<const double> tf_points = {}, bool time_warm_run = false);
    /// The automatic strategy: each paper strategy with a bucket count (uniform-range,
    /// uniform-histogram, curvature, features), plain and with the linear relaxation at
    /// 0.002, 0.005, 0.01 and 0.02, searched to the request's target; those within
    /// AutoReport::window of it judged by the paper's metric at 96 x 96 pixels over its first
    /// 8 views (which ranks levels as the full metric does: see BENCHMARKS.md); the lowest
    /// error wins.
    /// With max_error instead of a target: the target is bisected over 0..0.99, every
    /// candidate of a step judged (giving up past max_error); the next step goes up while a
    /// level judged so far removes about the target or more (within AutoReport::window) within
    /// max_error, down otherwise, until the interval is within the window; of every candidate
    /// judged whole within max_error the one that removes the most faces wins. The bisection
    /// assumes that what can be removed within an error does not come in separate ranges;
    /// where it does, a level that removes more can be missed.
    /// Returns the winner's request (a plain strategy request); leaves every face shown.
    /// Throws polyvol::Error unless the request is auto with a target or a maximum error, or
    /// when no candidate errs at most max_error.
    LevelRequest resolve_auto(const LevelRequest& request, AutoReport* report = nullptr);
    /// The automatic strategy within a frame budget (request.frame_budget, seconds) for the
    /// colour frame `frame` (its camera, size, transfer function and options): the cost model
    /// of `render --budget` (seconds = a faces drawn + b fragments + c) fitted to four probes
    /// (the undecimated scene and a coarse level, at full and half size; the median of three
    /// frames each), each
    /// candidate's faces drawn and fragments counted exactly from the frame's face footprint
    /// (Renderer::count_frame: what costs time is what the transfer function makes visible,
    /// not the faces kept), the target bisected for the least decimation at which some
    /// candidate is predicted to fit (and AutoReport::budget_targets_above it searched too),
    /// and the candidates that fit judged: the least error wins. The
    /// undecimated scene wins when it fits (a request with no strategy); when nothing fits,
    /// the fastest candidate (AutoReport::fits false). Throws polyvol::Error without a
    /// transfer function or frame_budget, or for a view whose faces the near plane or guard
    /// band clips (Renderer::face_footprint).
    LevelRequest resolve_auto_within(const LevelRequest& request, const RenderRequest& frame,
                                     AutoReport* report = nullptr);

    /// The renderer over the scene (setup timed in its setup_seconds()).
    Renderer& renderer();
    /// Draw this level's faces from now on (a copy of its masks: the level may go).
    void show(const Level& level);
    /// Draw every face again.
    void show_all();

    /// Renders a request's frames (colour frames go to `on_frame` one by one).
    RenderResult render(const RenderRequest& request, const ColourFrameSink& on_frame = {},
                        const Progress& progress = {});

    /// The paper's error of `level` against the full scene. The reference images are rendered
    /// once per MetricRequest and kept; `images`, when given, receives the level's.
    XrayError error(const Level& level, const MetricRequest& request, std::vector<XrayImage>* images = nullptr);
    /// The colour error of `level` with request.tf (see ColourError). The reference images are
    /// rendered once per request (the same transfer function object, views, size and options)
    /// and kept. Throws polyvol::Error without a transfer function.
    ColourError colour_error(const Level& level, const ColourErrorRequest& request);
    /// The metric of the last error() call (its ramps, reference images, normalisation).
    const XrayErrorMetric& metric() const;
    const MetricRamps& metric_ramps() const;

    /// Every level of `levels` decimated, its colour frames timed and its error measured,
    /// after the undecimated scene's row. `tf_points` for the tf strategy.
    std::vector<SweepRow> sweep(std::span<const SweepLevel> levels, const SweepTiming& timing,
                                const MetricRequest& metric, std::span<const double> tf_points,
                                const Progress& progress = {});

private:
    void prepare_metric(const MetricRequest& request);
    /// The automatic strategy's candidates searched to `target`: each counted strategy, plain
    /// and relaxed (one find_targets).
    std::vector<AutoCandidate> auto_candidates(const LevelRequest& request, double target);
    /// The judge (its views kept in the renderer) for the request's ramps.
    void prepare_judge(const LevelRequest& request, AutoReport& report);
    /// Judges one candidate (show()s its level), giving up once its error is at least `give_up_at`.
    void judge(AutoCandidate& candidate, double give_up_at);
    /// judge() of the level shown now.
    void judge_shown(AutoCandidate& candidate, double give_up_at);
    /// AutoReport::budget_checks: the chosen level's frame probed, the choice made again while over.
    void check_within(const RenderRequest& frame, AutoReport& r, FrameCostModel& model, double budget);
    /// AutoReport::refine_linear and on, from r.chosen; `predict` counts the level shown.
    void refine_within(const LevelRequest& request, AutoReport& r, const std::function<void(AutoCandidate&)>& predict);
    /// One step of a search over targets: the candidates searched for `t` that were not met
    /// before are passed to `evaluate` and added to r.candidates; t to r.targets.
    void search_step(const LevelRequest& request, AutoReport& r, double t,
                     const std::function<void(AutoCandidate&)>& evaluate);
    /// The target bisected over 0..0.99 from 0.5 until the interval is within r.window, a
    /// search_step each; the next target goes up when `up(t)` says so (it may read
    /// r.candidates), else down. Returns the interval's upper end.
    double bisect_targets(const LevelRequest& request, AutoReport& r, const std::function<void(AutoCandidate&)>& evaluate,
                          const std::function<bool(double)>& up);

    std::shared_ptr<Scene> scene_;  // on the heap: the decimation and renderer point into it
    SessionSetup setup_;
    std::unique_ptr<PreparedDecimation> decimation_;
    std::unique_ptr<Renderer> renderer_;
    std::unique_ptr<XrayErrorMetric> metric_;
    std::unique_ptr<MetricRamps> ramps_;
    std::unique_ptr<XrayErrorMetric> judge_;  // the automatic strategy's small metric
    std::vector<Image> colour_reference_;     // colour_error()'s full-scene images
    ColourErrorRequest colour_request_;
    MetricRequest judge_request_;
    MetricRequest metric_request_;  // what metric_ was built for
};

}  // namespace polyvol::pipeline
