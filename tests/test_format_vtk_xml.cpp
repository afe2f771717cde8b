// SPDX-License-Identifier: MIT
// VTK XML (.vtu, .vts, .vtm): hand-written ascii files, binary variants built byte by byte
// (inline base64, appended raw, zlib blocks, UInt32/UInt64 headers, big-endian), errors
// with their position, and round trips in every encoding.
#include <gtest/gtest.h>

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "polyvol/convert/notes.hpp"
#include "polyvol/convert/vtk_xml.hpp"
#include "test_format_util.hpp"

namespace {

using namespace polyvol;
using test::Bytes;
using test::expect_error_at;
using test::write_file;

const char* ascii_vtu = R"(<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">
  <UnstructuredGrid>
    <FieldData>
      <DataArray type="Float64" Name="TIME" NumberOfTuples="1" format="ascii">0.125</DataArray>
    </FieldData>
    <Piece NumberOfPoints="23" NumberOfCells="4">
      <PointData Scalars="density">
        <DataArray type="Float32" Name="density" format="ascii">
          0 0.5 1 1.5 2 2.5 3 3.5 4 4.5 5 5.5 6 6.5 7 7.5 8 8.5 9 9.5 10 10.5 11
        </DataArray>
      </PointData>
      <CellData>
        <DataArray type="Int32" Name="material" format="ascii">3 1 4 1</DataArray>
        <DataArray type="Float64" Name="flow" NumberOfComponents="3" format="ascii">
          1 2 3  4 5 6  7 8 9  -1 -2 -3.5
        </DataArray>
      </CellData>
      <Points>
        <DataArray type="Float64" NumberOfComponents="3" format="ascii">
          0 0 0  1 0 0  0 1 0  0 0 1
          2 0 0  3 0 0  3 1 0  2 1 0  2 0 1  3 0 1  3 1 1  2 1 1
          4 0 0  4 1 0  5 0 0  4 0 1  4 1 1  5 0 1
          6 0 0  7 0 0  7 1 0  6 1 0  6.5 0.5 1
        </DataArray>
      </Points>
      <Cells>
        <DataArray type="Int32" Name="connectivity" format="ascii">
          0 1 2 3  4 5 6 7 8 9 10 11  12 13 14 15 16 17  18 19 20 21 22
        </DataArray>
        <DataArray type="Int32" Name="offsets" format="ascii">4 12 18 23</DataArray>
        <DataArray type="UInt8" Name="types" format="ascii">10 12 13 14</DataArray>
      </Cells>
    </Piece>
  </UnstructuredGrid>
</VTKFile>
)";

TEST(VtkXml, AsciiEveryCellType) {
    const std::string path = write_file("four.vtu", ascii_vtu);
    const Grid g = read_vtk_xml(path);
    ASSERT_EQ(g.n_vertices(), 23u);
    ASSERT_EQ(g.topology.n_cells(), 4u);
    const CellType expect[] = {CellType::tetrahedron, CellType::hexahedron, CellType::wedge, CellType::pyramid};
    for (Index c = 0; c < 4; ++c) EXPECT_EQ(g.topology.cell_type(CellHandle(c)), expect[c]);
    test::expect_positive_volumes(g);
    EXPECT_DOUBLE_EQ(test::cell_volume(g, 2), 0.5);
    EXPECT_EQ(g.cell_properties.get<std::int32_t>("material"), (std::vector<std::int32_t>{3, 1, 4, 1}));
    EXPECT_EQ(g.cell_properties.get<glm::dvec3>("flow")[3], glm::dvec3(-1, -2, -3.5));
    EXPECT_EQ(g.vertex_properties.get<double>("density")[22], 11.0);
    EXPECT_EQ(g.attributes.at("TIME"), 0.125);
}

// One tetrahedron: its arrays as raw little-endian bytes.
struct TetArrays {
    std::vector<std::uint8_t> points, conn, offsets, types, s;
    TetArrays(Endian e = Endian::little, bool conn64 = false) {
        Bytes p{{}, e}, c{{}, e}, o{{}, e}, t{{}, e}, v{{}, e};
        p.put_all<double>({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0.75});
        if (conn64) c.put_all<std::int64_t>({0, 1, 2, 3}), o.put<std::int64_t>(4);
        else c.put_all<std::int32_t>({0, 1, 2, 3}), o.put<std::int32_t>(4);
        t.put<std::uint8_t>(10);
        v.put_all<float>({0.5f, 1.5f, 2.5f, 3.5f});
        points = p.b, conn = c.b, offsets = o.b, types = t.b, s = v.b;
    }
};

