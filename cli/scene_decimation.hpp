// SPDX-License-Identifier: MIT
#pragma once
/// One scene prepared for decimation, shared by `decimate`, `render --decimate`, `error` and
/// `bench`: the neighbour lists built once, each grid's field as scalars, the histogram over
/// all grids, and the rule (or the local baseline) run over every grid for a set of options.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "bucket_choice.hpp"
#include "polyvol/decimate.hpp"

namespace polyvol::cli {

struct SceneDecimationResult {
    std::vector<Mask> masks;        ///< one per grid, in the scene's order
    std::vector<double> boundaries; ///< empty for the local baseline
    std::optional<int> n;           ///< the strategy's N, where it has one
    std::optional<TargetResult> target;
    double search_seconds = 0.0;    ///< the --target search
    double seconds = 0.0;           ///< the rule itself, second run (warm)
    double seconds_first_run = 0.0; ///< first run, which also starts the thread pool

    double decimation() const { return polyvol::decimation(masks); }
    std::size_t faces() const;
    std::size_t faces_kept() const;
};

class SceneDecimation {
public:
    /// Builds what the rule needs on `scene` (kept by reference, must outlive this): the CSR
    /// where the implicit 26-neighbourhood does not apply, and everywhere when `local`
    /// (plane fits always use the CSR: the local strategy and --linear need it).
    /// `regions` are applied per grid.
    SceneDecimation(Scene& scene, const std::string& field, bool local,
                    std::vector<ImportanceRegion> regions = {});

    const Histogram& histogram() const { return histogram_; }
    const std::vector<double>& values(std::size_t grid) const { return grids_[grid].values; }
    const Scene& scene() const { return scene_; }

    /// The bucket rule over every grid with one set of boundaries.
    std::vector<Mask> rule(std::span<const double> boundaries) const;
    /// The local baseline over every grid (tolerance relative to the scene's range).
    std::vector<Mask> local(double tolerance) const;
    /// The bucket rule relaxed by plane fits (decimate_linear_relaxed) over every grid; needs
    /// the CSR (construct with local).
    std::vector<Mask> linear_relaxed(std::span<const double> boundaries, double tolerance) const;

    /// Boundaries from the options (strategy, count or target, thinning; `tf_points` for
    /// the tf strategy), then the rule timed twice; or, for strategy "local", the baseline
    /// at the choice's tolerance; with --linear, the relaxed rule.
    SceneDecimationResult run(const BucketChoice& choice, std::span<const double> tf_points) const;

private:
    struct PerGrid {
        const Grid* grid;
        std::vector<double> values;
        DecimateOptions options;
    };
    LocalOptions local_options(const PerGrid& p, double tolerance) const;

    Scene& scene_;
    std::vector<PerGrid> grids_;
    Histogram histogram_;
};

}  // namespace polyvol::cli
