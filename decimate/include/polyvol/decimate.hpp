// SPDX-License-Identifier: MIT
#pragma once
/// polyvol::decimate — rapid decimation for direct volume rendering (Gibbs, Van Gelder,
/// Verma, Wilhelms 1997). Depends on mesh/ only.
/// - Histogram, make_histogram, smooth_histogram, field_values: 256 bins, Gaussian sigma 2.82.
/// - Bucket boundaries: uniform_range_boundaries, uniform_histogram_boundaries,
///   curvature_boundaries, feature_boundaries, transfer_function_boundaries,
///   user_boundaries, thin_boundaries, strategy_boundaries; bucket_of (number of
///   boundaries <= v).
/// - Mask, decimate (topology, grid or scene), ImportanceRegion, parse_region.
/// - find_target: the strategy parameter closest to a wanted decimation.
/// - decimate_local: the paper's local-linearity baseline; fit_neighbourhoods, the plane fits
///   it shares with the linear relaxation.
#include "polyvol/decimate/buckets.hpp"
#include "polyvol/decimate/histogram.hpp"
#include "polyvol/decimate/local.hpp"
#include "polyvol/decimate/mask.hpp"
#include "polyvol/decimate/target.hpp"