std::vector<std::uint8_t> with_header(const std::vector<std::uint8_t>& data, int header_bytes, Endian e = Endian::little) {
    Bytes b{{}, e};
    if (header_bytes == 8) b.put<std::uint64_t>(data.size());
    else b.put<std::uint32_t>(static_cast<std::uint32_t>(data.size()));
    b.b.insert(b.b.end(), data.begin(), data.end());
    return b.b;
}

// zlib blocks as VTK writes them: [nblocks, blocksize, lastsize, csize...] then the blocks.
std::vector<std::uint8_t> compressed(const std::vector<std::uint8_t>& data, int header_bytes, std::size_t block = 16) {
    std::vector<std::vector<std::uint8_t>> blocks;
    for (std::size_t at = 0; at < data.size(); at += block) {
        const std::size_t n = std::min(block, data.size() - at);
        uLongf len = compressBound(static_cast<uLong>(n));
        std::vector<std::uint8_t> out(len);
        compress(out.data(), &len, data.data() + at, static_cast<uLong>(n));
        out.resize(len);
        blocks.push_back(out);
    }
    Bytes h;
    auto word = [&](std::uint64_t v) {
        if (header_bytes == 8) h.put<std::uint64_t>(v);
        else h.put<std::uint32_t>(static_cast<std::uint32_t>(v));
    };
    word(blocks.size());
    word(block);
    word(data.size() % block == 0 ? block : data.size() % block);
    for (const auto& b : blocks) word(b.size());
    for (const auto& b : blocks) h.b.insert(h.b.end(), b.begin(), b.end());
    return h.b;
}

std::string piece_xml(const std::string& format, const std::vector<std::string>& data, bool conn64 = false) {
    const char* it = conn64 ? "Int64" : "Int32";
    auto da = [&](const std::string& type, const std::string& name, int nc, const std::string& d) {
        std::string s = "<DataArray type=\"" + type + "\"" + (name.empty() ? "" : " Name=\"" + name + "\"") +
                        " NumberOfComponents=\"" + std::to_string(nc) + "\" format=\"" + format + "\"";
        if (format == "appended") return s + " offset=\"" + d + "\"/>\n";
        return s + ">" + d + "</DataArray>\n";
    };
    return "<Piece NumberOfPoints=\"4\" NumberOfCells=\"1\">\n<PointData>\n" + da("Float32", "s", 1, data[4]) +
           "</PointData>\n<Points>\n" + da("Float64", "", 3, data[0]) + "</Points>\n<Cells>\n" +
           da(it, "connectivity", 1, data[1]) + da(it, "offsets", 1, data[2]) + da("UInt8", "types", 1, data[3]) +
           "</Cells>\n</Piece>\n";
}

void expect_tet(const Grid& g) {
    ASSERT_EQ(g.topology.n_cells(), 1u);
    EXPECT_EQ(g.positions[3], glm::dvec3(0, 0, 0.75));
    EXPECT_EQ(g.vertex_properties.get<double>("s"), (std::vector<double>{0.5, 1.5, 2.5, 3.5}));
    test::expect_positive_volumes(g);
}

TEST(VtkXml, InlineBase64UInt32AndUInt64) {
    for (int hb : {4, 8}) {
        TetArrays a;
        std::vector<std::string> d;
        for (const auto* v : {&a.points, &a.conn, &a.offsets, &a.types, &a.s}) d.push_back(test::base64(with_header(*v, hb)));
        const std::string xml = std::string("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
                                            "byte_order=\"LittleEndian\" header_type=\"") +
                                (hb == 8 ? "UInt64" : "UInt32") + "\">\n<UnstructuredGrid>\n" + piece_xml("binary", d) +
                                "</UnstructuredGrid>\n</VTKFile>\n";
        expect_tet(read_vtk_xml(write_file("inline" + std::to_string(hb) + ".vtu", xml)));
    }
}

