# SPDX-License-Identifier: MIT
add_executable(bench_topology bench_topology.cpp)
target_link_libraries(bench_topology PRIVATE polyvol::mesh polyvol::convert benchmark::benchmark polyvol_warnings)
