// SPDX-License-Identifier: MIT
#include "polyvol/convert/polydata.hpp"

#include <cctype>
#include <filesystem>
#include <limits>

#include "byte_buffer.hpp"
#include "vtk_xml_codec.hpp"

namespace polyvol {

namespace {

using detail::ByteBuffer;

void check_inputs(const std::string& path, std::span<const glm::dvec3> points, const RaggedArray& polygons,
                  std::span<const PointScalars> scalars) {
    if (points.size() > std::size_t(std::numeric_limits<std::int32_t>::max()))
        throw Error("too many points for a VTK polydata file", path);
    for (std::size_t r = 0; r < polygons.size(); ++r)
        for (Index v : polygons[r])
            if (v >= points.size())
                throw Error("polygon " + std::to_string(r) + " uses point " + std::to_string(v) + " of only " +
                                std::to_string(points.size()),
                            path);
    for (const PointScalars& s : scalars) {
        if (s.values.size() != points.size())
            throw Error("point scalars '" + s.name + "' have " + std::to_string(s.values.size()) + " values for " +
                            std::to_string(points.size()) + " points",
                        path);
        if (s.name.empty() || s.name.find_first_of(" \t\n") != std::string::npos)
            throw Error("point scalars need a name without spaces, not '" + s.name + "'", path);
    }
}

// Legacy VTK binary is big-endian whatever the machine.
void write_legacy(const std::string& path, std::span<const glm::dvec3> points, const RaggedArray& polygons,
                  std::span<const PointScalars> scalars) {
    ByteBuffer b;
    b.text("# vtk DataFile Version 3.0\npolyvol polydata\nBINARY\nDATASET POLYDATA\n");
    b.text("POINTS " + std::to_string(points.size()) + " double\n");
    for (const auto& p : points) b.value(p.x, Endian::big), b.value(p.y, Endian::big), b.value(p.z, Endian::big);
    b.text("\n");
    const std::size_t size = polygons.size() + polygons.values().size();
    if (size > std::size_t(std::numeric_limits<std::int32_t>::max()))
        throw Error("too many polygon indices for a legacy VTK file", path);
    b.text("POLYGONS " + std::to_string(polygons.size()) + " " + std::to_string(size) + "\n");
    for (std::size_t r = 0; r < polygons.size(); ++r) {
        const auto row = polygons[r];
        b.value(static_cast<std::int32_t>(row.size()), Endian::big);
        for (Index v : row) b.value(static_cast<std::int32_t>(v), Endian::big);
    }
    b.text("\n");
    if (!scalars.empty()) {
        b.text("POINT_DATA " + std::to_string(points.size()) + "\n");
        for (const PointScalars& s : scalars) {
            b.text("SCALARS " + s.name + " double 1\nLOOKUP_TABLE default\n");
            for (double v : s.values) b.value(v, Endian::big);
            b.text("\n");
        }
    }
    b.write_to(path);
}

void write_xml(const std::string& path, std::span<const glm::dvec3> points, const RaggedArray& polygons,
               std::span<const PointScalars> scalars, const WriteOptions& options) {
    detail::VtkXmlDataWriter w(options);
    std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\"" + w.file_attributes() +
                      ">\n  <PolyData>\n";
    xml += "    <Piece NumberOfPoints=\"" + std::to_string(points.size()) +
           "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"" +
           std::to_string(polygons.size()) + "\">\n";
    if (!scalars.empty()) {
        xml += "      <PointData Scalars=\"" + detail::VtkXmlDataWriter::escape(scalars[0].name) + "\">\n";
        for (const PointScalars& s : scalars) w.data_array<double>(xml, "        ", s.name, 1, s.values);
        xml += "      </PointData>\n";
    }
    xml += "      <Points>\n";
    w.data_array<double>(xml, "        ", "Points", 3,
                         points.empty() ? std::span<const double>() : std::span<const double>(&points[0].x, points.size() * 3));
    xml += "      </Points>\n      <Polys>\n";
    std::vector<std::int64_t> connectivity(polygons.values().begin(), polygons.values().end());
    std::vector<std::int64_t> offsets(polygons.size());
    std::int64_t end = 0;
    for (std::size_t r = 0; r < polygons.size(); ++r) offsets[r] = end += std::int64_t(polygons.row_size(r));
    w.data_array<std::int64_t>(xml, "        ", "connectivity", 1, connectivity);
    w.data_array<std::int64_t>(xml, "        ", "offsets", 1, offsets);
    xml += "      </Polys>\n    </Piece>\n  </PolyData>\n";
    ByteBuffer b;
    w.finish(b, xml);
    b.write_to(path);
}

}  // namespace

void write_polydata(const std::string& path, std::span<const glm::dvec3> points, const RaggedArray& polygons,
                    std::span<const PointScalars> point_scalars, const WriteOptions& options) {
    check_inputs(path, points, polygons, point_scalars);
    std::filesystem::path p(path);
    if (p.extension() == ".part") p = p.stem();  // a block a .vtm renames once all are written
    std::string ext = p.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext == ".vtk") return write_legacy(path, points, polygons, point_scalars);
    if (ext == ".vtp") return write_xml(path, points, polygons, point_scalars, options);
    throw Error("polydata is written as .vtk (legacy) or .vtp (XML); unknown extension", path);
}

}  // namespace polyvol