TEST(VtkXml, InlineCompressedHeaderAndDataEncodedApart) {
    TetArrays a;
    std::vector<std::string> d;
    for (const auto* v : {&a.points, &a.conn, &a.offsets, &a.types, &a.s}) {
        const auto c = compressed(*v, 4);
        const std::size_t nb = c[0];
        const std::size_t header = (3 + nb) * 4;
        d.push_back(test::base64({c.begin(), c.begin() + long(header)}) + test::base64({c.begin() + long(header), c.end()}));
    }
    const std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
                            "byte_order=\"LittleEndian\" compressor=\"vtkZLibDataCompressor\">\n<UnstructuredGrid>\n" +
                            piece_xml("binary", d) + "</UnstructuredGrid>\n</VTKFile>\n";
    expect_tet(read_vtk_xml(write_file("inline_z.vtu", xml)));
}

// Appended raw data: two pieces, Int64 connectivity, UInt64 headers, optionally big-endian
// and zlib-compressed.
std::vector<std::uint8_t> appended_two_pieces(Endian e, bool zlib) {
    Bytes blob;
    std::vector<std::string> offsets[2];
    for (int piece = 0; piece < 2; ++piece) {
        TetArrays a(e, true);
        if (piece == 1) {  // second tetrahedron shifted by 2 in x, points big-endian if asked
            Bytes p{{}, e};
            p.put_all<double>({2, 0, 0, 3, 0, 0, 2, 1, 0, 2, 0, 0.75});
            a.points = p.b;
        }
        for (const auto* v : {&a.points, &a.conn, &a.offsets, &a.types, &a.s}) {
            offsets[piece].push_back(std::to_string(blob.b.size()));
            const auto payload = zlib ? compressed(*v, 8) : with_header(*v, 8, e);
            if (zlib && e == Endian::big) {  // compressed headers in the file's byte order too
                std::vector<std::uint8_t> h = payload;
                const std::size_t nwords = 3 + h[0];
                for (std::size_t w = 0; w < nwords; ++w) std::reverse(h.begin() + long(8 * w), h.begin() + long(8 * w + 8));
                blob.b.insert(blob.b.end(), h.begin(), h.end());
            } else {
                blob.b.insert(blob.b.end(), payload.begin(), payload.end());
            }
        }
    }
    Bytes f;
    f.text(std::string("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"") +
           (e == Endian::big ? "BigEndian" : "LittleEndian") + "\" header_type=\"UInt64\"" +
           (zlib ? " compressor=\"vtkZLibDataCompressor\"" : "") + ">\n<UnstructuredGrid>\n" +
           piece_xml("appended", offsets[0], true) + piece_xml("appended", offsets[1], true) +
           "</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n   _");
    f.b.insert(f.b.end(), blob.b.begin(), blob.b.end());
    f.text("\n</AppendedData>\n</VTKFile>\n");
    return f.b;
}

TEST(VtkXml, AppendedRawTwoPiecesEveryVariant) {
    for (Endian e : {Endian::little, Endian::big})
        for (bool zlib : {false, true}) {
            const std::string path = write_file("appended.vtu", appended_two_pieces(e, zlib));
            const Grid g = read_vtk_xml(path);
            ASSERT_EQ(g.n_vertices(), 8u);
            ASSERT_EQ(g.topology.n_cells(), 2u);
            const auto c1 = g.topology.cell_vertices(CellHandle(1));
            EXPECT_EQ(std::vector<Index>(c1.begin(), c1.end()), (std::vector<Index>{4, 5, 6, 7}));
            EXPECT_EQ(g.positions[5], glm::dvec3(3, 0, 0));
            EXPECT_EQ(g.vertex_properties.get<double>("s")[7], 3.5);
            test::expect_positive_volumes(g);
        }
}

const char* ascii_vts = R"(<?xml version="1.0"?>
<VTKFile type="StructuredGrid" version="0.1">
  <StructuredGrid WholeExtent="0 2 0 1 0 1">
    <Piece Extent="0 1 0 1 0 1">
      <PointData><DataArray type="Int32" Name="p" format="ascii">0 1 10 11 100 101 110 111</DataArray></PointData>
      <CellData><DataArray type="Float64" Name="c" format="ascii">-1</DataArray></CellData>
      <Points><DataArray type="Float32" NumberOfComponents="3" format="ascii">
        0 0 0 1 0 0 0 1 0 1 1 0 0 0 1 1 0 1 0 1 1 1 1 1
      </DataArray></Points>
    </Piece>
    <Piece Extent="1 2 0 1 0 1">
      <PointData><DataArray type="Int32" Name="p" format="ascii">1 2 11 12 101 102 111 112</DataArray></PointData>
      <CellData><DataArray type="Float64" Name="c" format="ascii">-2</DataArray></CellData>
      <Points><DataArray type="Float32" NumberOfComponents="3" format="ascii">
        1 0 0 2 0 0 1 1 0 2 1 0 1 0 1 2 0 1 1 1 1 2 1 1
      </DataArray></Points>
    </Piece>
  </StructuredGrid>
</VTKFile>
)";

