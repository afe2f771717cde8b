// SPDX-License-Identifier: MIT
// Arrays of every shape and FieldData through the VTK formats (issue 19): files VTK 9.1 wrote
// itself (tests/data/make_vtk_fidelity.py) read with each array's name, association,
// component count and values; written back as .vtu (every encoding) and .vtk (ASCII,
// binary) and read again unchanged; the formats that cannot hold a shape or FieldData say
// so, naming what they split or drop.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "polyvol/convert/gmsh.hpp"
#include "polyvol/convert/medit.hpp"
#include "polyvol/convert/notes.hpp"
#include "polyvol/convert/scene_io.hpp"
#include "polyvol/convert/vtk_legacy.hpp"
#include "polyvol/convert/vtk_xml.hpp"
#include "test_format_util.hpp"

namespace {

using namespace polyvol;

std::string data(const std::string& name) { return std::string(POLYVOL_TEST_DATA_DIR) + "/" + name; }

std::vector<double> range(double first, double step, int n) {
    std::vector<double> v;
    for (int i = 0; i < n; ++i) v.push_back(first + step * i);
    return v;
}

/// Reads quietly (the notes are checked where they matter).
template <class F>
auto quiet(F&& f) {
    ::testing::internal::CaptureStderr();
    auto r = f();
    ::testing::internal::GetCapturedStderr();
    return r;
}

/// What make_vtk_fidelity.py put in every fixture, exactly.
void expect_fixture_arrays(const MeshData& m, const std::string& what) {
    SCOPED_TRACE(what);
    const PropertySet& v = m.vertex_properties;
    const PropertySet& c = m.cell_properties;
    EXPECT_EQ(v.names(), (std::vector<std::string>{"density", "gids", "label", "strain", "stress", "uv", "velocity"}));
    EXPECT_EQ(c.names(), (std::vector<std::string>{"cell_stress", "pair"}));
    ASSERT_NE(v.find<double>("density"), nullptr);
    EXPECT_EQ(*v.find<double>("density"), range(0.25, 0.5, 5));
    ASSERT_NE(v.find<std::int32_t>("label"), nullptr);
    EXPECT_EQ(*v.find<std::int32_t>("label"), (std::vector<std::int32_t>{3, -1, 4, 1, -5}));
    ASSERT_NE(v.find<std::int32_t>("gids"), nullptr);  // GLOBAL_IDS / GlobalIds, vtkIdType
    EXPECT_EQ(*v.find<std::int32_t>("gids"), (std::vector<std::int32_t>{100, 101, 102, 103, 104}));
    ASSERT_NE(v.find<glm::dvec3>("velocity"), nullptr);
    for (int i = 0; i < 5; ++i) EXPECT_EQ((*v.find<glm::dvec3>("velocity"))[i], glm::dvec3(1.5 * i, 1.5 * i + 0.5, 1.5 * i + 1));
    const auto expect_tuples = [&](const PropertySet& set, const char* name, int nc, std::vector<double> values, bool integer) {
        const TupleArray* t = set.find_tuples(name);
        ASSERT_NE(t, nullptr) << name << " is not one array of " << nc << " components";
        EXPECT_EQ(t->n_components, nc) << name;
        EXPECT_EQ(t->values, values) << name;
        EXPECT_EQ(t->integer, integer) << name;
    };
    expect_tuples(v, "uv", 2, range(-3, 1, 10), false);
    expect_tuples(v, "strain", 6, range(0.5, 1, 30), false);
    expect_tuples(v, "stress", 9, range(0, 2, 45), false);
    expect_tuples(c, "pair", 2, {1, 2, 3, 4}, true);
    expect_tuples(c, "cell_stress", 9, range(-8, 1, 18), false);
    // FieldData: one number an attribute, the others whole-grid arrays, strings kept.
    EXPECT_EQ(m.attributes, (std::map<std::string, double, std::less<>>{{"CYCLE", 7.0}}));
    ASSERT_EQ(m.dataset_arrays.size(), 2u);
    const DatasetArray& info = m.dataset_arrays[0];
    EXPECT_EQ(info.name, "info");
    EXPECT_TRUE(info.is_string);
    EXPECT_EQ(info.strings, (std::vector<std::string>{"made by VTK 9.1", "two tets"}));
    const DatasetArray& times = m.dataset_arrays[1];
    EXPECT_EQ(times.name, "times");
    EXPECT_FALSE(times.is_string);
    EXPECT_EQ(times.n_components, 1);
    EXPECT_EQ(times.values, (std::vector<double>{0.5, 1.5, 2.5}));
}

TEST(VtkFidelity, Vtk91XmlKeepsEveryShapeAndFieldData) {
    ::testing::internal::CaptureStderr();
    const MeshData m = read_vtk_xml_data(data("vtk91_arrays.vtu"));
    const std::string err = ::testing::internal::GetCapturedStderr();
    expect_fixture_arrays(m, "vtu");
    EXPECT_NE(err.find("arrays not read (no field holds strings or bits per point or cell): visible (Bit)"), std::string::npos) << err;
    EXPECT_EQ(m.read_counts.at("arrays_not_read"), 1u);
}

TEST(VtkFidelity, Vtk91LegacyAsciiAndBinaryReadEverySection) {
    // GLOBAL_IDS, FIELD arrays in CELL_DATA and POINT_DATA, METADATA/INFORMATION blocks and
    // string arrays (%20-escaped lines in ASCII, length-prefixed in BINARY).
    // A bit array is read past and named.
    for (const char* file : {"vtk91_arrays_ascii.vtk", "vtk91_arrays_binary.vtk"}) {
        ::testing::internal::CaptureStderr();
        const MeshData m = read_vtk_legacy_data(data(file));
        const std::string err = ::testing::internal::GetCapturedStderr();
        expect_fixture_arrays(m, file);
        EXPECT_NE(err.find("arrays not read (no field holds strings or bits per point or cell): visible (bits)"), std::string::npos) << err;
        EXPECT_EQ(m.read_counts.at("arrays_not_read"), 1u);
    }
}

TEST(VtkFidelity, WrittenBackInEveryVtkEncodingReadsTheSame) {
    const MeshData in = quiet([] { return read_vtk_xml_data(data("vtk91_arrays.vtu")); });
    struct Case {
        const char* file;
        Encoding encoding;
        bool appended;
    };
    for (const Case& k : {Case{"fid_ascii.vtu", Encoding::ascii, true}, Case{"fid_raw.vtu", Encoding::binary, true},
                          Case{"fid_inline.vtu", Encoding::binary, false}, Case{"fid_zlib.vtu", Encoding::compressed, true},
                          Case{"fid_zlib_inline.vtu", Encoding::compressed, false}, Case{"fid_ascii.vtk", Encoding::ascii, true},
                          Case{"fid_binary.vtk", Encoding::binary, true}}) {
        const std::string path = test::temp_path(k.file);
        WriteOptions o;
        o.encoding = k.encoding;
        o.vtk_appended = k.appended;
        const bool legacy = std::string(k.file).ends_with(".vtk");
        if (legacy) write_vtk_legacy(in, path, o);
        else write_vtu(in, path, o);
        const MeshData back = legacy ? read_vtk_legacy_data(path) : read_vtk_xml_data(path);
        expect_fixture_arrays(back, k.file);
    }
}

TEST(VtkFidelity, StructuredGridKeepsTuplesAndFieldData) {
    // A block through .vts: the same arrays on a 5 x 1 x 1 ... block of the fixture's size is
    // not possible (5 points are no block), so a 2x2x2 block gets tuples and field data.
    std::vector<glm::dvec3> p;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i) p.emplace_back(i, j, k);
    MeshData m = make_curvilinear_mesh("block", {2, 2, 2}, p);
    m.vertex_properties.add_tuples("uv", TupleArray{2, range(0, 1, 16), false});
    m.cell_properties.add_tuples("sigma", TupleArray{6, range(1, 1, 6), false});
    m.dataset_arrays.push_back(DatasetArray{"title", 1, false, true, {}, {"a block"}});
    m.dataset_arrays.push_back(DatasetArray{"steps", 2, true, false, {1, 2, 3, 4}, {}});
    for (Encoding e : {Encoding::ascii, Encoding::binary, Encoding::compressed}) {
        const std::string vts = test::temp_path("fid_block.vts"), vtk = test::temp_path("fid_block.vtk");
        WriteOptions o;
        o.encoding = e;
        write_vts(m, vts, o);
        if (e != Encoding::compressed) write_vtk_legacy(m, vtk, o);
        for (const MeshData& back : {read_vtk_xml_data(vts), e != Encoding::compressed ? read_vtk_legacy_data(vtk) : read_vtk_xml_data(vts)}) {
            EXPECT_EQ(back.vertex_properties.all(), m.vertex_properties.all());
            EXPECT_EQ(back.cell_properties.all(), m.cell_properties.all());
            EXPECT_EQ(back.dataset_arrays, m.dataset_arrays);
        }
    }
}

