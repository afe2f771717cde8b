# SPDX-License-Identifier: MIT
add_executable(bench_topology bench_topology.cpp)
target_link_libraries(bench_topology PRIVATE polyvol::mesh polyvol::convert benchmark::benchmark polyvol_warnings)

add_executable(bench_decimate bench_decimate.cpp)
target_link_libraries(bench_decimate PRIVATE polyvol::mesh polyvol::convert polyvol::decimate polyvol::render
                                             TBB::tbb benchmark::benchmark polyvol_warnings)
target_compile_definitions(bench_decimate PRIVATE POLYVOL_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/data")

add_executable(bench_render bench_render.cpp)
target_link_libraries(bench_render PRIVATE polyvol::mesh polyvol::convert polyvol::decimate polyvol::render
                                           benchmark::benchmark polyvol_warnings)
target_compile_definitions(bench_render PRIVATE POLYVOL_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/data")

add_executable(bench_pipeline bench_pipeline.cpp)
target_link_libraries(bench_pipeline PRIVATE polyvol::pipeline benchmark::benchmark polyvol_warnings)
target_compile_definitions(bench_pipeline PRIVATE POLYVOL_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/data")

# The web viewer end to end (camera message to frame received), not a Google Benchmark.
add_executable(bench_viewer bench_viewer.cpp)
target_link_libraries(bench_viewer PRIVATE polyvol::viewer nlohmann_json::nlohmann_json polyvol_warnings)

# The OpenFOAM reader alone, one read per process (bench/openfoam_compare.py times it).
add_executable(bench_openfoam_read bench_openfoam_read.cpp)
target_link_libraries(bench_openfoam_read PRIVATE polyvol::convert polyvol_warnings)