TEST(VtkXml, StructuredTwoPieces) {
    const Grid g = read_vtk_xml(write_file("two.vts", ascii_vts));
    EXPECT_EQ(g.kind, GridKind::curvilinear);
    EXPECT_EQ(g.dims, (std::array<Index, 3>{3, 2, 2}));
    EXPECT_EQ(g.vertex_properties.get<std::int32_t>("p"),
              (std::vector<std::int32_t>{0, 1, 2, 10, 11, 12, 100, 101, 102, 110, 111, 112}));
    EXPECT_EQ(g.cell_properties.get<double>("c"), (std::vector<double>{-1, -2}));
    EXPECT_EQ(g.positions[5], glm::dvec3(2, 1, 0));
    test::expect_positive_volumes(g);
}

TEST(VtkXml, MultiBlockScene) {
    write_file("four.vtu", ascii_vtu);
    write_file("two.vts", ascii_vts);
    const std::string path = write_file("scene.vtm", R"(<?xml version="1.0"?>
<VTKFile type="vtkMultiBlockDataSet" version="1.0">
  <vtkMultiBlockDataSet>
    <Block index="0" name="outer">
      <DataSet index="0" name="cells" file="four.vtu"/>
    </Block>
    <DataSet index="1" file="two.vts"/>
    <DataSet index="2" name="empty"/>
  </vtkMultiBlockDataSet>
</VTKFile>
)");
    const auto grids = read_vtm(path);
    ASSERT_EQ(grids.size(), 2u);
    EXPECT_EQ(grids[0].name, "cells");
    EXPECT_EQ(grids[0].topology.n_cells(), 4u);
    EXPECT_EQ(grids[1].name, "two");
    EXPECT_EQ(grids[1].kind, GridKind::curvilinear);
}

TEST(VtkXml, Errors) {
    {  // bad base64 on the DataArray's line (6)
        std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\">\n<UnstructuredGrid>\n"
                          "<Piece NumberOfPoints=\"4\" NumberOfCells=\"0\">\n<Points>\n"
                          "<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"binary\">AAA*AAAA</DataArray>\n"
                          "</Points></Piece></UnstructuredGrid></VTKFile>\n";
        const std::string p = write_file("e1.vtu", xml);
        expect_error_at([&] { read_vtk_xml(p); }, p, Error::Where::line, 6, "bad base64");
    }
    {  // corrupt zlib data in appended raw: byte offset of the bad block
        auto bytes = appended_two_pieces(Endian::little, true);
        const std::string text(bytes.begin(), bytes.end());
        const std::size_t start = text.find('_', text.find("<AppendedData")) + 1;
        // The first array (points, 96 bytes) has 6 blocks of 16: 9 header words, then data.
        const std::size_t data = start + 9 * 8;
        bytes[data + 2] ^= 0xff;
        bytes[data + 3] ^= 0xff;
        const std::string p = write_file("e2.vtu", bytes);
        expect_error_at([&] { read_vtk_xml(p); }, p, Error::Where::byte, data, "corrupt zlib");
    }
    {  // truncated appended data
        auto bytes = appended_two_pieces(Endian::little, false);
        const std::string text(bytes.begin(), bytes.end());
        const std::size_t start = text.find('_', text.find("<AppendedData")) + 1;
        bytes.resize(start + 50);
        const std::string p = write_file("e3.vtu", bytes);
        expect_error_at([&] { read_vtk_xml(p); }, p, Error::Where::byte, start + 8, "data ends early");
    }
    {  // unknown cell type and an index out of range, on the arrays' lines
        std::string xml = ascii_vtu;
        xml.replace(xml.find("10 12 13 14"), 11, "10 12 13 11");  // a voxel
        const std::string p = write_file("e4.vtu", xml);
        expect_error_at([&] { read_vtk_xml(p); }, p, Error::Where::line, 32, "VTK cell type 11");
        xml = ascii_vtu;
        xml.replace(xml.find("18 19 20 21 22"), 14, "18 19 20 21 23");
        const std::string p2 = write_file("e5.vtu", xml);
        expect_error_at([&] { read_vtk_xml(p2); }, p2, Error::Where::line, 28, "point 23 of only 23");
    }
    {  // NaN coordinate; XML syntax error
        std::string xml = ascii_vtu;
        xml.replace(xml.find("6.5 0.5 1"), 9, "6.5 nan 1");
        const std::string p = write_file("e6.vtu", xml);
        expect_error_at([&] { read_vtk_xml(p); }, p, Error::Where::line, 20, "non-finite");
        xml = ascii_vtu;
        xml.replace(xml.find("</Cells>"), 8, "</Cellz>");
        const std::string p2 = write_file("e7.vtu", xml);
        expect_error_at([&] { read_vtk_xml(p2); }, p2, Error::Where::line, 33, "XML error");
        xml = ascii_vtu;  // wrong count: a value short; the last value is on line 10
        xml.replace(xml.find("10.5 11"), 7, "10.5   ");
        const std::string p3 = write_file("e8.vtu", xml);
        expect_error_at([&] { read_vtk_xml(p3); }, p3, Error::Where::line, 10, "file ends early");
    }
}

