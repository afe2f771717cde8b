// SPDX-License-Identifier: MIT
// Decimation speed: the blunt fin (curvilinear and split to tetrahedra) per strategy, and a
// 10-million-tetrahedron mesh. Timed: bucket_of + the rule + the face rule (a new Mask);
// the boundaries are computed once outside the loop (histogram_and_boundaries times that).
// Run from the build directory:
//   bench/bench_decimate --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// The blunt fin is read from POLYVOL_DATA_DIR (examples/data).
#include <cmath>
#include <memory>
#include <optional>

#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include "polyvol/convert/scene_io.hpp"
#include "polyvol/convert/tetrahedralize.hpp"
#include "polyvol/decimate.hpp"
#include "polyvol/render/transfer_function.hpp"

namespace {

using namespace polyvol;

struct BluntFin {
    Grid grid;       // curvilinear block (the rule uses its implicit neighbourhood)
    Grid tets;       // 5 tetrahedra a hexahedron, CSR neighbours
    std::vector<double> density;
    Histogram histogram;
    std::vector<double> tf_points;
};

const BluntFin* bluntfin(std::string& error) {
    static std::unique_ptr<BluntFin> data;
    static std::string failure;
    if (!data && failure.empty()) {
        try {
            const std::string dir = POLYVOL_DATA_DIR;
            const std::string spec[1] = {dir + "/bluntfinxyz.bin+" + dir + "/bluntfinq.bin"};
            Scene scene = load_scene(spec);
            auto d = std::make_unique<BluntFin>();
            d->grid = std::move(scene.grids()[0]);
            d->grid.topology.build_vertex_neighbours();  // for the local baseline only
            d->tets = split_to_tetrahedra(d->grid);
            d->tets.topology.build_vertex_neighbours();
            d->density = field_values(d->grid, "density");
            d->histogram = make_histogram(d->density);
            d->tf_points = control_point_values(read_transfer_function(dir + "/bluntfin_density_tf.json"));
            data = std::move(d);
        } catch (const std::exception& e) {
            failure = e.what();
        }
    }
    error = failure;
    return data.get();
}

enum Which { uniform_range, uniform_histogram, curvature, features, tf };
const char* names[] = {"uniform-range", "uniform-histogram", "curvature", "features", "tf"};

std::vector<double> boundaries_of(const BluntFin& b, int which, int n) {
    if (which == tf) return transfer_function_boundaries(b.tf_points);
    return strategy_boundaries(static_cast<Strategy>(which), b.histogram, n);
}

/// args: strategy, N, tetrahedra (0 = curvilinear block, 1 = split), threads
void bluntfin_decimate(benchmark::State& state) {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, std::size_t(state.range(3)));
    std::string error;
    const BluntFin* b = bluntfin(error);
    if (!b) {
        state.SkipWithError(error.c_str());
        return;
    }
    const int which = int(state.range(0));
    const bool on_tets = state.range(2) != 0;
    const Grid& g = on_tets ? b->tets : b->grid;
    const auto bounds = boundaries_of(*b, which, int(state.range(1)));
    DecimateOptions o;
    if (!on_tets) o.block_dims = g.dims;
    Mask m;
    for (auto _ : state) {
        m = decimate(g.topology, b->density, bounds, o);
        benchmark::DoNotOptimize(m.face_active.data());
    }
    state.SetLabel(std::string(names[which]) + (on_tets ? " tets" : " hex") + " threads " +
                   std::to_string(state.range(3)));
    state.counters["decimation"] = m.decimation();
    state.counters["boundaries"] = double(bounds.size());
    state.counters["faces"] = double(m.n_faces());
}

void bluntfin_args(benchmark::internal::Benchmark* bm) {
    for (int tets = 0; tets <= 1; ++tets) {
        for (int which = uniform_range; which <= features; ++which) bm->Args({which, 8, tets, 2});
        bm->Args({tf, 0, tets, 2});
    }
    bm->Args({features, 8, 0, 1});
    bm->Args({features, 8, 1, 1});
}
BENCHMARK(bluntfin_decimate)->Apply(bluntfin_args)->Unit(benchmark::kMillisecond)->UseRealTime();

void bluntfin_local(benchmark::State& state) {
    std::string error;
    const BluntFin* b = bluntfin(error);
    if (!b) {
        state.SkipWithError(error.c_str());
        return;
    }
    const Grid& g = b->grid;
    LocalOptions o;
    o.tolerance = 0.01;
    Mask m;
    for (auto _ : state) {
        m = decimate_local(g.topology, g.positions, b->density, o);
        benchmark::DoNotOptimize(m.face_active.data());
    }
    state.counters["decimation"] = m.decimation();
}
BENCHMARK(bluntfin_local)->Unit(benchmark::kMillisecond)->UseRealTime();

void bluntfin_histogram_and_boundaries(benchmark::State& state) {
    std::string error;
    const BluntFin* b = bluntfin(error);
    if (!b) {
        state.SkipWithError(error.c_str());
        return;
    }
    const auto which = static_cast<Strategy>(state.range(0));
    for (auto _ : state) {
        const Histogram h = make_histogram(b->density);
        auto bounds = strategy_boundaries(which, h, 8);
        benchmark::DoNotOptimize(bounds.data());
    }
    state.SetLabel(names[state.range(0)]);
}
BENCHMARK(bluntfin_histogram_and_boundaries)->DenseRange(0, 3)->Unit(benchmark::kMillisecond)->UseRealTime();

/// 127^3 points, 5 tetrahedra a hexahedron: 10,001,880 tetrahedra; a smooth field.
struct BigMesh {
    Topology topology;
    std::vector<double> values;
};

const BigMesh& big_mesh() {
    static std::unique_ptr<BigMesh> mesh;
    if (!mesh) {
        constexpr Index n = 127;
        mesh = std::make_unique<BigMesh>();
        mesh->topology = Topology::from_cells(n * n * n, block_tetrahedra({n, n, n}));
        mesh->topology.build_vertex_neighbours();
        mesh->values.resize(std::size_t(n) * n * n);
        for (Index k = 0; k < n; ++k)
            for (Index j = 0; j < n; ++j)
                for (Index i = 0; i < n; ++i)
                    mesh->values[i + n * (j + n * k)] =
                        std::sin(i * 0.05) * std::cos(j * 0.04) + 0.5 * std::sin(k * 0.03 + i * 0.01);
    }
    return *mesh;
}

/// args: uniform-range bucket count, threads
void tetrahedra_10m_decimate(benchmark::State& state) {
    tbb::global_control threads(tbb::global_control::max_allowed_parallelism, std::size_t(state.range(1)));
    const BigMesh& m = big_mesh();
    const auto r = value_range(m.values);
    const auto bounds = uniform_range_boundaries(r->min, r->max, int(state.range(0)));
    Mask mask;
    for (auto _ : state) {
        mask = decimate(m.topology, m.values, bounds);
        benchmark::DoNotOptimize(mask.face_active.data());
    }
    state.counters["tets"] = double(m.topology.n_cells());
    state.counters["faces"] = double(mask.n_faces());
    state.counters["decimation"] = mask.decimation();
}
BENCHMARK(tetrahedra_10m_decimate)->Args({16, 2})->Args({16, 1})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

}  // namespace

BENCHMARK_MAIN();
