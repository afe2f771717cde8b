// SPDX-License-Identifier: MIT
// The pipeline's levels on the tetrahedral blunt fin (187,395 tetrahedra, CSR neighbours):
// what a front end pays for the first level of a scene (field values, histogram, neighbour
// lists, the rule), for each level after it (the rule alone), and for switching between two
// computed levels (a copy of the masks into the renderer). Counter neighbour_builds: lists
// built by the preparation, which later levels do not add to.
// Run from the build directory:
//   bench/bench_pipeline --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "polyvol/pipeline.hpp"

namespace {

namespace pl = polyvol::pipeline;

pl::SceneRequest fin_tets() {
    const std::string dir = POLYVOL_DATA_DIR;
    pl::SceneRequest r;
    r.specs = {dir + "/bluntfinxyz.bin+" + dir + "/bluntfinq.bin"};
    r.tetrahedra = true;
    return r;
}

pl::LevelRequest features(int n) {
    pl::LevelRequest r;
    r.strategy = "features";
    r.buckets = n;
    return r;
}

const polyvol::Scene& scene() {
    static const polyvol::Scene s = pl::load_grids(fin_tets());
    return s;
}

/// A fresh session (its scene copied, without lists) and its first level.
void BM_FirstLevel(benchmark::State& state) {
    std::size_t builds = 0;
    for (auto _ : state) {
        state.PauseTiming();
        polyvol::Scene copy = scene();
        for (polyvol::Grid& g : copy.grids()) g.topology.drop_vertex_neighbours();
        pl::Session s(std::move(copy), {});
        state.ResumeTiming();
        benchmark::DoNotOptimize(s.decimate(features(4)));
        builds = s.decimation().neighbour_builds();
    }
    state.counters["neighbour_builds"] = static_cast<double>(builds);
}
BENCHMARK(BM_FirstLevel)->Unit(benchmark::kMillisecond);

/// Each level after the first, alternating N = 4 and N = 8 so no two in a row are equal.
void BM_NextLevel(benchmark::State& state) {
    pl::Session s(pl::load_grids(fin_tets()), {});
    s.decimate(features(4));
    int i = 0;
    for (auto _ : state) benchmark::DoNotOptimize(s.decimate(features(++i % 2 ? 8 : 4)));
    state.counters["neighbour_builds"] = static_cast<double>(s.decimation().neighbour_builds());
}
BENCHMARK(BM_NextLevel)->Unit(benchmark::kMillisecond);

/// Switching the renderer between two computed levels.
void BM_SwitchLevel(benchmark::State& state) {
    pl::Session s(pl::load_grids(fin_tets()), {});
    const pl::Level a = s.decimate(features(4));
    const pl::Level b = s.decimate(features(8));
    s.renderer();
    int i = 0;
    for (auto _ : state) s.show(++i % 2 ? a : b);
}
BENCHMARK(BM_SwitchLevel)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