TEST(VtkXml, RoundTripEveryEncodingExact) {
    const Grid g = test::every_cell_type_grid();
    struct Case { Encoding e; bool appended; int header; };
    for (const Case c : {Case{Encoding::ascii, false, 4}, Case{Encoding::binary, false, 4}, Case{Encoding::binary, true, 8},
                         Case{Encoding::compressed, false, 8}, Case{Encoding::compressed, true, 4},
                         Case{Encoding::binary, true, 4}}) {
        WriteOptions o;
        o.encoding = c.e;
        o.vtk_appended = c.appended;
        o.vtk_header_bytes = c.header;
        const std::string path = test::temp_path("rt.vtu");
        write_vtu(g, path, o);
        SCOPED_TRACE(int(c.e) * 100 + c.appended * 10 + c.header);
        const Grid back = read_vtk_xml(path);
        test::expect_same_grid(g, back);
        EXPECT_EQ(back.topology.n_faces(), g.topology.n_faces());
    }
}

TEST(VtkXml, RoundTripStructuredPolyhedronAndScene) {
    std::vector<glm::dvec3> p;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 3; ++i) p.push_back({i * 0.5, j * 0.25 + i * 0.01, k * 2.0});
    Grid block = make_curvilinear_grid("block", {3, 2, 2}, p);
    block.cell_properties.add<double>("c", {1.5, 2.5});
    block.vertex_properties.add<std::int32_t>("n", {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11});
    block.attributes["mach"] = 0.75;
    for (Encoding e : {Encoding::ascii, Encoding::compressed}) {
        WriteOptions o;
        o.encoding = e;
        write_vts(block, test::temp_path("rt.vts"), o);
        const Grid back = read_vtk_xml(test::temp_path("rt.vts"));
        EXPECT_EQ(back.dims, block.dims);
        EXPECT_EQ(back.attributes.at("mach"), 0.75);
        test::expect_same_grid(block, back);
    }
    EXPECT_THROW(write_vts(test::every_cell_type_grid(), test::temp_path("no.vts")), Error);

    CellArrays cells;
    cells.add_polyhedron({{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}});
    cells.add(CellType::tetrahedron, {4, 5, 7, 8});
    const std::vector<glm::dvec3> pts{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1},
                                      {1, 0, 1}, {1, 1, 1}, {0, 1, 1}, {0, 0, 2}};
    const Grid poly("poly", pts, cells);
    write_vtu(poly, test::temp_path("poly.vtu"));
    const Grid pb = read_vtk_xml(test::temp_path("poly.vtu"));
    test::expect_same_grid(poly, pb);
    EXPECT_EQ(pb.topology.cells().polyhedron_faces.values(), poly.topology.cells().polyhedron_faces.values());

    const Grid grids[] = {test::every_cell_type_grid(), block};
    write_vtm(grids, test::temp_path("scene_rt.vtm"));
    const auto back = read_vtm(test::temp_path("scene_rt.vtm"));
    ASSERT_EQ(back.size(), 2u);
    EXPECT_EQ(back[0].name, "mixed");
    EXPECT_EQ(back[1].name, "block");
    EXPECT_EQ(back[1].kind, GridKind::curvilinear);
    test::expect_same_grid(grids[0], back[0]);
    test::expect_same_grid(grids[1], back[1]);
}

