// SPDX-License-Identifier: MIT
// Every option of every command acts or is refused (issue 19; README, "Options"). One table:
// each row runs a command without and with the option and the two runs must differ (exit
// code, JSON with its timings dropped, stderr, or the output file), or the run with it must
// exit 2 with a message naming it. The option lists come from each command's --help, so an
// option added without a row fails OptionTable.EveryOptionHasARow.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli_runner.hpp"

namespace fs = std::filesystem;
using polyvol::testing::slurp;

namespace {

const fs::path& dir() {
    static const fs::path d = fs::temp_directory_path() / ("polyvol-cli-options-" + std::to_string(::getpid()));
    return d;
}

void write(const std::string& name, const std::string& text) {
    std::ofstream(dir() / name, std::ios::binary | std::ios::trunc) << text;
}

struct Outcome {
    int code = -1;
    std::string out, err, file;
};

/// `args` through the shell after the binary, stopped after 60 s (a `serve` that was not
/// refused would listen for ever).
Outcome run(const std::string& args) {
    const std::string tag = (dir() / ("run-" + std::to_string(std::rand()))).string();
    const std::string cmd = "timeout 60 " + std::string(POLYVOL_CLI) + " " + args + " >" + tag + ".out 2>" + tag +
                            ".err </dev/null";
    const int status = std::system(cmd.c_str());
    Outcome r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = slurp(tag + ".out");
    r.err = slurp(tag + ".err");
    fs::remove(tag + ".out");
    fs::remove(tag + ".err");
    return r;
}

/// Timings (keys with "seconds"), the speed-up and peak memory vary from run to run.
void drop_volatile(nlohmann::json& j) {
    if (j.is_array())
        for (auto& e : j) drop_volatile(e);
    if (!j.is_object()) return;
    for (auto it = j.begin(); it != j.end();) {
        const std::string& k = it.key();
        if (k.find("seconds") != std::string::npos || k == "speedup" || k == "peak_memory_bytes" || k == "probes" ||
            k == "coefficients")
            it = j.erase(it);
        else
            drop_volatile(*it++);
    }
}

std::string expand(std::string s) {
    const std::string data = POLYVOL_DATA_DIR;
    const std::pair<std::string, std::string> keys[] = {
        {"{fin}", data + "/bluntfinxyz.bin+" + data + "/bluntfinq.bin"},
        // Two blocks that overlap by half (multi-bin's two blocks only share a face).
        {"{two}", "{d}/tiny.xyz+{d}/tiny.q {d}/shifted.xyz+{d}/tiny.q --tf {d}/tf_tiny.json"},
        {"{tf}", data + "/bluntfin_density_tf.json"},
        {"{d}", dir().string()},
    };
    for (const auto& [key, value] : keys)  // in order: {two} holds {d}
        for (std::size_t at; (at = s.find(key)) != std::string::npos;) s.replace(at, key.size(), value);
    return s;
}

/// A run with its output file (if any) read and removed, stdout JSON without timings.
Outcome run_row(const std::string& args, const std::string& output) {
    const std::string file = expand(output);
    if (!file.empty()) fs::remove(file);
    Outcome r = run(expand(args));
    if (!file.empty()) r.file = fs::exists(file) ? slurp(file) : std::string("<no file>");
    if (!file.empty()) fs::remove(file);
    nlohmann::json j = nlohmann::json::parse(r.out, nullptr, false);
    if (!j.is_discarded()) {
        drop_volatile(j);
        r.out = j.dump(1);
    }
    return r;
}

enum class Expect {
    differs,  ///< `with` differs from `without`
    refused,  ///< `with` exits 2 naming the option (or `message`)
    prints,   ///< `with` exits 0 printing `message` (--help, --version)
    listed,   ///< a live server's option: only that it is listed (tests/test_viewer_protocol.cpp)
};

struct Row {
    std::string command;  ///< "" for the options before the command
    std::string option;
    Expect expect;
    std::string without;  ///< the arguments without the option (differs)
    std::string with;     ///< the arguments with it
    std::string output;   ///< a file whose bytes are compared too ("" none)
    std::string message;  ///< refused/prints: what stderr/stdout must hold (default: the option)
};
void PrintTo(const Row& r, std::ostream* os) { *os << r.command << " " << r.option << ": " << r.with; }

Row differs(std::string command, std::string option, std::string without, std::string with, std::string output = "") {
    return {std::move(command), std::move(option), Expect::differs, std::move(without), std::move(with), std::move(output), ""};
}
Row refused(std::string command, std::string option, std::string with, std::string message = "") {
    return {std::move(command), std::move(option), Expect::refused, "", std::move(with), "", std::move(message)};
}

// The command lines rows start from.
const std::string info = "info {fin} --json";
const std::string convert_vtu = "convert {fin} {d}/c.vtu --json";
const std::string tet_grid = "tetrahedralize {d}/tiny.xyz+{d}/tiny.q {d}/t.vtu --json";
const std::string tet_surface = "tetrahedralize {d}/cube.off {d}/t.vtu --json";
const std::string tet_points = "tetrahedralize {d}/points.csv {d}/t.vtu --json";
const std::string decimate = "decimate {fin} --json --strategy";
const std::string render = "render {fin} --size 24x24 --out {d}/r.png --json";
const std::string render_colour = render + " --tf {tf}";
const std::string render_xray = render + " --xray 0.2,2";
const std::string render_multi = "render {two} --size 24x24 --out {d}/r.png --json";
const std::string error = "error {fin} --views 1 --size 16 --json --strategy";
const std::string error_n1 = "--views 1 --size 16 --json --strategy uniform-range --buckets 1";
const std::string bench = "bench {fin} --tf {tf} --views 1 --size 16 --render-size 16x16 --frames 1 --json";
const std::string bench_features = bench + " --strategies features --buckets 2";
const std::string serve = "serve {fin} --port 0";

/// The options every command that reads a scene shares (--from and the PLOT3D layout):
/// forced otherwise than the blunt fin's detected layout, the read fails saying how it read.
std::vector<Row> scene_rows(const std::string& command, const std::string& base) {
    const std::pair<const char*, const char*> forced[] = {
        {"--from", "--from vtu"},      {"--endian", "--endian little"},        {"--records", "--records yes"},
        {"--real-bytes", "--real-bytes 8"}, {"--iblank", "--iblank yes"},      {"--multi-grid", "--multi-grid yes"},
        {"--ascii", "--ascii"},
    };
    std::vector<Row> rows;
    for (const auto& [option, args] : forced) {
        if (command == "serve") rows.push_back(refused(command, option, base + " " + args, "bluntfinxyz.bin"));
        else rows.push_back(differs(command, option, base, base + " " + args));
    }
    // The ratio of specific heats changes the derived pressure (and Mach number).
    if (command == "serve") rows.push_back(refused(command, "--gamma", base + " --gamma 20", "--gamma"));
    else rows.push_back(differs(command, "--gamma", base + " --field pressure", base + " --field pressure --gamma 1.3"));
    // The blunt fin holds one time: --time is refused there.
    rows.push_back(refused(command, "--time", base + " --time latest", "--time"));
    return rows;
}

std::vector<Row> make_rows() {
    std::vector<Row> t;
    const auto add = [&](std::vector<Row> rows) { t.insert(t.end(), rows.begin(), rows.end()); };
    for (const char* c : {"info", "convert", "tetrahedralize", "decimate", "render", "error", "bench", "serve"})
        t.push_back({c, "--help", Expect::prints, "", std::string(c) + " --help", "", "Usage:"});
    t.push_back({"", "--help", Expect::prints, "", "--help", "", "Usage:"});
    t.push_back({"", "--version", Expect::prints, "", "--version", "", "polyvol "});
    t.push_back(differs("", "--max-memory", info, "--max-memory 1M " + info));

    // info (--field is not info's: the scene options' --gamma row is written out here)
    for (Row r : scene_rows("info", info))
        if (r.option != "--gamma") t.push_back(r);
    t.push_back(differs("info", "--gamma", info, info + " --gamma 1.3"));
    t.push_back(differs("info", "--json", "info {fin}", info));

    // convert
    for (Row r : scene_rows("convert", convert_vtu))
        if (r.option != "--gamma") t.push_back(r);
    t.push_back(differs("convert", "--gamma", convert_vtu, convert_vtu + " --gamma 1.3", "{d}/c.vtu"));
    add({
        differs("convert", "--field", convert_vtu, convert_vtu + " --field density", "{d}/c.vtu"),
        differs("convert", "--format", "convert {fin} {d}/c.dat --json", "convert {fin} {d}/c.dat --json --format vtu",
                "{d}/c.dat"),
        differs("convert", "--encoding", convert_vtu, convert_vtu + " --encoding ascii", "{d}/c.vtu"),
        differs("convert", "--compression-level", convert_vtu + " --encoding compressed",
                convert_vtu + " --encoding compressed --compression-level 9", "{d}/c.vtu"),
        differs("convert", "--gmsh-version", "convert {fin} {d}/c.msh --json",
                "convert {fin} {d}/c.msh --json --gmsh-version 22", "{d}/c.msh"),
        differs("convert", "--vtk-header", convert_vtu, convert_vtu + " --vtk-header 4", "{d}/c.vtu"),
        differs("convert", "--vtk-header", convert_vtu + " --vtk-header 4", convert_vtu + " --vtk-header 8", "{d}/c.vtu"),
        differs("convert", "--vtk-inline", convert_vtu, convert_vtu + " --vtk-inline", "{d}/c.vtu"),
        differs("convert", "--json", "convert {fin} {d}/c.vtu", convert_vtu),
        // Accepted and ignored before issue 19:
        refused("convert", "--encoding", "convert {fin} {d}/c.vtk --encoding compressed"),
        refused("convert", "--encoding", "convert {fin} {d}/c.mesh --encoding compressed"),
        refused("convert", "--encoding", "convert {fin} {d}/c.xyz --encoding compressed"),
        refused("convert", "--encoding", "convert {fin} {d}/c.msh --encoding compressed"),
        refused("convert", "--encoding", "convert {fin} {d}/c.mesh --encoding binary"),
        refused("convert", "--compression-level", convert_vtu + " --compression-level 5"),
        refused("convert", "--vtk-header", "convert {fin} {d}/c.vtk --vtk-header 4"),
        refused("convert", "--vtk-header", convert_vtu + " --encoding ascii --vtk-header 4"),
        refused("convert", "--vtk-inline", "convert {fin} {d}/c.msh --vtk-inline"),
        refused("convert", "--gmsh-version", convert_vtu + " --gmsh-version 22"),
        refused("convert", "--field", "convert {fin} --field density {d}/c.stl"),
        // A repeatable option takes one word: the output stays the output.
        differs("convert", "--field", convert_vtu, "convert {fin} --field density {d}/c.vtu --json", "{d}/c.vtu"),
    });

    // tetrahedralize: TetGen for surfaces and points, the split for grids.
    add({
        differs("tetrahedralize", "--split", tet_grid, tet_grid + " --split 6"),
        differs("tetrahedralize", "--quality", tet_surface, tet_surface + " --quality 1.1"),
        differs("tetrahedralize", "--min-dihedral", tet_surface + " --max-volume 0.05",
                tet_surface + " --max-volume 0.05 --min-dihedral 20"),
        differs("tetrahedralize", "--max-volume", tet_surface, tet_surface + " --max-volume 0.01"),
        refused("tetrahedralize", "--time-limit", tet_grid + " --time-limit 5"),
        differs("tetrahedralize", "--points", tet_grid, tet_grid + " --points"),
        differs("tetrahedralize", "--merge-points", tet_points, tet_points + " --merge-points"),
        differs("tetrahedralize", "--json", "tetrahedralize {d}/tiny.xyz+{d}/tiny.q {d}/t.vtu", tet_grid),
        refused("tetrahedralize", "--quality", tet_surface + " --quality 0.5"),
        refused("tetrahedralize", "--max-volume", tet_surface + " --max-volume -1"),
        refused("tetrahedralize", "--points", tet_points + " --points"),
        refused("tetrahedralize", "--merge-points", tet_grid + " --merge-points"),
    });

    // decimate
    add(scene_rows("decimate", decimate + " features --buckets 4"));
    add({
        differs("decimate", "--strategy", decimate + " features --buckets 4", decimate + " uniform-range --buckets 4"),
        differs("decimate", "--buckets", decimate + " features --buckets 4", decimate + " features --buckets 2"),
        differs("decimate", "--boundaries", decimate + " user --boundaries 1,2", decimate + " user --boundaries 1,2,3"),
        differs("decimate", "--use", decimate + " tf --tf {tf}", decimate + " tf --tf {tf} --use 0,2"),
        differs("decimate", "--target", decimate + " features --buckets 4", decimate + " features --target 0.5"),
        differs("decimate", "--max-error", decimate + " auto --target 0.6", decimate + " auto --max-error 0.05"),
        refused("decimate", "--max-error", decimate + " features --buckets 4 --max-error 0.05"),
        differs("decimate", "--keep", decimate + " features --buckets 4",
                decimate + " features --buckets 4 --keep box:-10,-10,-10,0,10,10"),
        differs("decimate", "--tolerance", decimate + " local", decimate + " local --tolerance 0.05"),
        differs("decimate", "--linear", decimate + " features --buckets 4", decimate + " features --buckets 4 --linear 0.005"),
        differs("decimate", "--isolated", decimate + " features --buckets 4 --linear 0.05",
                decimate + " features --buckets 4 --linear 0.05 --isolated"),
        differs("decimate", "--isolated", decimate + " local --tolerance 0.05", decimate + " local --tolerance 0.05 --isolated"),
        refused("decimate", "--isolated", decimate + " features --buckets 4 --isolated"),
        refused("decimate", "--isolated", decimate + " auto --target 0.6 --isolated"),
        differs("decimate", "--tf", decimate + " tf --tf {tf}", decimate + " tf --tf {d}/paraview.json"),
        differs("decimate", "--field", decimate + " features --buckets 4", decimate + " features --buckets 4 --field pressure"),
        differs("decimate", "--tetrahedra", decimate + " features --buckets 4", decimate + " features --buckets 4 --tetrahedra"),
        differs("decimate", "--json", "decimate {fin} --strategy features --buckets 4", decimate + " features --buckets 4"),
        differs("decimate", "--out", decimate + " features --buckets 4", decimate + " features --buckets 4 --out {d}/k.vtp",
                "{d}/k.vtp"),
        differs("decimate", "--plot", decimate + " features --buckets 4", decimate + " features --buckets 4 --plot {d}/h.svg",
                "{d}/h.svg"),
        // --keep takes one word: the spec after it is an input, not a second region.
        differs("decimate", "--keep", decimate + " features --buckets 4",
                "decimate --keep box:-10,-10,-10,0,10,10 {fin} --json --strategy features --buckets 4"),
        refused("decimate", "--tetrahedra", "decimate {d}/tets.vtu --strategy features --buckets 2 --tetrahedra"),
        refused("decimate", "--tf", decimate + " features --buckets 4 --tf {tf}"),
    });

    // render
    add(scene_rows("render", render_xray));
    add({
        differs("render", "--tf", render_colour, render + " --tf {d}/paraview.json", "{d}/r.png"),
        differs("render", "--field", render_xray, render_xray + " --field pressure", "{d}/r.png"),
        // A vector field is its magnitude in every command (README, "Options").
        differs("render", "--field", render_xray, render + " --xray 0,6 --field momentum", "{d}/r.png"),
        differs("render", "--opacity-unit", render + " --tf {d}/paraview.json",
                render + " --tf {d}/paraview.json --opacity-unit 3", "{d}/r.png"),
        differs("render", "--cell-data", "render {d}/cells.vtk --tf {d}/tf_cells.json --size 24x24 --out {d}/r.png --json",
                "render {d}/cells.vtk --tf {d}/tf_cells.json --size 24x24 --out {d}/r.png --json --cell-data constant",
                "{d}/r.png"),
        differs("render", "--xray", render_colour, render_xray, "{d}/r.png"),
        differs("render", "--bits", render_xray, render_xray + " --bits 16", "{d}/r.png"),
        differs("render", "--view", render_colour, render_colour + " --view 60,10", "{d}/r.png"),
        differs("render", "--zoom", render_colour, render_colour + " --zoom 2", "{d}/r.png"),
        differs("render", "--perspective", render_colour, render_colour + " --perspective", "{d}/r.png"),
        differs("render", "--fov", render_colour + " --perspective", render_colour + " --perspective --fov 60", "{d}/r.png"),
        differs("render", "--near", render_colour + " --perspective", render_colour + " --perspective --near 45", "{d}/r.png"),
        differs("render", "--eye", render_colour, render_colour + " --eye 30,20,20", "{d}/r.png"),
        differs("render", "--centre", render_colour + " --eye 30,20,20", render_colour + " --eye 30,20,20 --centre 0,0,0",
                "{d}/r.png"),
        differs("render", "--up", render_colour + " --eye 30,20,20", render_colour + " --eye 30,20,20 --up 1,0,0", "{d}/r.png"),
        differs("render", "--size", render_colour, render_colour + " --size 32x24", "{d}/r.png"),
        differs("render", "--background", render_colour, render_colour + " --background 1,1,1", "{d}/r.png"),
        differs("render", "--overlap", render_multi, render_multi + " --overlap sum", "{d}/r.png"),
        differs("render", "--priority", render_multi + " --overlap priority",
                render_multi + " --overlap priority --priority 1,2", "{d}/r.png"),
        differs("render", "--wall", render_colour, render_colour + " --wall k=1", "{d}/r.png"),
        differs("render", "--termination", render_colour, render_colour + " --termination 0.3"),
        differs("render", "--no-skip-empty", render_colour, render_colour + " --no-skip-empty"),
        differs("render", "--pixel-lanes", render_colour, render_colour + " --pixel-lanes 1"),
        refused("render", "--pixel-lanes", render_colour + " --pixel-lanes 2"),
        differs("render", "--frames", render_colour, render_colour + " --frames 2"),
        differs("render", "--orbit", render_colour + " --frames 2", render_colour + " --frames 2 --orbit 90",
                "{d}/r_001.png"),
        differs("render", "--tetrahedra", render_colour, render_colour + " --tetrahedra"),
        differs("render", "--threads", render_colour, render_colour + " --threads 1"),
        differs("render", "--out", "render {fin} --tf {tf} --size 24x24 --json", render_colour, "{d}/r.png"),
        differs("render", "--json", "render {fin} --tf {tf} --size 24x24 --out {d}/r.png", render_colour),
        differs("render", "--budget", render_colour, render_colour + " --budget 1s"),
        differs("render", "--decimate", render_colour, render_colour + " --decimate features --buckets 4", "{d}/r.png"),
        differs("render", "--buckets", render_colour + " --decimate features --buckets 4",
                render_colour + " --decimate features --buckets 2", "{d}/r.png"),
        differs("render", "--boundaries", render_colour + " --decimate user --boundaries 1,2",
                render_colour + " --decimate user --boundaries 1,2,3"),
        differs("render", "--use", render_colour + " --decimate tf", render_colour + " --decimate tf --use 0,2"),
        differs("render", "--target", render_colour + " --decimate features --buckets 4",
                render_colour + " --decimate features --target 0.5"),
        differs("render", "--max-error", render_colour + " --decimate auto --target 0.6",
                render_colour + " --decimate auto --max-error 0.05"),
        differs("render", "--keep", render_colour + " --decimate features --buckets 4",
                render_colour + " --decimate features --buckets 4 --keep box:-10,-10,-10,0,10,10"),
        differs("render", "--tolerance", render_colour + " --decimate local",
                render_colour + " --decimate local --tolerance 0.05"),
        differs("render", "--linear", render_colour + " --decimate features --buckets 4",
                render_colour + " --decimate features --buckets 4 --linear 0.005"),
        differs("render", "--isolated", render_colour + " --decimate features --buckets 4 --linear 0.05",
                render_colour + " --decimate features --buckets 4 --linear 0.05 --isolated"),
        refused("render", "--isolated", render_colour + " --isolated"),
        // Accepted and ignored before issue 19:
        refused("render", "--bits", render_colour + " --bits 16"),
        refused("render", "--opacity-unit", render_colour + " --opacity-unit 2"),
        refused("render", "--priority", render_multi + " --priority 2,1"),
        refused("render", "--orbit", render_colour + " --orbit 90"),
        refused("render", "--xray", render_colour + " --xray 0.2,2"),
        refused("render", "--background", render_colour + " --background 2,0,0"),
        refused("render", "--tetrahedra", "render {d}/tets.vtu --xray 0,1 --json --tetrahedra"),
        refused("render", "--wall", "render {d}/tets.vtu --xray 0,1 --json --wall k=1"),
        refused("render", "--tolerance", render_colour + " --decimate features --buckets 4 --tolerance 0.05"),
        refused("render", "--overlap", render_colour + " --overlap sum"),
        refused("render", "--termination", render_xray + " --termination 0.5"),
        refused("render", "--fov", render_colour + " --fov 60"),
        refused("render", "--view", render_colour + " --eye 30,20,20 --view 60,10"),
        refused("render", "--cell-data", render_colour + " --cell-data constant"),
        // --xray takes one word: "0 5" is not LO,HI, and the spec is not a number.
        refused("render", "--xray", "render --xray 0 5 {fin} --json"),
    });
    // The extension is compared without case, as everywhere else.
    t.push_back(differs("render", "--out", "render {fin} --tf {tf} --size 24x24 --json",
                        "render {fin} --tf {tf} --size 24x24 --json --out {d}/UP.PNG", "{d}/UP.PNG"));

    // error
    add(scene_rows("error", error + " features --buckets 4"));
    add({
        differs("error", "--strategy", error + " features --buckets 4", error + " uniform-range --buckets 4"),
        differs("error", "--buckets", error + " features --buckets 4", error + " features --buckets 2"),
        differs("error", "--boundaries", error + " user --boundaries 1,2", error + " user --boundaries 1,2,3"),
        differs("error", "--use", error + " tf --tf {tf}", error + " tf --tf {tf} --use 0,2"),
        differs("error", "--target", error + " features --buckets 4", error + " features --target 0.5"),
        differs("error", "--max-error", error + " auto --target 0.6", error + " auto --max-error 0.05"),
        differs("error", "--keep", error + " features --buckets 4", error + " features --buckets 4 --keep box:-10,-10,-10,0,10,10"),
        differs("error", "--tolerance", error + " local", error + " local --tolerance 0.05"),
        differs("error", "--linear", error + " features --buckets 4", error + " features --buckets 4 --linear 0.005"),
        differs("error", "--isolated", error + " features --buckets 4 --linear 0.05",
                error + " features --buckets 4 --linear 0.05 --isolated"),
        refused("error", "--isolated", error + " features --buckets 4 --isolated"),
        differs("error", "--tf", error + " tf --tf {tf}", error + " tf --tf {d}/paraview.json"),
        differs("error", "--field", error + " features --buckets 4", error + " features --buckets 4 --field pressure"),
        differs("error", "--field", error + " features --buckets 4", error + " features --buckets 4 --field momentum"),
        differs("error", "--free-stream", error + " features --buckets 4", error + " features --buckets 4 --free-stream 1.5"),
        differs("error", "--views", error + " features --buckets 4", error + " features --buckets 4 --views 2"),
        differs("error", "--size", error + " features --buckets 4", error + " features --buckets 4 --size 24"),
        differs("error", "--tetrahedra", error + " features --buckets 4", error + " features --buckets 4 --tetrahedra"),
        differs("error", "--overlap", "error {d}/tiny.xyz+{d}/tiny.q {d}/shifted.xyz+{d}/tiny.q " + error_n1,
                "error {d}/tiny.xyz+{d}/tiny.q {d}/shifted.xyz+{d}/tiny.q " + error_n1 + " --overlap sum"),
        differs("error", "--images", error + " features --buckets 4", error + " features --buckets 4 --images {d}/img",
                "{d}/img/view01_below_difference.png"),
        differs("error", "--difference-gain", error + " features --buckets 4 --images {d}/img",
                error + " features --buckets 4 --images {d}/img --difference-gain 50", "{d}/img/view01_below_difference.png"),
        differs("error", "--threads", error + " features --buckets 4", error + " features --buckets 4 --threads 1"),
        differs("error", "--json", "error {fin} --views 1 --size 16 --strategy features --buckets 4",
                error + " features --buckets 4"),
        refused("error", "--difference-gain", error + " features --buckets 4 --difference-gain 50"),
        refused("error", "--overlap", error + " features --buckets 4 --overlap sum"),
    });

    // bench
    add(scene_rows("bench", bench_features));
    add({
        // The transfer function times the colour frames and gives the tf strategy its boundaries.
        differs("bench", "--tf", bench + " --strategies tf",
                "bench {fin} --tf {d}/paraview.json --views 1 --size 16 --render-size 16x16 --frames 1 --json --strategies tf"),
        differs("bench", "--field", bench_features, bench_features + " --field pressure"),
        differs("bench", "--field", bench_features, bench_features + " --field momentum"),
        differs("bench", "--strategies", bench_features, bench + " --strategies features,uniform-range --buckets 2"),
        differs("bench", "--buckets", bench_features, bench + " --strategies features --buckets 2,3"),
        differs("bench", "--targets", bench_features, bench + " --strategies features --targets 0.5"),
        differs("bench", "--tf-use", bench + " --strategies tf", bench + " --strategies tf --tf-use 0,2"),
        differs("bench", "--tolerances", bench + " --strategies local", bench + " --strategies local --tolerances 0.05"),
        differs("bench", "--linear-tolerance", bench + " --strategies features+linear --buckets 2",
                bench + " --strategies features+linear --buckets 2 --linear-tolerance 0.05"),
        differs("bench", "--linear-tolerance", bench + " --strategies features+isolated --buckets 2",
                bench + " --strategies features+isolated --buckets 2 --linear-tolerance 0.1"),
        refused("bench", "--linear-tolerance", bench + " --strategies local+isolated --linear-tolerance 0.05"),
        differs("bench", "--free-stream", bench_features, bench_features + " --free-stream 1.5"),
        differs("bench", "--views", bench_features, bench_features + " --views 2"),
        differs("bench", "--size", bench_features, bench_features + " --size 24"),
        differs("bench", "--render-size", bench_features, bench_features + " --render-size 24x16"),
        differs("bench", "--view", bench_features, bench_features + " --view 60,10"),
        differs("bench", "--frames", bench_features, bench_features + " --frames 2"),
        differs("bench", "--tetrahedra", bench_features, bench_features + " --tetrahedra"),
        differs("bench", "--no-skip-empty", bench_features, bench_features + " --no-skip-empty"),
        differs("bench", "--overlap", "bench {two} --views 1 --size 16 --render-size 16x16 --frames 1 --json --strategies uniform-range:1",
                "bench {two} --views 1 --size 16 --render-size 16x16 --frames 1 --json --strategies uniform-range:1 "
                "--overlap sum"),
        differs("bench", "--csv", bench_features, bench_features + " --csv {d}/b.csv", "{d}/b.csv"),
        differs("bench", "--plot", bench_features, bench_features + " --plot {d}/b.svg", "{d}/b.svg"),
        differs("bench", "--decimation-plot", bench_features, bench_features + " --decimation-plot {d}/d.svg", "{d}/d.svg"),
        differs("bench", "--markdown", bench_features, bench_features + " --markdown {d}/b.md", "{d}/b.md"),
        differs("bench", "--threads", bench_features, bench_features + " --threads 1"),
        differs("bench", "--json", "bench {fin} --tf {tf} --views 1 --size 16 --render-size 16x16 --frames 1 --strategies "
                                   "features --buckets 2 --markdown {d}/b.md",
                bench_features + " --markdown {d}/b.md"),
        // Accepted and ignored before issue 19:
        refused("bench", "--tolerances", bench_features + " --tolerances 0.05"),
        refused("bench", "--buckets", bench + " --strategies features:4,local:0.01 --buckets 2,3"),
        refused("bench", "--tf-use", bench_features + " --tf-use 0"),
        refused("bench", "--linear-tolerance", bench_features + " --linear-tolerance 0.05"),
        refused("bench", "--targets", bench_features + " --targets 0.5"),
        refused("bench", "--overlap", bench_features + " --overlap sum"),
        // The list in the message is bench's own (local, S+linear, S:P), not decimate's.
        refused("bench", "--strategies", bench + " --strategies nope", "tf, local, auto, auto-error; S+linear"),
    });

    // serve: a live server's options are the viewer's protocol tests'; here the refusals,
    // which come before it listens.
    add(scene_rows("serve", serve));
    add({
        refused("serve", "--tf", serve + " --tf {d}/missing.json", "{d}/missing.json"),
        refused("serve", "--field", serve + " --field nope", "nope"),
        refused("serve", "--opacity-unit", serve + " --tf {tf} --opacity-unit 2"),
        refused("serve", "--bind", serve + " --bind nonsense", "nonsense"),
        refused("serve", "--port", "serve {fin} --port 70000"),
        refused("serve", "--token", serve + " --token short"),
        refused("serve", "--budget", serve + " --budget fast"),
        refused("serve", "--still-after", serve + " --still-after soon"),
        refused("serve", "--max-clients", serve + " --max-clients 0"),
        refused("serve", "--wall", "serve {d}/tets.vtu --port 0 --wall k=1"),
        refused("serve", "--tetrahedra", "serve {d}/tets.vtu --port 0 --tetrahedra"),
        refused("serve", "--threads", serve + " --threads 0"),
        {"serve", "--json", Expect::listed, "", "", "", ""},
    });
    // Global parsing: an unknown command is named, with the list.
    t.push_back({"", "--help", Expect::refused, "", "nope", "", "unknown command 'nope'; the commands are: info, convert"});
    return t;
}

const std::vector<Row>& rows() {
    static const std::vector<Row> r = make_rows();
    return r;
}

/// Each PLOT3D tiny grid, a tetrahedral mesh, a closed surface, points, a grid with a cell
/// field, and a ParaView colour map.
class OptionFiles : public ::testing::Environment {
public:
    void SetUp() override {
        fs::create_directories(dir());
        std::string xyz, q;
        const auto put = [](std::string& s, auto v) { s.append(reinterpret_cast<const char*>(&v), sizeof v); };
        const int ni = 4, nj = 3, nk = 3, n = ni * nj * nk;
        for (std::string* s : {&xyz, &q}) put(*s, std::int32_t(ni)), put(*s, std::int32_t(nj)), put(*s, std::int32_t(nk));
        for (int axis = 0; axis < 3; ++axis)
            for (int k = 0; k < nk; ++k)
                for (int j = 0; j < nj; ++j)
                    for (int i = 0; i < ni; ++i) put(xyz, float(axis == 0 ? i + 0.2 * j : axis == 1 ? j + 0.1 * i : k));
        for (float h : {0.5f, 0.0f, 1e6f, 0.0f}) put(q, h);
        for (int c = 0; c < 5; ++c)
            for (int p = 0; p < n; ++p) put(q, c == 0 ? 1.0f + 0.05f * float(p) : c == 4 ? 2.5f + 0.01f * float(p) : 0.1f * float(c));
        write("tiny.xyz", xyz);
        std::string shifted = xyz;  // x + 1.5: the second block covers half of the first
        for (int p = 0; p < n; ++p) {
            float x;
            std::memcpy(&x, shifted.data() + 12 + 4 * p, 4);
            x += 1.5f;
            std::memcpy(shifted.data() + 12 + 4 * p, &x, 4);
        }
        write("shifted.xyz", shifted);
        write("tiny.q", q);
        write("cube.off", "OFF\n8 12 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
                          "3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n"
                          "3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n3 3 0 4\n3 3 4 7\n");
        write("points.csv", "x,y,z,density\n0,0,0,1\n1,0,0,2\n0,1,0,3\n0,0,1,4\n1,1,1,5\n1,1,1,6\n");
        write("cells.vtk", "# vtk DataFile Version 3.0\ncells\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 5 double\n"
                           "0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\nCELLS 2 10\n4 0 1 2 3\n4 1 2 3 4\nCELL_TYPES 2\n10\n10\n"
                           "CELL_DATA 2\nSCALARS density double 1\nLOOKUP_TABLE default\n1\n2\n");
        write("tf_cells.json", R"({"field": "density", "color": [{"value": 1, "rgb": [1, 0, 0]}, {"value": 2, "rgb": [0, 0, 1]}],
            "opacity": [{"value": 1, "alpha": 0.9}, {"value": 2, "alpha": 0.1}]})");
        write("tf_tiny.json", R"({"field": "density", "color": [{"value": 1, "rgb": [1, 0, 0]}, {"value": 3, "rgb": [0, 0, 1]}],
            "opacity": [{"value": 1, "alpha": 0.3}, {"value": 2, "alpha": 0.9}, {"value": 3, "alpha": 0.1}]})");
        write("paraview.json", R"([{"Name": "test", "RGBPoints": [0.2, 0, 0, 1, 2.0, 1, 1, 1, 5.0, 1, 0, 0],
            "Points": [0.2, 0.6, 0.5, 0, 1.0, 0.0, 0.5, 0, 5.0, 0.8, 0.5, 0]}])");
        const Outcome r = run("tetrahedralize " + expand("{d}/tiny.xyz+{d}/tiny.q {d}/tets.vtu"));
        ASSERT_EQ(r.code, 0) << r.err;
    }
    void TearDown() override { fs::remove_all(dir()); }
};
const auto* const files = ::testing::AddGlobalTestEnvironment(new OptionFiles);

