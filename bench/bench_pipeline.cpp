// SPDX-License-Identifier: MIT
// The pipeline's levels on the tetrahedral blunt fin (187,395 tetrahedra, CSR neighbours):
// what a front end pays for the first level of a scene (field values, histogram, neighbour
// lists, the rule), for each level after it (the rule alone), and for switching between two
// computed levels (a copy of the masks into the renderer). Counter neighbour_builds: lists
// built by the preparation, which later levels do not add to.
// Run from the build directory:
//   bench/bench_pipeline --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <cmath>

#include <benchmark/benchmark.h>

#include "polyvol/convert/tetrahedralize.hpp"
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

/// A block of n^3 points split 5 tetrahedra a hexahedron (n = 60: 1,026,895; n = 127:
/// 10,001,880) with a smooth density.
polyvol::Scene tetrahedral_block(polyvol::Index n) {
    std::vector<glm::dvec3> positions;
    std::vector<double> density;
    for (polyvol::Index k = 0; k < n; ++k)
        for (polyvol::Index j = 0; j < n; ++j)
            for (polyvol::Index i = 0; i < n; ++i) {
                positions.emplace_back(i, j, k);
                density.push_back(std::sin(i * 0.05) * std::cos(j * 0.04) + 0.5 * std::sin(k * 0.03 + i * 0.01));
            }
    polyvol::Grid g("block", std::move(positions), polyvol::block_tetrahedra({n, n, n}));
    g.vertex_properties.add("density", std::move(density));
    polyvol::Scene scene;
    scene.add(std::move(g));
    return scene;
}

/// At scale, args: points a side. The first level of a session (values, histogram, lists,
/// rule) and each level after it (uniform-range N = 16 and 17 alternating), in one run.
void BM_BlockFirstLevel(benchmark::State& state) {
    const polyvol::Scene block = tetrahedral_block(static_cast<polyvol::Index>(state.range(0)));
    pl::LevelRequest r;
    r.strategy = "uniform-range";
    r.buckets = 16;
    for (auto _ : state) {
        state.PauseTiming();
        pl::Session s(polyvol::Scene(block), {});
        state.ResumeTiming();
        benchmark::DoNotOptimize(s.decimate(r));
    }
    state.counters["tets"] = static_cast<double>(block.grids()[0].topology.n_cells());
}
BENCHMARK(BM_BlockFirstLevel)->Arg(60)->Arg(127)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

void BM_BlockNextLevel(benchmark::State& state) {
    pl::Session s(tetrahedral_block(static_cast<polyvol::Index>(state.range(0))), {});
    pl::LevelRequest r;
    r.strategy = "uniform-range";
    r.buckets = 16;
    s.decimate(r);
    int i = 0;
    for (auto _ : state) {
        r.buckets = ++i % 2 ? 17 : 16;
        benchmark::DoNotOptimize(s.decimate(r));
    }
    state.counters["neighbour_builds"] = static_cast<double>(s.decimation().neighbour_builds());
    state.counters["tets"] = static_cast<double>(s.scene().grids()[0].topology.n_cells());
}
BENCHMARK(BM_BlockNextLevel)->Arg(60)->Arg(127)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