// Compressed output at every level is plain zlib (RFC 1950), whatever compresses it:
// zlib's own uncompress() inflates each block of the points back to their exact bytes, and
// the file reads back exactly. 5,000 points: 120,000 bytes, four 32 KiB blocks.
TEST(VtkXml, CompressedBlocksAreStandardZlibAtEveryLevel) {
    std::vector<glm::dvec3> p;
    for (int i = 0; i < 5000; ++i) p.push_back({i * 0.25, std::sin(i * 0.01), i % 7});
    CellArrays cells;
    cells.add(CellType::tetrahedron, {0, 1, 2, 3});
    Grid g("many", p, cells);
    std::vector<double> f(5000);
    for (int i = 0; i < 5000; ++i) f[i] = i * 1e-3;
    g.vertex_properties.add<double>("f", f);
    std::vector<std::uintmax_t> sizes;
    for (int level : {0, 1, 6, 12}) {
        SCOPED_TRACE(level);
        WriteOptions o;
        o.encoding = Encoding::compressed;
        o.compression_level = level;
        const std::string path = test::temp_path("levels.vtu");
        write_vtu(g, path, o);
        const Grid back = read_vtk_xml(path);
        test::expect_same_grid(g, back);
        EXPECT_EQ(back.positions, g.positions);

        std::ifstream in(path, std::ios::binary);
        const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        const std::size_t points = text.find("Name=\"Points\"");
        ASSERT_NE(points, std::string::npos);
        const std::size_t off_at = text.find("offset=\"", points) + 8;
        const std::size_t offset = std::stoul(text.substr(off_at, text.find('"', off_at) - off_at));
        const std::size_t data = text.find('_', text.find("<AppendedData")) + 1 + offset;
        auto word = [&](std::size_t i) {
            std::uint64_t v;
            std::memcpy(&v, text.data() + data + 8 * i, 8);
            return static_cast<std::size_t>(v);
        };
        ASSERT_EQ(word(0), 4u);
        EXPECT_EQ(word(1), 32768u);
        EXPECT_EQ(word(2), 120000u - 3 * 32768u);
        std::size_t at = data + 8 * (3 + 4);
        std::vector<std::uint8_t> raw;
        for (std::size_t b = 0; b < 4; ++b) {
            std::vector<std::uint8_t> out(b < 3 ? 32768 : word(2));
            uLongf n = static_cast<uLongf>(out.size());
            ASSERT_EQ(uncompress(out.data(), &n, reinterpret_cast<const Bytef*>(text.data() + at), static_cast<uLong>(word(3 + b))), Z_OK);
            EXPECT_EQ(n, out.size());
            raw.insert(raw.end(), out.begin(), out.end());
            at += word(3 + b);
        }
        ASSERT_EQ(raw.size(), 120000u);
        EXPECT_EQ(std::memcmp(raw.data(), &g.positions[0].x, raw.size()), 0);
        sizes.push_back(std::filesystem::file_size(path));
    }
    EXPECT_GT(sizes[0], 2 * sizes[3]);  // level 0 stores, 12 compresses
    WriteOptions bad;
    bad.encoding = Encoding::compressed;
    bad.compression_level = 13;
    EXPECT_THROW(write_vtu(g, test::temp_path("bad_level.vtu"), bad), Error);
}