TEST(VtkFidelity, GmshKeepsTensorsAndSaysWhatItSplits) {
    const MeshData in = quiet([] { return read_vtk_xml_data(data("vtk91_arrays.vtu")); });
    const std::string path = test::temp_path("fid.msh");
    ::testing::internal::CaptureStderr();
    write_gmsh(in, path, WriteOptions{});
    const std::string err = ::testing::internal::GetCapturedStderr();
    // A Gmsh view holds 1, 3 or 9 components: 2 and 6 go as components, said in one line;
    // FieldData has no place in a .msh, said in another.
    EXPECT_NE(err.find("written as their components (NAME_0, NAME_1, ...): strain (6), uv (2), pair (2)"), std::string::npos) << err;
    const MeshData back = read_gmsh_data(path);
    const TupleArray* stress = back.vertex_properties.find_tuples("stress");
    ASSERT_NE(stress, nullptr);
    EXPECT_EQ(stress->values, range(0, 2, 45));
    ASSERT_NE(back.vertex_properties.find<double>("strain_5"), nullptr);
    EXPECT_EQ(*back.vertex_properties.find<double>("strain_5"), range(5.5, 6, 5));
    ASSERT_NE(back.cell_properties.find<double>("pair_1"), nullptr);
    EXPECT_EQ(*back.cell_properties.find<double>("pair_1"), (std::vector<double>{2, 4}));
}

