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

# Decimation (histograms, bucket strategies, the rule, target rates, the local baseline).
set(POLYVOL_TEST_LIBS polyvol::mesh polyvol::convert polyvol::decimate TBB::tbb)
polyvol_add_test(test_decimate_histogram test_decimate_histogram.cpp)
polyvol_add_test(test_decimate_strategies test_decimate_strategies.cpp)
polyvol_add_test(test_decimate_mask test_decimate_mask.cpp)
polyvol_add_test(test_decimate_target test_decimate_target.cpp)
polyvol_add_test(test_decimate_baseline test_decimate_baseline.cpp)

# The renderer (render/): one executable per concern; render_reference.cpp is the slow
# independent ray marcher the fast renderer is held to.
set(POLYVOL_TEST_LIBS polyvol::mesh polyvol::convert polyvol::render)
polyvol_add_test(test_render_reference test_render_reference.cpp render_reference.cpp)
polyvol_add_test(test_render_integration test_render_integration.cpp render_reference.cpp)
polyvol_add_test(test_render_transfer_function test_render_transfer_function.cpp)
polyvol_add_test(test_render_camera test_render_camera.cpp)
set(POLYVOL_TEST_LIBS polyvol::mesh polyvol::convert polyvol::decimate nlohmann_json::nlohmann_json)
polyvol_add_test(test_decimate_cli test_decimate_cli.cpp)
add_dependencies(test_decimate_cli polyvol)

# The renderer, continued (each block sets its own libraries: others append here too).
set(POLYVOL_TEST_LIBS polyvol::mesh polyvol::convert polyvol::render TBB::tbb)
polyvol_add_test(test_render_raster test_render_raster.cpp render_reference.cpp)
set(POLYVOL_TEST_LIBS polyvol::mesh polyvol::convert polyvol::render)
polyvol_add_test(test_render_overlap test_render_overlap.cpp render_reference.cpp)
polyvol_add_test(test_render_xray test_render_xray.cpp render_reference.cpp)

# Mesh file formats (convert/): one executable per format, the pairwise round trip, the CLI.
set(POLYVOL_TEST_LIBS polyvol::mesh polyvol::convert)
polyvol_add_test(test_format_polydata test_format_polydata.cpp)
polyvol_add_test(test_format_vtk_legacy test_format_vtk_legacy.cpp)
polyvol_add_test(test_format_vtk_xml test_format_vtk_xml.cpp)
target_link_libraries(test_format_vtk_xml PRIVATE ZLIB::ZLIB)
polyvol_add_test(test_format_gmsh test_format_gmsh.cpp)
polyvol_add_test(test_format_tetgen test_format_tetgen.cpp)
polyvol_add_test(test_format_off test_format_off.cpp)
polyvol_add_test(test_format_medit test_format_medit.cpp)
polyvol_add_test(test_format_roundtrip test_format_roundtrip.cpp)
set(POLYVOL_TEST_LIBS polyvol::mesh polyvol::convert nlohmann_json::nlohmann_json)
polyvol_add_test(test_format_convert_cli test_format_convert_cli.cpp)
add_dependencies(test_format_convert_cli polyvol)
set(POLYVOL_TEST_LIBS nlohmann_json::nlohmann_json)
polyvol_add_test(test_render_cli test_render_cli.cpp)
add_dependencies(test_render_cli polyvol)

# TetGen through its helper, 6-per-hexahedron splits, surfaces (tetgen/tetrahedralize engineer).
set(POLYVOL_TEST_LIBS polyvol::mesh polyvol::convert)
if(TARGET polyvol-tetgen)
  polyvol_add_test(test_tetgen test_tetgen.cpp)
  target_compile_definitions(test_tetgen PRIVATE POLYVOL_TETGEN_HELPER="$<TARGET_FILE:polyvol-tetgen>")
  add_dependencies(test_tetgen polyvol-tetgen)
endif()
polyvol_add_test(test_tetrahedralize6 test_tetrahedralize6.cpp)
polyvol_add_test(test_surface_io test_surface_io.cpp)
set(POLYVOL_TEST_LIBS nlohmann_json::nlohmann_json)
polyvol_add_test(test_tetrahedralize_cli test_tetrahedralize_cli.cpp)
add_dependencies(test_tetrahedralize_cli polyvol)
if(TARGET polyvol-tetgen)
  add_dependencies(test_tetrahedralize_cli polyvol-tetgen)
  target_compile_definitions(test_tetrahedralize_cli PRIVATE POLYVOL_HAVE_TETGEN=1)
endif()