class OptionTable : public ::testing::TestWithParam<Row> {};

TEST_P(OptionTable, ActsOrIsRefused) {
    const Row& row = GetParam();
#ifndef POLYVOL_HAVE_TETGEN
    // Surfaces and points are meshed by TetGen (refusals come before it runs).
    const bool tetgen = row.with.find("cube.off") != std::string::npos || row.with.find("points.csv") != std::string::npos ||
                        row.with.find("--points") != std::string::npos;
    if (row.expect == Expect::differs && tetgen) GTEST_SKIP() << "built without the TetGen helper";
#endif
    switch (row.expect) {
        case Expect::listed: SUCCEED() << row.option << " is tested in tests/test_viewer_protocol.cpp"; return;
        case Expect::prints: {
            const Outcome r = run_row(row.with, "");
            EXPECT_EQ(r.code, 0) << r.err;
            EXPECT_NE(r.out.find(row.message), std::string::npos) << r.out;
            return;
        }
        case Expect::refused: {
            const Outcome r = run_row(row.with, "");
            EXPECT_EQ(r.code, 2) << "stdout: " << r.out << "\nstderr: " << r.err;
            const std::string named = row.message.empty() ? row.option : expand(row.message);
            EXPECT_NE(r.err.find(named), std::string::npos) << "expected '" << named << "' in: " << r.err;
            EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
            return;
        }
        case Expect::differs: {
            const Outcome without = run_row(row.without, row.output);
            const Outcome with = run_row(row.with, row.output);
            EXPECT_NE(with.code, 3) << with.err;
            EXPECT_NE(with.code, 124) << "timed out";
            const bool same = without.code == with.code && without.out == with.out && without.err == with.err &&
                              without.file == with.file;
            EXPECT_FALSE(same) << row.option << " changed nothing: polyvol " << expand(row.with) << "\nexit " << with.code
                               << "\n" << with.out.substr(0, 2000) << with.err;
            return;
        }
    }
}

