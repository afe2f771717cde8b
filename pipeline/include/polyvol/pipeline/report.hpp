// SPDX-License-Identifier: MIT
#pragma once
/// The JSON reports of the pipeline's results: what `polyvol COMMAND --json` prints, and what
/// the viewer and the Python module hand on as statistics. Timings are under keys that end
/// in "seconds" (or "seconds_all"); everything else is determined by the inputs.
#include <string>

#include <nlohmann/json.hpp>

#include "polyvol/pipeline.hpp"
#include "polyvol/pipeline/budget.hpp"

namespace polyvol::pipeline {

/// "average", "sum" or "priority".
std::string overlap_rule_name(OverlapRule rule);

/// polyvol info --json: {"grids": [...], "surfaces": [...]}: per grid its kind, counts, cells
/// by type, fields with ranges (vector fields: of the magnitude), bounds, cell volumes and
/// bytes (with the vertex-neighbour lists, which this builds); per surface its counts, area
/// and bounds; for either, "read_counts" when reading set something aside or changed it
/// (mesh/read_counts.hpp).
nlohmann::json info_report(Scene& scene);

/// The colour error (the "colour_error" object of error's and bench's reports): global and
/// per-view RMS, the transfer function's file, timings.
nlohmann::json colour_error_json(const ColourError& error, const std::string& tf_file);

/// The automatic strategy's choice: the winner, the judge, every candidate (the "auto" object
/// of a level's report).
nlohmann::json auto_json(const AutoReport& report);

/// A level: its strategy, the fraction of faces removed, boundaries, timings and per grid
/// faces and faces kept (the "decimation" object of render's report).
nlohmann::json level_summary(const Scene& scene, const LevelRequest& request, const Level& level);

/// polyvol render --json: the request, each grid's field association, the first frame's
/// statistics, the timings of all frames, the decimation (null without one).
nlohmann::json render_report(Session& session, const RenderRequest& request, const RenderResult& result,
                             const LevelRequest* level_request, const Level* level, double load_seconds);

/// polyvol decimate --json: the level in full (vertices and faces per grid, the range, the
/// target search).
nlohmann::json decimate_report(Session& session, const LevelRequest& request, const Level& level);

/// polyvol error --json: the level, the ramps, each pair's error, PSNR and SSIM, timings.
nlohmann::json error_report(Session& session, const LevelRequest& request, const Level& level,
                            const MetricRequest& metric, const XrayError& error, double seconds);

/// polyvol bench --json: the sweep's rows and how it was measured.
nlohmann::json sweep_report(Session& session, const SweepTiming& timing, const MetricRequest& metric,
                            std::span<const SweepRow> rows);

/// render --budget's choice: the ladder (decimation and faces kept a level), the probe
/// frames, the chosen level and resolution, predicted and measured times, the cost model.
nlohmann::json budget_report(const BudgetRender& render, std::span<const Level> ladder, double budget_seconds);

/// PSNR as JSON: null when infinite.
nlohmann::json psnr_json(double psnr);

}  // namespace polyvol::pipeline
