// SPDX-License-Identifier: MIT
// Frame time of the renderer on the blunt fin at 500 x 500: hexahedral faces, the 187,395
// tetrahedra split, x-ray, and decimated by the transfer-function strategy (the paper's
// Table 2 setting). Run with --benchmark_repetitions=5 for medians.
#include <cstdio>
#include <memory>
#include <span>

#include <benchmark/benchmark.h>

#include "polyvol/convert/scene_io.hpp"
#include "polyvol/convert/tetrahedralize.hpp"
#include "polyvol/decimate.hpp"
#include "polyvol/render.hpp"

using namespace polyvol;

namespace {

const std::string data_dir = POLYVOL_DATA_DIR;

const Scene& bluntfin(bool tets) {
    static std::unique_ptr<Scene> hex, tet;
    auto& s = tets ? tet : hex;
    if (!s) {
        const std::string spec = data_dir + "/bluntfinxyz.bin+" + data_dir + "/bluntfinq.bin";
        Scene loaded = load_scene(std::span<const std::string>(&spec, 1));
        s = std::make_unique<Scene>();
        s->add(tets ? split_to_tetrahedra(loaded.grids()[0]) : std::move(loaded.grids()[0]));
        // Decimating tetrahedra needs the neighbour lists (blocks use their implicit 26).
        if (tets) s->grids()[0].topology.build_vertex_neighbours();
    }
    return *s;
}

const TransferFunction& bluntfin_tf() {
    static const TransferFunction tf = read_transfer_function(data_dir + "/bluntfin_density_tf.json");
    return tf;
}

void report(benchmark::State& state, const FrameStats& st) {
    state.counters["faces"] = static_cast<double>(st.faces);
    state.counters["faces_drawn"] = static_cast<double>(st.faces_drawn);
    state.counters["culled_inactive"] = static_cast<double>(st.culled_inactive);
    state.counters["culled_no_pixel"] = static_cast<double>(st.culled_no_pixel);
    state.counters["culled_outside"] = static_cast<double>(st.culled_outside);
    state.counters["fragments"] = static_cast<double>(st.fragments);
    state.counters["segments"] = static_cast<double>(st.segments);
    state.counters["segments_transparent"] = static_cast<double>(st.segments_transparent);
    state.counters["rays_terminated"] = static_cast<double>(st.rays_terminated);
}

/// args: tetrahedra (0/1), decimated (0/1), x-ray ramps (0: colour; 2: the error metric's
/// below and above free stream pair, in one pass)
void BM_RenderBluntFin(benchmark::State& state) {
    const bool tets = state.range(0) != 0, decimated = state.range(1) != 0;
    const auto n_ramps = static_cast<std::size_t>(state.range(2));
    const bool xray = n_ramps > 0;
    const Scene& scene = bluntfin(tets);
    Renderer r(scene, {});
    if (decimated) {
        const auto masks = decimate(scene, "density", transfer_function_boundaries(control_point_values(bluntfin_tf())));
        r.set_face_active(0, masks[0].face_active);
        state.counters["decimation"] = decimation(masks);
    }
    const Camera cam = orbit_camera(scene.grids()[0].bounds(), 30, 20, 1.0, 500, 500);
    Image im;
    const XrayRamp ramps[2] = {{1.0, 5.0}, {0.19, 1.0}};
    XrayImage x[2];
    FrameStats st;
    for (auto _ : state) {
        st = xray ? r.render_xray(cam, std::span<const XrayRamp>(ramps, n_ramps), {}, std::span<XrayImage>(x, n_ramps))
                  : r.render(cam, bluntfin_tf(), {}, im);
        benchmark::DoNotOptimize(im.rgba.data());
    }
    report(state, st);
}

/// The auto judge's setting: the error metric's first 8 views at 96 x 96, both ramps, a
/// decimated mask (features, 4 boundaries). args: tetrahedra (0/1), way (0: each view
/// rendered, render_xray; 1: from kept views, render_kept_xray; 2: keep_views alone).
void BM_JudgeViewsBluntFin(benchmark::State& state) {
    const bool tets = state.range(0) != 0;
    const int way = static_cast<int>(state.range(1));
    const Scene& scene = bluntfin(tets);
    Renderer r(scene, {});
    std::vector<Camera> cams;
    for (const glm::dvec3& d : hemisphere_view_directions()) cams.push_back(error_view_camera(scene.grid_bounds(), d, 96));
    cams.resize(8);
    const XrayRamp ramps[2] = {{1.0, 5.0}, {1.0, 0.19}};
    XrayImage x[2];
    const auto masks = decimate(scene, "density", feature_boundaries(make_histogram(scene, "density"), 4));
    if (way == 1) r.keep_views(cams, std::size_t{1} << 30);
    r.set_face_active(0, masks[0].face_active);
    std::size_t fragments = 0;
    for (auto _ : state) {
        fragments = 0;
        if (way == 2) {
            benchmark::DoNotOptimize(r.keep_views(cams, std::size_t{1} << 30));
            continue;
        }
        for (std::size_t v = 0; v < cams.size(); ++v)
            fragments += (way == 1 ? r.render_kept_xray(v, ramps, {}, x) : r.render_xray(cams[v], ramps, {}, x)).fragments;
        benchmark::DoNotOptimize(x[0].value.data());
    }
    state.counters["fragments"] = static_cast<double>(fragments);
    state.counters["kept_bytes"] = static_cast<double>(r.kept_view_bytes());
}

}  // namespace

BENCHMARK(BM_JudgeViewsBluntFin)
    ->ArgNames({"tets", "way"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Args({1, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinWarmUpTime(0.2);

BENCHMARK(BM_RenderBluntFin)
    ->ArgNames({"tets", "decimated", "xray"})
    ->Args({0, 0, 0})
    ->Args({1, 0, 0})
    ->Args({0, 1, 0})
    ->Args({1, 1, 0})
    ->Args({0, 0, 1})
    ->Args({0, 0, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinWarmUpTime(0.2);

BENCHMARK_MAIN();
