# SPDX-License-Identifier: MIT
include(GoogleTest)

# One executable per concern; every TEST becomes its own CTest case.
function(polyvol_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main polyvol_warnings ${POLYVOL_TEST_LIBS})
  target_compile_definitions(${name} PRIVATE
    POLYVOL_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/data"
    POLYVOL_CLI="$<TARGET_FILE:polyvol>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

set(POLYVOL_TEST_LIBS polyvol::mesh)
polyvol_add_test(test_mesh_topology test_mesh_topology.cpp)
polyvol_add_test(test_mesh_properties test_mesh_properties.cpp)

set(POLYVOL_TEST_LIBS polyvol::mesh polyvol::convert)
polyvol_add_test(test_curvilinear test_curvilinear.cpp)
polyvol_add_test(test_plot3d test_plot3d.cpp)
polyvol_add_test(test_tetrahedralize test_tetrahedralize.cpp)

# The command line, end to end (runs the built polyvol binary).
set(POLYVOL_TEST_LIBS nlohmann_json::nlohmann_json)
polyvol_add_test(test_cli test_cli.cpp)
add_dependencies(test_cli polyvol)
