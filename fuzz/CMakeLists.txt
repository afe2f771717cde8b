# SPDX-License-Identifier: MIT
# libFuzzer targets, one per reader (POLYVOL_BUILD_FUZZ, clang only). The whole project is
# compiled with -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt), so
# the readers' code is coverage-instrumented; each target links the fuzzer's main.
# fuzz/run.sh builds them in build-fuzz and runs each on its corpus (fuzz/corpus/<name>/).
set(polyvol_fuzz_targets
  plot3d_grid plot3d_q plot3d_function vtk_legacy vtk_xml gmsh tetgen medit off surface
  csv_points node_points transfer_function)
foreach(name IN LISTS polyvol_fuzz_targets)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE polyvol::mesh polyvol::convert polyvol_warnings)
endforeach()
target_link_libraries(fuzz_transfer_function PRIVATE polyvol::render)