TEST(VtkFidelity, MeditBinaryKeepsFieldNamesAndTensorShapes) {
    // .solb names its fields with libMeshb's ReferenceStrings: `--field density` works on the
    // converted file. Symmetric (6) and full (9) tensors are Medit solution types 3 and 4.
    const MeshData in = quiet([] { return read_vtk_xml_data(data("vtk91_arrays.vtu")); });
    const std::string path = test::temp_path("fid.meshb");
    std::vector<Note> notes;
    {
        const ScopedNoteHandler keep([&notes](const Note& n) { notes.push_back(n); });
        write_medit(in, path, WriteOptions{});
    }
    const MeshData back = read_medit_data(path);
    const PropertySet& v = back.vertex_properties;
    // Integer labels: a .solb solution holds reals, so they come back as reals, and a note
    // on the .solb says so (the text .sol keeps them as integers).
    ASSERT_NE(v.find<double>("label"), nullptr);
    EXPECT_EQ(*v.find<double>("label"), (std::vector<double>{3, -1, 4, 1, -5}));
    ASSERT_EQ(notes.size(), 2u);
    EXPECT_EQ(notes[1].file, test::temp_path("fid.solb"));
    EXPECT_EQ(notes[1].text, "integer arrays written as reals (a .solb solution holds reals; the text .sol keeps the type): "
                             "gids, label, pair_0, pair_1");
    ASSERT_NE(v.find<double>("density"), nullptr) << "names: " << ::testing::PrintToString(v.names());
    EXPECT_EQ(*v.find<double>("density"), range(0.25, 0.5, 5));
    ASSERT_NE(v.find<glm::dvec3>("velocity"), nullptr);
    ASSERT_NE(v.find_tuples("strain"), nullptr);
    EXPECT_EQ(v.find_tuples("strain")->values, range(0.5, 1, 30));
    ASSERT_NE(v.find_tuples("stress"), nullptr);
    EXPECT_EQ(v.find_tuples("stress")->values, range(0, 2, 45));
    ASSERT_NE(v.find<double>("uv_1"), nullptr);  // 2 components: no Medit type
    EXPECT_EQ(*v.find<double>("uv_1"), range(-2, 2, 5));
    ASSERT_NE(back.cell_properties.find_tuples("cell_stress"), nullptr);
    EXPECT_EQ(back.cell_properties.find_tuples("cell_stress")->values, range(-8, 1, 18));
}

