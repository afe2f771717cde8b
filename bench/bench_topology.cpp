// SPDX-License-Identifier: MIT
// Building the face form and the vertex-neighbour lists of a generated tetrahedral mesh.
// Run: build/bench/bench_topology --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "polyvol/convert/tetrahedralize.hpp"
#include "polyvol/mesh/topology.hpp"

namespace {

/// n^3 points split 5 tetrahedra per hexahedron: n = 127 gives 10,001,880 tetrahedra.
void build_topology(benchmark::State& state) {
    const auto n = static_cast<polyvol::Index>(state.range(0));
    const polyvol::CellArrays cells = polyvol::block_tetrahedra({n, n, n});
    const double n_tets = double(cells.size());
    std::size_t bytes = 0, faces = 0;
    for (auto _ : state) {
        state.PauseTiming();
        polyvol::CellArrays copy = cells;
        state.ResumeTiming();
        polyvol::Topology t = polyvol::Topology::from_cells(n * n * n, std::move(copy));
        t.build_vertex_neighbours();
        bytes = t.bytes();
        faces = t.n_faces();
        benchmark::DoNotOptimize(t);
    }
    state.counters["tets"] = n_tets;
    state.counters["faces"] = double(faces);
    state.counters["bytes_per_tet"] = double(bytes) / n_tets;
    state.counters["tets_per_second"] =
        benchmark::Counter(n_tets * double(state.iterations()), benchmark::Counter::kIsRate);
}

/// Faces only, without the neighbour lists.
void build_faces(benchmark::State& state) {
    const auto n = static_cast<polyvol::Index>(state.range(0));
    const polyvol::CellArrays cells = polyvol::block_tetrahedra({n, n, n});
    for (auto _ : state) {
        state.PauseTiming();
        polyvol::CellArrays copy = cells;
        state.ResumeTiming();
        polyvol::Topology t = polyvol::Topology::from_cells(n * n * n, std::move(copy));
        benchmark::DoNotOptimize(t);
    }
    state.counters["tets_per_second"] = benchmark::Counter(
        double(cells.size()) * double(state.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(build_topology)->Arg(127)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(build_faces)->Arg(127)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
