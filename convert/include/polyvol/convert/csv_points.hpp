// SPDX-License-Identifier: MIT
#pragma once
/// Scattered points with values, for Delaunay tetrahedralization: CSV files, TetGen .node
/// files, or the vertices of any grid.
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "polyvol/convert/polydata.hpp"
#include "polyvol/mesh/grid.hpp"

namespace polyvol {

struct PointSet {
    std::vector<glm::dvec3> positions;        ///< n_points x 3
    std::vector<std::string> names;           ///< one per value array
    std::vector<std::vector<double>> values;  ///< values[k][i]: value names[k] at point i

    /// Views of the value arrays, valid while the set lives.
    std::vector<PointScalars> scalars() const;
};

/// A CSV point set: a header line "x,y,z,name1,name2,..." (x, y, z first, any case; names
/// distinct), then one line per point with as many numbers. Spaces around fields and blank
/// lines are ignored, as are lines starting with '#'; CRLF line ends are accepted. Numbers
/// are read with std::from_chars ("nan" and "inf" included). Throws polyvol::Error with the
/// file and line number on a bad header, a bad number or a wrong field count.
PointSet read_csv_points(const std::string& path);

/// The points of a TetGen .node file ("<n> 3 <attributes> <markers>" then "i x y z a... [m]";
/// '#' comments), with attribute names from polyvol's "# polyvol attributes:" comment, else
/// "attribute_0", ... Markers are left out. Throws polyvol::Error with the file and line.
PointSet read_node_points(const std::string& path);

/// Keeps the first of every group of points at exactly the same place (with its values),
/// in input order; returns how many were removed. CFD grids repeat points where they
/// collapse (a block's singular line), which a Delaunay tetrahedralization refuses.
std::size_t merge_repeated_points(PointSet& set);

/// A grid's vertices with its double vertex fields; a vector field v becomes v_x, v_y, v_z.
/// int32 fields are left out.
PointSet grid_points(const Grid& grid);

}  // namespace polyvol