// Inline data is read from the file's own bytes where they are exactly its text; a
// character reference, a CDATA section, a comment or CRLF line ends make them differ, and
// the text is then read as the parser gives it. Either way the same values come out.
TEST(VtkXml, InlineTextThatIsNotTheFilesBytes) {
    std::string xml = ascii_vtu;
    xml.replace(xml.find("3 1 4 1"), 7, "3 &#49; 4 <![CDATA[1]]>");
    xml.replace(xml.find("0 0 0  1 0 0  0 1 0  0 0 1"), 26, "0 0 0  1 0 0 <!-- x --> 0 1 0  0 0 1");
    const Grid g = read_vtk_xml(write_file("refs.vtu", xml));
    EXPECT_EQ(g.cell_properties.get<std::int32_t>("material"), (std::vector<std::int32_t>{3, 1, 4, 1}));
    EXPECT_EQ(g.positions[3], glm::dvec3(0, 0, 1));
    EXPECT_EQ(g.positions[22], glm::dvec3(6.5, 0.5, 1));

    TetArrays a;
    std::vector<std::string> d;
    for (const auto* v : {&a.points, &a.conn, &a.offsets, &a.types, &a.s}) {
        std::string b = test::base64(with_header(*v, 4));
        if (b.size() > 8) b.insert(8, "\r\n   <!-- split -->\r\n");
        d.push_back("\r\n" + b + "\r\n");
    }
    const std::string inl = "<?xml version=\"1.0\"?>\r\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
                            "byte_order=\"LittleEndian\" header_type=\"UInt32\">\r\n<UnstructuredGrid>\r\n" +
                            piece_xml("binary", d) + "</UnstructuredGrid>\r\n</VTKFile>\r\n";
    expect_tet(read_vtk_xml(write_file("crlf.vtu", inl)));
}

// A .vtm whose second block cannot be written (it lacks the field asked for) leaves no
// block file, no .vtm, and no directory it made; a directory that was there stays, with
// what it held.
TEST(VtkXml, FailedVtmWriteLeavesNoBlocks) {
    Grid first = test::every_cell_type_grid();
    first.vertex_properties.add<double>("only_first", std::vector<double>(first.positions.size(), 0.5));
    const Grid grids[] = {first, test::every_cell_type_grid()};
    WriteOptions o;
    o.fields = {"only_first"};
    const std::string path = test::temp_path("vtm_fail.vtm");
    const std::filesystem::path dir = test::temp_path("vtm_fail");
    std::filesystem::remove_all(dir);
    std::filesystem::remove(path);
    EXPECT_THROW(write_vtm(grids, path, o), Error);
    EXPECT_FALSE(std::filesystem::exists(dir));
    EXPECT_FALSE(std::filesystem::exists(path));

    std::filesystem::create_directories(dir);
    { std::ofstream(dir / "keep.txt") << "mine"; }
    EXPECT_THROW(write_vtm(grids, path, o), Error);
    std::vector<std::string> left;
    for (const auto& e : std::filesystem::directory_iterator(dir)) left.push_back(e.path().filename().string());
    EXPECT_EQ(left, (std::vector<std::string>{"keep.txt"}));
    EXPECT_FALSE(std::filesystem::exists(path));

    write_vtm(grids, path);  // every field: both blocks written, no ".part" left
    left.clear();
    for (const auto& e : std::filesystem::directory_iterator(dir)) left.push_back(e.path().filename().string());
    std::sort(left.begin(), left.end());
    EXPECT_EQ(left, (std::vector<std::string>{"0_mixed.vtu", "1_mixed.vtu", "keep.txt"}));
    std::filesystem::remove_all(dir);
}