std::string row_name(const ::testing::TestParamInfo<Row>& param) {
    std::string name = (param.param.command.empty() ? std::string("polyvol") : param.param.command) + param.param.option;
    std::string out;
    for (char c : name) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
    return out + "_" + std::to_string(param.index);
}

INSTANTIATE_TEST_SUITE_P(Rows, OptionTable, ::testing::ValuesIn(rows()), row_name);

/// The long options `polyvol COMMAND --help` lists (CLI11's layout: an option starts its line).
std::set<std::string> help_options(const std::string& command) {
    const Outcome r = run(command + " --help");
    EXPECT_EQ(r.code, 0) << r.err;
    std::set<std::string> out;
    static const std::regex option(R"(^\s*(?:-[A-Za-z],)?(--[A-Za-z0-9][A-Za-z0-9-]*))");
    std::istringstream lines(r.out);
    for (std::string line; std::getline(lines, line);)
        if (std::smatch m; std::regex_search(line, m, option)) out.insert(m[1]);
    return out;
}

TEST(OptionTable, EveryOptionHasARow) {
    for (const std::string command : {"", "info", "convert", "tetrahedralize", "decimate", "render", "error", "bench", "serve"}) {
        const std::set<std::string> listed = help_options(command);
        std::set<std::string> covered;
        for (const Row& r : rows())
            if (r.command == command) covered.insert(r.option);
        EXPECT_GT(listed.size(), 2u) << "no options parsed from polyvol " << command << " --help";
        for (const std::string& o : listed)
            EXPECT_TRUE(covered.count(o)) << "polyvol " << command << " " << o
                                          << ": no row in tests/test_cli_options.cpp (it must act or be refused)";
        for (const std::string& o : covered)
            EXPECT_TRUE(listed.count(o)) << "polyvol " << command << " " << o << ": a row for an option --help does not list";
    }
}

}  // namespace
