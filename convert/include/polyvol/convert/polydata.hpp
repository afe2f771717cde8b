// SPDX-License-Identifier: MIT
#pragma once
/// Polygon files for what other tools should look at (e.g. the faces a decimation kept).
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "polyvol/convert/write_options.hpp"
#include "polyvol/mesh/ragged_array.hpp"

namespace polyvol {

struct PointScalars {
    std::string name;
    std::span<const double> values;  ///< one per point
};

/// Writes polygons over points as VTK polydata: legacy binary for ".vtk", XML for ".vtp"
/// (the encoding of `options`: appended raw by default) or a ".vtp.part" a caller renames.
/// points: n x 3; polygons: rows of point indices.
/// Written to a temporary file and renamed; throws polyvol::Error naming the file.
void write_polydata(const std::string& path, std::span<const glm::dvec3> points,
                    const RaggedArray& polygons, std::span<const PointScalars> point_scalars = {},
                    const WriteOptions& options = {});

}  // namespace polyvol