// ---- every writer: each array arrives, or the writer refuses, or stderr names it

/// A property as (components, values as reals): what "arrives" compares, whatever its type.
std::pair<int, std::vector<double>> flat(const PropertyArray& a) {
    if (auto* d = std::get_if<std::vector<double>>(&a)) return {1, *d};
    if (auto* i = std::get_if<std::vector<std::int32_t>>(&a)) return {1, std::vector<double>(i->begin(), i->end())};
    if (auto* t = std::get_if<TupleArray>(&a)) return {t->n_components, t->values};
    std::vector<double> v;
    for (const glm::dvec3& x : std::get<std::vector<glm::dvec3>>(a)) v.insert(v.end(), {x.x, x.y, x.z});
    return {3, v};
}

bool names_word(const std::string& text, const std::string& name) {
    for (std::size_t at = text.find(name); at != std::string::npos; at = text.find(name, at + 1)) {
        const auto edge = [&](std::size_t i) { return i >= text.size() || !(std::isalnum((unsigned char)text[i]) || text[i] == '_'); };
        if ((at == 0 || edge(at - 1)) && edge(at + name.size())) return true;
    }
    return false;
}

TEST(VtkFidelity, EveryWriterKeepsEachArrayOrSaysSo) {
    const MeshData in = quiet([] { return read_vtk_xml_data(data("vtk91_arrays.vtu")); });
    struct Row {
        const char* file;
        Encoding encoding;
        int gmsh_version;
    };
    const Row rows[] = {{"t.vtu", Encoding::ascii, 41},     {"t_b.vtu", Encoding::binary, 41}, {"t_z.vtu", Encoding::compressed, 41},
                        {"t.vtk", Encoding::ascii, 41},     {"t_b.vtk", Encoding::binary, 41}, {"t.vtm", Encoding::binary, 41},
                        {"t.msh", Encoding::binary, 41},    {"t22.msh", Encoding::ascii, 22},  {"t.mesh", Encoding::ascii, 41},
                        {"t.meshb", Encoding::binary, 41},  {"t.node", Encoding::ascii, 41},   {"t.cgns", Encoding::binary, 41},
                        {"t.xyz", Encoding::binary, 41},    {"t.obj", Encoding::ascii, 41},    {"t.stl", Encoding::binary, 41}};
    for (const Row& row : rows) {
        SCOPED_TRACE(row.file);
        const std::string path = test::temp_path(row.file);
        const FileFormat format = *format_from_extension(path);
        WriteOptions o;
        o.encoding = row.encoding;
        o.gmsh_version = row.gmsh_version;
        ::testing::internal::CaptureStderr();
        std::string refused;
        try {
            if (format == FileFormat::plot3d || format == FileFormat::surface) {
                Scene scene;
                scene.add(to_grid(in, "in"));
                write_scene(scene, path, format, o);
            } else {
                const MeshView view(in);
                write_meshes(std::span<const MeshView>(&view, 1), path, format, o);
            }
        } catch (const Error& e) {
            refused = e.what();
        }
        const std::string said = ::testing::internal::GetCapturedStderr();
        if (!refused.empty()) {  // refusing is an answer: PLOT3D holds curvilinear blocks only
            EXPECT_EQ(format, FileFormat::plot3d) << refused;
            continue;
        }
        const std::vector<std::string> specs{path};
        const std::vector<MeshData> back = quiet([&] { return load_meshes(specs); });
        ASSERT_LE(back.size(), 1u);
        const MeshData* b = back.empty() ? nullptr : &back[0];
        for (const PropertySet* set : {&in.vertex_properties, &in.cell_properties}) {
            const bool cells = set == &in.cell_properties;
            for (const auto& [name, array] : set->all()) {
                const PropertySet* out = b ? (cells ? &b->cell_properties : &b->vertex_properties) : nullptr;
                const auto it = out ? out->all().find(name) : decltype(out->all().end()){};
                const bool arrived = out && it != out->all().end() && flat(it->second) == flat(array);
                EXPECT_TRUE(arrived || names_word(said, name))
                    << (cells ? "cell" : "vertex") << " array '" << name << "' neither arrives nor is named; stderr: " << said;
            }
        }
        for (const DatasetArray& a : in.dataset_arrays) {
            const bool arrived = b && std::find(b->dataset_arrays.begin(), b->dataset_arrays.end(), a) != b->dataset_arrays.end();
            EXPECT_TRUE(arrived || names_word(said, a.name)) << "FieldData '" << a.name << "'; stderr: " << said;
        }
        for (const auto& [name, value] : in.attributes) {
            const bool arrived = b && b->attributes.contains(name) && b->attributes.at(name) == value;
            EXPECT_TRUE(arrived || names_word(said, name)) << "attribute '" << name << "'; stderr: " << said;
        }
    }
}

