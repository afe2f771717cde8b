// SPDX-License-Identifier: MIT
// write_polydata: the bytes of the legacy and XML files, checked against the formats' syntax.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <filesystem>
#include <string>

#include "polyvol/convert/file_io.hpp"
#include "polyvol/convert/polydata.hpp"

namespace {

std::string temp_path(const std::string& name) {
    return (std::filesystem::temp_directory_path() / ("polyvol_polydata_" + name)).string();
}

std::string as_text(const std::vector<std::uint8_t>& b) { return std::string(b.begin(), b.end()); }

// One triangle and one quad over five points.
struct Fixture {
    std::vector<glm::dvec3> points{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 1.25}};
    polyvol::RaggedArray polygons;
    std::vector<double> density{0.5, 1.5, 2.5, 3.5, -1e-300};
    Fixture() {
        const polyvol::Index tri[] = {0, 1, 4};
        const polyvol::Index quad[] = {0, 3, 2, 1};
        polygons.push_back(tri);
        polygons.push_back(quad);
    }
};

TEST(Polydata, LegacyBinaryBytes) {
    Fixture f;
    const std::string path = temp_path("a.vtk");
    const polyvol::PointScalars s[] = {{"density", f.density}};
    polyvol::write_polydata(path, f.points, f.polygons, s);
    const auto bytes = polyvol::read_file_bytes(path);
    const std::string text = as_text(bytes);
    const std::string head = "# vtk DataFile Version 3.0\npolyvol polydata\nBINARY\nDATASET POLYDATA\nPOINTS 5 double\n";
    ASSERT_EQ(text.substr(0, head.size()), head);
    polyvol::ByteCursor c(bytes, path, polyvol::Endian::big);
    c.seek(head.size());
    std::vector<double> xyz(15);
    c.read_array<double>(15, xyz.data());
    for (int i = 0; i < 5; ++i) {
        EXPECT_EQ(xyz[3 * i], f.points[i].x);
        EXPECT_EQ(xyz[3 * i + 1], f.points[i].y);
        EXPECT_EQ(xyz[3 * i + 2], f.points[i].z);
    }
    const std::string polys = "\nPOLYGONS 2 9\n";
    ASSERT_EQ(text.substr(c.offset(), polys.size()), polys);
    c.skip(polys.size());
    std::int32_t idx[9];
    c.read_array<std::int32_t>(9, idx);
    const std::int32_t expect[9] = {3, 0, 1, 4, 4, 0, 3, 2, 1};
    for (int i = 0; i < 9; ++i) EXPECT_EQ(idx[i], expect[i]);
    const std::string pd = "\nPOINT_DATA 5\nSCALARS density double 1\nLOOKUP_TABLE default\n";
    ASSERT_EQ(text.substr(c.offset(), pd.size()), pd);
    c.skip(pd.size());
    for (double v : f.density) EXPECT_EQ(c.read<double>(), v);
    EXPECT_EQ(c.read<char>(), '\n');
    EXPECT_EQ(c.remaining(), 0u);
}

TEST(Polydata, XmlAppendedRaw) {
    Fixture f;
    const std::string path = temp_path("a.vtp");
    const polyvol::PointScalars s[] = {{"density", f.density}};
    polyvol::write_polydata(path, f.points, f.polygons, s);
    const auto bytes = polyvol::read_file_bytes(path);
    const std::string text = as_text(bytes);
    EXPECT_NE(text.find("<VTKFile type=\"PolyData\""), std::string::npos);
    EXPECT_NE(text.find("header_type=\"UInt64\""), std::string::npos);
    EXPECT_NE(text.find("NumberOfPoints=\"5\""), std::string::npos);
    EXPECT_NE(text.find("NumberOfPolys=\"2\""), std::string::npos);
    // Arrays in document order: density (offset 0), points, connectivity, offsets.
    const std::size_t us = text.find("<AppendedData encoding=\"raw\">\n   _");
    ASSERT_NE(us, std::string::npos);
    polyvol::ByteCursor c(bytes, path, polyvol::Endian::little);
    c.seek(text.find('_', us) + 1);
    ASSERT_EQ(c.read<std::uint64_t>(), 5u * 8);
    for (double v : f.density) EXPECT_EQ(c.read<double>(), v);
    ASSERT_EQ(c.read<std::uint64_t>(), 15u * 8);
    for (const auto& p : f.points) {
        EXPECT_EQ(c.read<double>(), p.x);
        EXPECT_EQ(c.read<double>(), p.y);
        EXPECT_EQ(c.read<double>(), p.z);
    }
    ASSERT_EQ(c.read<std::uint64_t>(), 7u * 8);
    const std::int64_t conn[7] = {0, 1, 4, 0, 3, 2, 1};
    for (auto v : conn) EXPECT_EQ(c.read<std::int64_t>(), v);
    ASSERT_EQ(c.read<std::uint64_t>(), 2u * 8);
    EXPECT_EQ(c.read<std::int64_t>(), 3);
    EXPECT_EQ(c.read<std::int64_t>(), 7);
    const std::string density_at = "Name=\"density\" NumberOfComponents=\"1\" format=\"appended\" offset=\"0\"";
    EXPECT_NE(text.find(density_at), std::string::npos);
    EXPECT_NE(text.find("Name=\"connectivity\" NumberOfComponents=\"1\" format=\"appended\" offset=\"176\""),
              std::string::npos);
}

TEST(Polydata, ErrorsLeaveNoFile) {
    Fixture f;
    const std::string path = temp_path("bad.vtk");
    std::filesystem::remove(path);
    polyvol::RaggedArray bad;
    const polyvol::Index tri[] = {0, 1, 9};
    bad.push_back(tri);
    try {
        polyvol::write_polydata(path, f.points, bad);
        FAIL() << "no error";
    } catch (const polyvol::Error& e) {
        EXPECT_EQ(e.file(), path);
        EXPECT_NE(e.message().find("point 9"), std::string::npos);
    }
    EXPECT_FALSE(std::filesystem::exists(path));
    EXPECT_THROW(polyvol::write_polydata(temp_path("a.ply"), f.points, f.polygons), polyvol::Error);
}

}  // namespace
