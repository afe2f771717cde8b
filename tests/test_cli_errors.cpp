// SPDX-License-Identifier: MIT
// Every command given bad input, a bad option value or an impossible request: exit code 2,
// one message on stderr naming the file and its position (or the option), no crash, and no
// output file left behind. One table; each row is its own test case.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "cli_runner.hpp"

namespace fs = std::filesystem;
using polyvol::testing::run_cli;

namespace {

const fs::path& dir() {
    static const fs::path d = fs::temp_directory_path() / ("polyvol-cli-errors-" + std::to_string(::getpid()));
    return d;
}
std::string in(const std::string& name) { return (dir() / name).string(); }

void write(const std::string& name, const std::string& bytes) {
    std::ofstream(dir() / name, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}
template <class T>
void put(std::string& s, T v) {
    s.append(reinterpret_cast<const char*>(&v), sizeof v);
}

/// A ni x nj x nk little-endian float32 PLOT3D grid (whole file); coordinate `nan_at` NaN.
std::string plot3d_grid(int ni, int nj, int nk, int nan_at = -1) {
    std::string s;
    put(s, std::int32_t(ni)), put(s, std::int32_t(nj)), put(s, std::int32_t(nk));
    int n = 0;
    for (int axis = 0; axis < 3; ++axis)
        for (int k = 0; k < nk; ++k)
            for (int j = 0; j < nj; ++j)
                for (int i = 0; i < ni; ++i, ++n)
                    put(s, n == nan_at ? std::numeric_limits<float>::quiet_NaN()
                                       : float(axis == 0 ? i : axis == 1 ? j + 0.1 * i : k));
    return s;
}

/// Its Q file: density 1 + 0.1 p, momentum (0.2, 0.1 p, 0), energy 2.5 + 0.05 p.
std::string plot3d_q(int ni, int nj, int nk) {
    std::string s;
    put(s, std::int32_t(ni)), put(s, std::int32_t(nj)), put(s, std::int32_t(nk));
    for (float h : {0.5f, 0.0f, 1e6f, 0.0f}) put(s, h);
    const int n = ni * nj * nk;
    for (int p = 0; p < n; ++p) put(s, 1.0f + 0.1f * float(p));
    for (int p = 0; p < n; ++p) put(s, 0.2f);
    for (int p = 0; p < n; ++p) put(s, 0.1f * float(p));
    for (int p = 0; p < n; ++p) put(s, 0.0f);
    for (int p = 0; p < n; ++p) put(s, 2.5f + 0.05f * float(p));
    return s;
}

class CliErrorFiles : public ::testing::Environment {
public:
    void SetUp() override {
        fs::create_directories(dir());
        fs::create_directories(dir() / "adir.png");  // a directory where an image would go
        write("tiny.xyz", plot3d_grid(3, 2, 2));
        write("tiny.q", plot3d_q(3, 2, 2));
        write("other.xyz", plot3d_grid(4, 2, 2));  // 16 points: tiny.q has 12
        write("nan.xyz", plot3d_grid(3, 2, 2, 13));  // y of point 1
        write("trunc.xyz", plot3d_grid(3, 2, 2).substr(0, 100));
        write("tf.json", R"({"field": "density", "opacity_unit_length": 1,
            "color": [{"value": 1, "rgb": [1, 0, 0]}, {"value": 2.1, "rgb": [0, 0, 1]}],
            "opacity": [{"value": 1, "alpha": 0.5}, {"value": 2.1, "alpha": 1}]})");
        write("bad.json", R"({"field": "density", "color": [{"value": 1, "rgb": [1, 0)");
        write("bad.vtk", "# vtk DataFile Version 3.0\ntiny\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS four double\n");
        write("nan.vtk",
              "# vtk DataFile Version 3.0\ntet\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 4 double\n"
              "0 0 0\n1 0 0\n0 nan 0\n0 0 1\nCELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n");
        write("bad.msh", "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 2 x\n");
        write("unknown.abc", "whatever\n");
        write("wrong_magic.vtu", "# vtk DataFile Version 3.0\nnot xml\n");
        write("points.csv", "x,y,z,density\n0,0,0,1\n1,0,0,2\n0,1,0,3\n0,0,1,x\n");
        write("lonely.node", "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n");  // no .ele
        // Good files in other formats from the CLI itself, then cut short.
        const std::string spec = in("tiny.xyz") + "+" + in("tiny.q");
        for (const char* f : {"tiny.vtu", "tiny.vtk", "tiny.msh", "tiny.mesh"}) {
            const auto r = run_cli("convert " + spec + " " + in(f) + " --encoding " +
                                   (std::strcmp(f, "tiny.mesh") == 0 ? "ascii" : "binary"));
            ASSERT_EQ(r.code, 0) << r.err;
            std::ifstream is(dir() / f, std::ios::binary);
            std::string bytes((std::istreambuf_iterator<char>(is)), std::istreambuf_iterator<char>());
            write(std::string("trunc_") + f, bytes.substr(0, bytes.size() * 2 / 3));
        }
        fs::copy_file(dir() / "tiny.sol", dir() / "trunc_tiny.sol", fs::copy_options::overwrite_existing);
    }
    void TearDown() override { fs::remove_all(dir()); }
};
const auto* const files = ::testing::AddGlobalTestEnvironment(new CliErrorFiles);

struct Case {
    const char* name;
    std::string args;    ///< after the command name; {d} is the input directory
    std::string expect;  ///< in the message; {d} as above
    std::string output;  ///< the file the command would write ({d}/...), must not exist after
};
// gtest prints a parameter's bytes unless told how; the command line says what the case is.
void PrintTo(const Case& c, std::ostream* os) { *os << c.args; }

std::string expand(std::string s) {
    for (std::size_t at; (at = s.find("{d}")) != std::string::npos;) s.replace(at, 3, dir().string());
    return s;
}

const std::string tiny = "{d}/tiny.xyz+{d}/tiny.q";
const std::string fin = std::string(POLYVOL_DATA_DIR) + "/bluntfinxyz.bin+" + POLYVOL_DATA_DIR + "/bluntfinq.bin";

const Case cases[] = {
    // info
    {"InfoTruncatedPlot3d", "info {d}/trunc.xyz", "{d}/trunc.xyz", ""},
    {"InfoTruncatedVtu", "info {d}/trunc_tiny.vtu", "{d}/trunc_tiny.vtu: ", ""},
    {"InfoTruncatedVtk", "info {d}/trunc_tiny.vtk", "{d}/trunc_tiny.vtk: byte ", ""},
    {"InfoTruncatedGmsh", "info {d}/trunc_tiny.msh", "{d}/trunc_tiny.msh: byte ", ""},
    {"InfoTruncatedMedit", "info {d}/trunc_tiny.mesh", "{d}/trunc_tiny.mesh: line ", ""},
    {"InfoMalformedVtk", "info {d}/bad.vtk", "{d}/bad.vtk: line 5", ""},
    {"InfoMalformedGmsh", "info {d}/bad.msh", "{d}/bad.msh: line 5", ""},
    {"InfoMismatchedGridAndQ", "info {d}/other.xyz+{d}/tiny.q", "{d}/tiny.q", ""},
    {"InfoNanCoordinatePlot3d", "info {d}/nan.xyz", "{d}/nan.xyz: byte ", ""},
    {"InfoNanCoordinateVtk", "info {d}/nan.vtk", "{d}/nan.vtk: line 8", ""},
    {"InfoUnknownFormat", "info {d}/unknown.abc", "{d}/unknown.abc", ""},
    {"InfoWrongMagic", "info {d}/wrong_magic.vtu", "{d}/wrong_magic.vtu: byte 0", ""},
    {"InfoMissingFile", "info {d}/missing.vtu", "{d}/missing.vtu", ""},
    {"InfoTetgenWithoutEle", "info {d}/lonely.node", "{d}/lonely.ele", ""},
    {"InfoUnknownFromValue", "info --from cgns {d}/tiny.xyz", "--from", ""},
    {"InfoBadRealBytes", "info --real-bytes 5 " + tiny, "--real-bytes", ""},
    {"InfoMaxMemoryOnBluntFin", "info --max-memory 1M " + fin, "memory limit of 1.0 MB", ""},
    {"InfoMaxMemoryBeforeCommand", "--max-memory 1M info " + fin, "bluntfinxyz.bin", ""},
    {"InfoMaxMemoryInKiB", "info --max-memory 1000KiB " + fin, "memory limit of 1.0 MB", ""},
    {"InfoMaxMemoryInMiB", "info --max-memory 2MiB " + fin, "memory limit of 2.1 MB", ""},
    {"InfoMaxMemoryPastSixtyFourBits", "info --max-memory 18446745T " + tiny, "--max-memory '18446745T'", ""},
    {"InfoBadMaxMemory", "info --max-memory lots " + tiny, "--max-memory", ""},
    // convert
    {"ConvertTruncatedInput", "convert {d}/trunc_tiny.vtu {d}/out.vtk", "{d}/trunc_tiny.vtu: ", "{d}/out.vtk"},
    {"ConvertMalformedInput", "convert {d}/bad.vtk {d}/out.vtu", "{d}/bad.vtk: line 5", "{d}/out.vtu"},
    {"ConvertMismatchedGridAndQ", "convert {d}/other.xyz+{d}/tiny.q {d}/out.vtu", "{d}/tiny.q", "{d}/out.vtu"},
    {"ConvertNanCoordinate", "convert {d}/nan.vtk {d}/out.vtu", "{d}/nan.vtk: line 8", "{d}/out.vtu"},
    {"ConvertUnknownOutputFormat", "convert " + tiny + " {d}/out.abc", "{d}/out.abc", "{d}/out.abc"},
    {"ConvertUnknownEncoding", "convert " + tiny + " {d}/out.vtu --encoding zip", "--encoding", "{d}/out.vtu"},
    {"ConvertUnknownFormatValue", "convert " + tiny + " {d}/out.vtu --format hdf5", "--format", "{d}/out.vtu"},
    {"ConvertMissingField", "convert " + tiny + " {d}/out.vtu --field vorticity", "vorticity", "{d}/out.vtu"},
    {"ConvertIntoMissingDirectory", "convert " + tiny + " {d}/nodir/out.vtu", "{d}/nodir/out.vtu", "{d}/nodir/out.vtu"},
    {"ConvertImpossibleFormat", "convert {d}/nan.vtk {d}/out.vts", "{d}/nan.vtk", "{d}/out.vts"},
    {"ConvertMaxMemory", "convert --max-memory 1M " + fin + " {d}/out.vtu", "memory limit", "{d}/out.vtu"},
    // tetrahedralize
    {"TetTruncatedInput", "tetrahedralize {d}/trunc_tiny.msh {d}/out.vtu", "{d}/trunc_tiny.msh: byte ", "{d}/out.vtu"},
    {"TetMalformedInput", "tetrahedralize {d}/bad.vtk {d}/out.vtu", "{d}/bad.vtk: line 5", "{d}/out.vtu"},
    {"TetMismatchedGridAndQ", "tetrahedralize {d}/other.xyz+{d}/tiny.q {d}/out.vtu", "{d}/tiny.q", "{d}/out.vtu"},
    {"TetNanCoordinate", "tetrahedralize {d}/nan.xyz {d}/out.vtu", "{d}/nan.xyz: byte ", "{d}/out.vtu"},
    {"TetBadPointValue", "tetrahedralize {d}/points.csv {d}/out.vtu", "{d}/points.csv: line 5", "{d}/out.vtu"},
    {"TetUnknownSplit", "tetrahedralize " + tiny + " {d}/out.vtu --split 7", "--split", "{d}/out.vtu"},
    {"TetUnknownOutputFormat", "tetrahedralize " + tiny + " {d}/out.abc", "{d}/out.abc", "{d}/out.abc"},
    {"TetIntoMissingDirectory", "tetrahedralize " + tiny + " {d}/nodir/out.vtu", "{d}/nodir/out.vtu", "{d}/nodir/out.vtu"},
    {"TetUnknownFormat", "tetrahedralize {d}/unknown.abc {d}/out.vtu", "{d}/unknown.abc", "{d}/out.vtu"},
    {"TetMaxMemory", "tetrahedralize --max-memory 1M " + fin + " {d}/out.vtu", "memory limit of 1.0 MB", "{d}/out.vtu"},
    // decimate
    {"DecimateTruncatedInput", "decimate {d}/trunc_tiny.vtk --strategy uniform-range --buckets 4 --out {d}/kept.vtp",
     "{d}/trunc_tiny.vtk: byte ", "{d}/kept.vtp"},
    {"DecimateMismatchedGridAndQ", "decimate {d}/other.xyz+{d}/tiny.q --strategy uniform-range --buckets 4 --out {d}/kept.vtp",
     "{d}/tiny.q", "{d}/kept.vtp"},
    {"DecimateNegativeBuckets", "decimate " + tiny + " --strategy uniform-range --buckets -3 --out {d}/kept.vtp", "--buckets",
     "{d}/kept.vtp"},
    {"DecimateZeroBuckets", "decimate " + tiny + " --strategy uniform-range --buckets 0 --out {d}/kept.vtp", "--buckets",
     "{d}/kept.vtp"},
    {"DecimateUnknownStrategy", "decimate " + tiny + " --strategy random --buckets 4 --out {d}/kept.vtp", "--strategy",
     "{d}/kept.vtp"},
    {"DecimateMissingField", "decimate " + tiny + " --field vorticity --strategy uniform-range --buckets 4 --out {d}/kept.vtp",
     "vorticity", "{d}/kept.vtp"},
    {"DecimateBadTarget", "decimate " + tiny + " --strategy uniform-range --target 1.5 --out {d}/kept.vtp", "--target",
     "{d}/kept.vtp"},
    {"DecimateBadKeep", "decimate " + tiny + " --strategy uniform-range --buckets 4 --keep cube:1 --out {d}/kept.vtp", "--keep",
     "{d}/kept.vtp"},
    {"DecimateIntoMissingDirectory", "decimate " + tiny + " --strategy uniform-range --buckets 4 --out {d}/nodir/kept.vtp",
     "{d}/nodir/kept.vtp", "{d}/nodir/kept.vtp"},
    {"DecimatePlotIntoMissingDirectory",
     "decimate " + tiny + " --strategy uniform-range --buckets 4 --plot {d}/nodir/hist.png", "{d}/nodir/hist.png",
     "{d}/nodir/hist.png"},
    {"DecimateMalformedTf", "decimate " + tiny + " --strategy tf --tf {d}/bad.json --out {d}/kept.vtp", "{d}/bad.json",
     "{d}/kept.vtp"},
    {"DecimateMaxMemory", "decimate --max-memory 2M " + fin + " --strategy features --buckets 4 --out {d}/kept.vtp",
     "memory limit of 2.0 MB", "{d}/kept.vtp"},
    // render
    {"RenderTruncatedInput", "render {d}/trunc_tiny.vtu --tf {d}/tf.json --out {d}/img.png", "{d}/trunc_tiny.vtu: ",
     "{d}/img.png"},
    {"RenderMismatchedGridAndQ", "render {d}/other.xyz+{d}/tiny.q --tf {d}/tf.json --out {d}/img.png", "{d}/tiny.q",
     "{d}/img.png"},
    {"RenderNanCoordinate", "render {d}/nan.xyz --xray 0,1 --out {d}/img.png", "{d}/nan.xyz: byte ", "{d}/img.png"},
    {"RenderZeroSize", "render " + tiny + " --tf {d}/tf.json --size 0x0 --out {d}/img.png", "--size", "{d}/img.png"},
    {"RenderHugeSize", "render " + tiny + " --tf {d}/tf.json --size 100000x100000 --out {d}/img.png", "--size", "{d}/img.png"},
    {"RenderBadSize", "render " + tiny + " --tf {d}/tf.json --size big --out {d}/img.png", "--size", "{d}/img.png"},
    {"RenderBadView", "render " + tiny + " --tf {d}/tf.json --view 30 --out {d}/img.png", "--view", "{d}/img.png"},
    {"RenderNonNumericView", "render " + tiny + " --tf {d}/tf.json --view north,up --out {d}/img.png", "--view", "{d}/img.png"},
    {"RenderNanView", "render " + tiny + " --tf {d}/tf.json --view nan,20 --out {d}/img.png", "--view", "{d}/img.png"},
    {"RenderNegativeZoom", "render " + tiny + " --tf {d}/tf.json --zoom -2 --out {d}/img.png", "--zoom", "{d}/img.png"},
    {"RenderZeroFrames", "render " + tiny + " --tf {d}/tf.json --frames 0 --out {d}/img.png", "--frames", "{d}/img.png"},
    {"RenderUnknownOverlap", "render " + tiny + " --tf {d}/tf.json --overlap max --out {d}/img.png", "--overlap", "{d}/img.png"},
    {"RenderMissingTf", "render " + tiny + " --tf {d}/missing.json --out {d}/img.png", "{d}/missing.json", "{d}/img.png"},
    {"RenderMalformedTf", "render " + tiny + " --tf {d}/bad.json --out {d}/img.png", "{d}/bad.json", "{d}/img.png"},
    {"RenderMissingField", "render " + tiny + " --tf {d}/tf.json --field vorticity --out {d}/img.png", "vorticity", "{d}/img.png"},
    {"RenderNegativeBuckets", "render " + tiny + " --tf {d}/tf.json --decimate uniform-range --buckets -1 --out {d}/img.png",
     "--buckets", "{d}/img.png"},
    {"RenderBadWall", "render " + tiny + " --tf {d}/tf.json --wall q=1 --out {d}/img.png", "--wall", "{d}/img.png"},
    {"RenderIntoMissingDirectory", "render " + tiny + " --tf {d}/tf.json --out {d}/nodir/img.png", "{d}/nodir/img.png",
     "{d}/nodir/img.png"},
    {"RenderUnknownImageFormat", "render " + tiny + " --tf {d}/tf.json --out {d}/img.gif", "{d}/img.gif", "{d}/img.gif"},
    {"RenderImageTooBigForMemory", "render " + tiny + " --tf {d}/tf.json --size 16000x16000 --max-memory 100M --out {d}/img.png",
     "rendering 16000 x 16000 would need", "{d}/img.png"},
    // error and bench
    {"ErrorTruncatedInput", "error {d}/trunc_tiny.vtk --strategy uniform-range --buckets 2", "{d}/trunc_tiny.vtk: byte ", ""},
    {"ErrorTooManyViews", "error " + tiny + " --strategy uniform-range --buckets 2 --views 17", "--views", ""},
    {"ErrorTinyImages", "error " + tiny + " --strategy uniform-range --buckets 2 --size 4", "--size", ""},
    {"ErrorLinearWithLocal", "error " + tiny + " --strategy local --linear 0.01", "--linear", ""},
    {"ErrorNegativeLinear", "error " + tiny + " --strategy features --buckets 2 --linear -1", "--linear", ""},
    {"ErrorIsolatedWithoutFits", "error " + tiny + " --strategy features --buckets 2 --isolated", "--isolated", ""},
    {"ErrorToleranceWithoutLocal", "error " + tiny + " --strategy features --buckets 2 --tolerance 0.1", "--tolerance", ""},
    {"ErrorNanFreeStream", "error " + tiny + " --strategy features --buckets 2 --free-stream nan", "--free-stream", ""},
    {"BenchWithoutTf", "bench " + tiny + " --views 1 --size 16", "--tf", ""},
    {"BenchUnknownStrategy", "bench " + tiny + " --tf {d}/tf.json --strategies uniform-range,random", "random", ""},
    {"BenchLocalPlusLinear", "bench " + tiny + " --tf {d}/tf.json --strategies local+linear", "local+linear", ""},
    {"BenchPlotBadExtension", "bench " + tiny + " --tf {d}/tf.json --plot {d}/sweep.gif", "{d}/sweep.gif", "{d}/sweep.gif"},
    {"BenchPlotIntoMissingDirectory",
     "bench " + tiny + " --tf {d}/tf.json --strategies uniform-range --buckets 2 --views 1 --size 16 --render-size 16x16 "
     "--frames 1 --plot {d}/nodir/sweep.svg",
     "{d}/nodir/sweep.svg", "{d}/nodir/sweep.svg"},
    // Outputs are checked before the work (issue 19): a long run does not fail at its end,
    // and a command with several outputs writes none when one cannot be written.
    {"BenchCsvIntoMissingDirectory",
     "bench " + tiny + " --tf {d}/tf.json --strategies uniform-range --buckets 2 --views 1 --size 16 --render-size 16x16 "
     "--frames 1 --csv {d}/nodir/sweep.csv",
     "--csv: cannot write here: directory '{d}/nodir' does not exist", "{d}/nodir/sweep.csv"},
    {"BenchCsvWrittenOnlyWithTheMarkdown",
     "bench " + tiny + " --tf {d}/tf.json --strategies uniform-range --buckets 2 --views 1 --size 16 --render-size 16x16 "
     "--frames 1 --csv {d}/sweep_ok.csv --markdown {d}/nodir/sweep.md",
     "--markdown: cannot write here", "{d}/sweep_ok.csv"},
    {"ErrorImagesUnderAFile",
     "error " + tiny + " --strategy uniform-range --buckets 2 --views 1 --size 16 --images {d}/tf.json/images",
     "--images: cannot create the directory: '{d}/tf.json' is not a writable directory", ""},
    {"RenderOutCheckedBeforeRendering", "render " + tiny + " --tf {d}/tf.json --size 16x16 --out {d}/nodir/img.png",
     "--out: cannot write here: directory '{d}/nodir' does not exist", "{d}/nodir/img.png"},
    {"RenderOntoADirectory", "render " + tiny + " --tf {d}/tf.json --size 16x16 --out {d}/adir.png",
     "--out: is a directory, not a file", ""},
    {"RenderMaxMemoryOnBluntFin", "render " + fin + " --tf {d}/tf.json --max-memory 1M --out {d}/img.png", "memory limit",
     "{d}/img.png"},
};

class CliError : public ::testing::TestWithParam<Case> {};

TEST_P(CliError, ExitsTwoWithOneClearMessageAndNoOutput) {
    const Case& c = GetParam();
    if (!c.output.empty()) fs::remove(expand(c.output));
    const auto r = run_cli(expand(c.args));
    EXPECT_EQ(r.code, 2) << "stderr: " << r.err << "\nstdout: " << r.out;
    const std::string expect = expand(c.expect);
    EXPECT_NE(r.err.find(expect), std::string::npos) << "expected '" << expect << "' in: " << r.err;
    // One message: a single line that says what failed (CLI11 may add a line of usage help).
    EXPECT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("Sanitizer"), std::string::npos) << r.err;
    if (!c.output.empty()) {
        EXPECT_FALSE(fs::exists(expand(c.output))) << expand(c.output) << " was written";
    }
    // No temporary file left beside the output either.
    for (const auto& e : fs::directory_iterator(dir()))
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

std::string case_name(const ::testing::TestParamInfo<Case>& param) { return param.param.name; }

INSTANTIATE_TEST_SUITE_P(Table, CliError, ::testing::ValuesIn(cases), case_name);

}  // namespace

TEST(CliMemoryOption, AnySizeUnderTwoToTheSixtyFourIsALimit) {
    // 18,446,744 T is just under 2^64 bytes: a limit (that nothing reaches); one T more is not
    // a size (the table above).
    const auto r = run_cli("info --max-memory 18446744T " + expand(tiny));
    EXPECT_EQ(r.code, 0) << r.err;
}