TEST(VtkXml, PolyDataPolygonsAndStripsAsTriangles) {
    // A quad fans from its first corner; a 5-point strip gives 3 triangles, every other one
    // turned so that all face one way; the vertex, the line and the arrays are named as not
    // kept. Two pieces: the second's indices are its own. Version 2.2: n + 1 offsets.
    const std::string path = write_file("walls.vtp", R"(<?xml version="1.0"?>
<VTKFile type="PolyData" version="2.2">
  <PolyData>
    <Piece NumberOfPoints="5" NumberOfVerts="1" NumberOfLines="1" NumberOfStrips="1" NumberOfPolys="1">
      <PointData><DataArray type="Float64" Name="temperature" format="ascii">1 2 3 4 5</DataArray></PointData>
      <Points><DataArray type="Float32" NumberOfComponents="3" format="ascii">0 0 0 1 0 0 1 1 0 0 1 0 2 0 0</DataArray></Points>
      <Verts><DataArray type="Int64" Name="connectivity" format="ascii">4</DataArray>
             <DataArray type="Int64" Name="offsets" format="ascii">0 1</DataArray></Verts>
      <Lines><DataArray type="Int64" Name="connectivity" format="ascii">0 4</DataArray>
             <DataArray type="Int64" Name="offsets" format="ascii">0 2</DataArray></Lines>
      <Strips><DataArray type="Int32" Name="connectivity" format="ascii">0 1 3 2 4</DataArray>
              <DataArray type="Int32" Name="offsets" format="ascii">0 5</DataArray></Strips>
      <Polys><DataArray type="Int32" Name="connectivity" format="ascii">0 1 2 3</DataArray>
             <DataArray type="Int32" Name="offsets" format="ascii">0 4</DataArray></Polys>
    </Piece>
    <Piece NumberOfPoints="3" NumberOfPolys="1">
      <Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">0 0 1 1 0 1 0 1 1</DataArray></Points>
      <Polys><DataArray type="Int32" Name="connectivity" format="ascii">2 0 1</DataArray>
             <DataArray type="Int32" Name="offsets" format="ascii">0 3</DataArray></Polys>
    </Piece>
  </PolyData>
</VTKFile>
)");
    std::vector<Note> notes;
    Surface s;
    {
        const ScopedNoteHandler keep([&notes](const Note& n) { notes.push_back(n); });
        s = read_vtp(path);
    }
    EXPECT_EQ(s.name, "walls");
    ASSERT_EQ(s.positions.size(), 8u);
    EXPECT_EQ(s.positions[4], glm::dvec3(2, 0, 0));
    EXPECT_EQ(s.positions[7], glm::dvec3(0, 1, 1));
    using T = std::array<Index, 3>;
    EXPECT_EQ(s.triangles, (std::vector<T>{{0, 1, 2}, {0, 2, 3},               // the polygon
                                           {0, 1, 3}, {3, 1, 2}, {3, 2, 4},    // the strip
                                           {7, 5, 6}}));                       // the second piece
    EXPECT_EQ(s.read_counts, (ReadCounts{{"arrays_not_read", 1}, {"lines_dropped", 1}, {"points_dropped", 1}}));
    ASSERT_EQ(notes.size(), 2u);
    EXPECT_EQ(notes[0].text, "1 vertex and 1 line cells dropped (a surface holds triangles)");
    EXPECT_EQ(notes[1].text, "arrays not read (a surface holds positions only): temperature");
    EXPECT_EQ(notes[1].file, path);

    // An index past the piece's points names the array's line.
    std::ifstream in(path, std::ios::binary);
    std::string bad{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    bad.replace(bad.find(">2 0 1<"), 7, ">2 0 3<");
    const std::string bad_path = write_file("walls_bad.vtp", bad);
    expect_error_at([&] { read_vtp(bad_path); }, bad_path, Error::Where::line, 18,
                    "point index 3 outside the piece's 3 points");
}

TEST(VtkXml, MultiBlockWithSurfacesRoundTrip) {
    // Grids and surfaces into one .vtm: the surfaces as .vtp blocks after the grids, read
    // back by name with the same points and triangles, in every encoding.
    const Grid grid = test::every_cell_type_grid();
    Surface wall;
    wall.name = "wall";
    wall.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0.5}};
    wall.triangles = {{0, 1, 2}, {2, 1, 3}};
    for (Encoding e : {Encoding::ascii, Encoding::binary, Encoding::compressed}) {
        WriteOptions o;
        o.encoding = e;
        const std::string path = test::temp_path("with_wall.vtm");
        write_vtm(std::span<const Grid>(&grid, 1), path, o, std::span<const Surface>(&wall, 1));
        EXPECT_TRUE(std::filesystem::exists(test::temp_path("with_wall/1_wall.vtp")));
        std::vector<Surface> surfaces;
        const auto grids = read_vtm(path, &surfaces);
        ASSERT_EQ(grids.size(), 1u);
        EXPECT_EQ(grids[0].topology.n_cells(), grid.topology.n_cells());
        ASSERT_EQ(surfaces.size(), 1u);
        EXPECT_EQ(surfaces[0].name, "wall");
        EXPECT_EQ(surfaces[0].positions, wall.positions);
        EXPECT_EQ(surfaces[0].triangles, wall.triangles);
        // Without a place for surfaces the block is named as not read.
        std::vector<Note> notes;
        {
            const ScopedNoteHandler keep([&notes](const Note& n) { notes.push_back(n); });
            EXPECT_EQ(read_vtm(path).size(), 1u);
        }
        ASSERT_EQ(notes.size(), 1u);
        EXPECT_EQ(notes[0].text, "surface block with_wall/1_wall.vtp not read (grids only here)");
        std::filesystem::remove_all(test::temp_path("with_wall"));
    }
}

}  // namespace