// ---- vtkGhostType blanking (fixtures written by VTK 9.1's BlankCell and BlankPoint)

TEST(VtkFidelity, HiddenCellsOfABlockAreLeftOutNotFilled) {
    ::testing::internal::CaptureStderr();
    const MeshData m = read_vtk_xml_data(data("ghost_hidden_cell.vts"));
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find("1 cell hidden (vtkGhostType) left out, so the block is read as an unstructured grid"), std::string::npos) << err;
    EXPECT_EQ(m.read_counts.at("hidden_cells_dropped"), 1u);
    EXPECT_EQ(m.kind, GridKind::unstructured);
    ASSERT_EQ(m.cells.size(), 3u);  // of the 2 x 2 x 1 cells, cell 2 is hidden
    EXPECT_EQ(*m.cell_properties.find<double>("c"), (std::vector<double>{0, 10, 30}));
    // The duplicate cell (DUPLICATECELL, 1) stays, and so does the flags array, as labels.
    EXPECT_EQ(*m.cell_properties.find<std::int32_t>("vtkGhostType"), (std::vector<std::int32_t>{0, 0, 1}));
    EXPECT_EQ(m.positions.size(), 18u);
    EXPECT_EQ(*m.vertex_properties.find<double>("p"), range(0, 1, 18));
}

TEST(VtkFidelity, HiddenPointsOfABlockAreBlankedAsIblank) {
    for (const char* file : {"ghost_hidden_point.vts", "ghost_hidden_point.vtk"}) {
        SCOPED_TRACE(file);
        ::testing::internal::CaptureStderr();
        const MeshData m = std::string(file).ends_with(".vts") ? read_vtk_xml_data(data(file)) : read_vtk_legacy_data(data(file));
        const std::string err = ::testing::internal::GetCapturedStderr();
        EXPECT_NE(err.find("1 point hidden (vtkGhostType) blanked (IBLANK 0"), std::string::npos) << err;
        EXPECT_EQ(m.read_counts.at("hidden_points_blanked"), 1u);
        EXPECT_EQ(m.kind, GridKind::curvilinear);
        EXPECT_EQ(m.dims, (std::array<Index, 3>{3, 3, 3}));
        std::vector<std::int32_t> iblank(27, 1);
        iblank[0] = 0;
        EXPECT_EQ(*m.vertex_properties.find<std::int32_t>("iblank"), iblank);
        ASSERT_EQ(m.cells.size(), 7u);  // the corner's one cell goes, as VTK hides it
        EXPECT_EQ(*m.cell_properties.find<double>("c"), range(10, 10, 7));
    }
}

TEST(VtkFidelity, HiddenCellsOfAnUnstructuredGridAreLeftOut) {
    ::testing::internal::CaptureStderr();
    const MeshData m = read_vtk_xml_data(data("ghost_hidden_tet.vtu"));
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_NE(err.find("1 cell hidden (vtkGhostType) left out"), std::string::npos) << err;
    ASSERT_EQ(m.cells.size(), 1u);
    EXPECT_EQ(std::vector<Index>(m.cells.vertices[0].begin(), m.cells.vertices[0].end()), (std::vector<Index>{1, 2, 3, 4}));
    EXPECT_EQ(m.cell_properties.find_tuples("cell_stress")->values, range(1, 1, 9));
    EXPECT_EQ(m.cell_properties.find_tuples("pair")->values, (std::vector<double>{3, 4}));
    EXPECT_EQ(m.read_counts.at("hidden_cells_dropped"), 1u);
}

}  // namespace
