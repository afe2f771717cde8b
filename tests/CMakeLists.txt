# SPDX-License-Identifier: MIT
include(GoogleTest)

# polyvol_add_test(NAME SOURCES... [LIBS libs...] [CLI])
# One executable per concern; every TEST becomes its own CTest case. CLI tests run the
# built polyvol binary (POLYVOL_CLI) and so depend on it.
function(polyvol_add_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "CLI" "" "LIBS")
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE GTest::gtest_main polyvol_warnings ${arg_LIBS})
  target_compile_definitions(${name} PRIVATE
    POLYVOL_DATA_DIR="${PROJECT_SOURCE_DIR}/examples/data"
    POLYVOL_CLI="$<TARGET_FILE:polyvol>")
  if(arg_CLI)
    add_dependencies(${name} polyvol)
    target_link_libraries(${name} PRIVATE nlohmann_json::nlohmann_json)
  endif()
  if(POLYVOL_SANITIZE)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT
                         "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

set(mesh polyvol::mesh)
set(convert polyvol::mesh polyvol::convert)

# The mesh kernel.
polyvol_add_test(test_mesh_topology test_mesh_topology.cpp LIBS ${mesh})
polyvol_add_test(test_mesh_topology_parallel test_mesh_topology_parallel.cpp LIBS ${mesh} TBB::tbb)
polyvol_add_test(test_mesh_properties test_mesh_properties.cpp LIBS ${mesh})
polyvol_add_test(test_curvilinear test_curvilinear.cpp LIBS ${mesh})
polyvol_add_test(test_stress_mesh test_stress_mesh.cpp LIBS ${mesh})

# Files in and out (convert/): PLOT3D, one executable per mesh format, the pairwise round
# trip, tetrahedral splits, surfaces, TetGen through its helper.
polyvol_add_test(test_plot3d test_plot3d.cpp LIBS ${convert})
polyvol_add_test(test_tetrahedralize test_tetrahedralize.cpp LIBS ${convert})
polyvol_add_test(test_tetrahedralize6 test_tetrahedralize6.cpp LIBS ${convert})
polyvol_add_test(test_surface_io test_surface_io.cpp LIBS ${convert})
polyvol_add_test(test_format_polydata test_format_polydata.cpp LIBS ${convert})
polyvol_add_test(test_format_vtk_legacy test_format_vtk_legacy.cpp LIBS ${convert})
polyvol_add_test(test_format_vtk_xml test_format_vtk_xml.cpp LIBS ${convert} ZLIB::ZLIB)
polyvol_add_test(test_format_gmsh test_format_gmsh.cpp LIBS ${convert})
polyvol_add_test(test_format_tetgen test_format_tetgen.cpp LIBS ${convert})
polyvol_add_test(test_format_off test_format_off.cpp LIBS ${convert})
polyvol_add_test(test_format_medit test_format_medit.cpp LIBS ${convert})
polyvol_add_test(test_format_openfoam test_format_openfoam.cpp LIBS ${convert})
target_compile_definitions(test_format_openfoam PRIVATE POLYVOL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
polyvol_add_test(test_format_roundtrip test_format_roundtrip.cpp LIBS ${convert})
polyvol_add_test(test_format_mesh_data test_format_mesh_data.cpp LIBS ${convert})
# Files from the wild (boundary cells beside the volume, linear cells listing quadratic
# points): hand-written fixtures in tests/data.
polyvol_add_test(test_format_set_aside test_format_set_aside.cpp LIBS ${convert})
target_compile_definitions(test_format_set_aside PRIVATE POLYVOL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
# Arrays of every shape and FieldData through VTK files VTK 9.1 wrote (tests/data/make_vtk_fidelity.py).
polyvol_add_test(test_format_vtk_fidelity test_format_vtk_fidelity.cpp LIBS ${convert})
target_compile_definitions(test_format_vtk_fidelity PRIVATE POLYVOL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

# CGNS and Exodus II: fixtures from the formats' own tools (cgns-convert, ncgen) and libraries.
polyvol_add_test(test_format_cgns test_format_cgns.cpp LIBS ${convert} ${CGNS_LIBRARY} CLI)
polyvol_add_test(test_format_exodus test_format_exodus.cpp LIBS ${convert} CLI)
foreach(t test_format_cgns test_format_exodus)
  target_include_directories(${t} SYSTEM PRIVATE ${CGNS_INCLUDE_DIR})
  target_compile_definitions(${t} PRIVATE POLYVOL_TESTS_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
endforeach()
if(TARGET polyvol-tetgen)
  polyvol_add_test(test_tetgen test_tetgen.cpp LIBS ${convert})
  target_compile_definitions(test_tetgen PRIVATE POLYVOL_TETGEN_HELPER="$<TARGET_FILE:polyvol-tetgen>")
  add_dependencies(test_tetgen polyvol-tetgen)
endif()

# Decimation: histograms, bucket strategies, the rule, target rates, the local baseline.
set(decimate ${convert} polyvol::decimate TBB::tbb)
polyvol_add_test(test_decimate_histogram test_decimate_histogram.cpp LIBS ${decimate})
polyvol_add_test(test_decimate_strategies test_decimate_strategies.cpp LIBS ${decimate})
polyvol_add_test(test_decimate_mask test_decimate_mask.cpp LIBS ${decimate})
polyvol_add_test(test_decimate_target test_decimate_target.cpp LIBS ${decimate})
polyvol_add_test(test_decimate_baseline test_decimate_baseline.cpp LIBS ${decimate})
polyvol_add_test(test_stress_decimate test_stress_decimate.cpp LIBS ${decimate})

# The renderer; render_reference.cpp is the slow independent ray marcher it is held to.
set(render ${convert} polyvol::render TBB::tbb)
# (with decimate: empty-space skipping over a decimation mask)
polyvol_add_test(test_render_reference test_render_reference.cpp render_reference.cpp LIBS ${render} polyvol::decimate)
polyvol_add_test(test_render_integration test_render_integration.cpp render_reference.cpp LIBS ${render})
polyvol_add_test(test_render_polyhedra test_render_polyhedra.cpp render_reference.cpp LIBS ${render} polyvol::decimate
                 polyvol::convert)
target_compile_definitions(test_render_polyhedra PRIVATE POLYVOL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
polyvol_add_test(test_render_transfer_function test_render_transfer_function.cpp LIBS ${render})
polyvol_add_test(test_render_camera test_render_camera.cpp LIBS ${render})
polyvol_add_test(test_render_raster test_render_raster.cpp render_reference.cpp LIBS ${render})
polyvol_add_test(test_render_overlap test_render_overlap.cpp render_reference.cpp LIBS ${render})
polyvol_add_test(test_render_xray test_render_xray.cpp render_reference.cpp LIBS ${render})
# Triangle set-ups kept for the frame, or made again tile by tile: the same bits.
polyvol_add_test(test_render_tile_setup test_render_tile_setup.cpp LIBS ${render} polyvol::decimate)
polyvol_add_test(test_render_pixel_lanes test_render_pixel_lanes.cpp LIBS ${render} polyvol::decimate)
polyvol_add_test(test_render_kept_views test_render_kept_views.cpp LIBS ${render} polyvol::decimate)
polyvol_add_test(test_render_footprint test_render_footprint.cpp LIBS ${render} polyvol::decimate)
# The paper's image-based error metric (section 4).
polyvol_add_test(test_metric_xray_error test_metric_xray_error.cpp render_reference.cpp LIBS ${render} polyvol::decimate)
# The CLI's line plots (for `polyvol bench`), from their sources; PNG::PNG reads the PNG back.
polyvol_add_test(test_plot test_plot.cpp ../cli/line_plot.cpp ../cli/plot_canvas.cpp LIBS ${render} polyvol::convert PNG::PNG)
target_include_directories(test_plot PRIVATE ${PROJECT_SOURCE_DIR}/cli)
# Issue #7's numerical stress suite: degenerate meshes, scales, rays, fields, cameras.
polyvol_add_test(test_stress_render test_stress_render.cpp render_reference.cpp LIBS ${render})
if(POLYVOL_SANITIZE)
  target_compile_definitions(test_stress_render PRIVATE POLYVOL_TEST_SANITIZED=1)  # smaller big cases
endif()

# The pipeline library (what every front end calls), without the command line.
polyvol_add_test(test_pipeline test_pipeline.cpp LIBS polyvol::pipeline)
polyvol_add_test(test_pipeline_budget test_pipeline_budget.cpp LIBS polyvol::pipeline)
polyvol_add_test(test_pipeline_auto test_pipeline_auto.cpp LIBS polyvol::pipeline)

# The web viewer: its protocol through a WebSocket client, and the page in a real browser.
polyvol_add_test(test_viewer_protocol test_viewer_protocol.cpp LIBS polyvol::viewer nlohmann_json::nlohmann_json)
# POLYVOL_BROWSER_TESTS (on in scripts/dev.sh) requires Chromium, ChromeDriver and Selenium;
# without it the browser test is left out and CMake says so.
option(POLYVOL_BROWSER_TESTS "Run the viewer's test in headless Chromium (needs chromium, chromium-driver, python3-selenium, python3-pil)" OFF)
if(POLYVOL_BROWSER_TESTS)
  find_program(POLYVOL_CHROMIUM chromium REQUIRED)
  find_program(POLYVOL_CHROMEDRIVER chromedriver REQUIRED)
  find_program(POLYVOL_DEBIAN_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
  execute_process(COMMAND ${POLYVOL_DEBIAN_PYTHON} -c "import selenium, PIL, numpy" RESULT_VARIABLE have_selenium)
  if(NOT have_selenium EQUAL 0)
    message(FATAL_ERROR "POLYVOL_BROWSER_TESTS needs python3-selenium, python3-pil and python3-numpy for ${POLYVOL_DEBIAN_PYTHON}")
  endif()
  add_test(NAME viewer_in_browser
           COMMAND ${POLYVOL_DEBIAN_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/browser/test_viewer.py
                   --polyvol $<TARGET_FILE:polyvol> --data ${PROJECT_SOURCE_DIR}/examples/data
                   --out ${CMAKE_BINARY_DIR}/browser --chromium ${POLYVOL_CHROMIUM} --chromedriver ${POLYVOL_CHROMEDRIVER})
  set_tests_properties(viewer_in_browser PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
else()
  message(STATUS "polyvol: the viewer's browser test is off (-DPOLYVOL_BROWSER_TESTS=ON runs it)")
endif()

# The command line, end to end.
polyvol_add_test(test_cli test_cli.cpp CLI)
polyvol_add_test(test_info_labels_cli test_info_labels_cli.cpp CLI)
target_compile_definitions(test_info_labels_cli PRIVATE POLYVOL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
polyvol_add_test(test_plot3d_fields_cli test_plot3d_fields_cli.cpp LIBS ${convert} CLI)
polyvol_add_test(test_format_convert_cli test_format_convert_cli.cpp LIBS ${convert} CLI)
polyvol_add_test(test_format_openfoam_cli test_format_openfoam_cli.cpp LIBS ${convert} CLI)
target_compile_definitions(test_format_openfoam_cli PRIVATE POLYVOL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
polyvol_add_test(test_decimate_cli test_decimate_cli.cpp LIBS ${decimate} PNG::PNG CLI)
polyvol_add_test(test_render_cli test_render_cli.cpp CLI)
# Every command's --json on the blunt fin against committed copies (tests/golden/).
polyvol_add_test(test_cli_json_golden test_cli_json_golden.cpp CLI)
target_compile_definitions(test_cli_json_golden PRIVATE POLYVOL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
polyvol_add_test(test_error_cli test_error_cli.cpp LIBS ${convert} CLI)
polyvol_add_test(test_tetrahedralize_cli test_tetrahedralize_cli.cpp CLI)
if(TARGET polyvol-tetgen)
  add_dependencies(test_tetrahedralize_cli polyvol-tetgen)
  target_compile_definitions(test_tetrahedralize_cli PRIVATE POLYVOL_HAVE_TETGEN=1)
endif()

polyvol_add_test(test_wild_files_cli test_wild_files_cli.cpp CLI)
target_compile_definitions(test_wild_files_cli PRIVATE POLYVOL_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
if(TARGET polyvol-tetgen)
  add_dependencies(test_wild_files_cli polyvol-tetgen)
  target_compile_definitions(test_wild_files_cli PRIVATE POLYVOL_HAVE_TETGEN=1)
endif()

# Robustness: every command's clear failures (one table), and the inputs fuzzing found.
polyvol_add_test(test_cli_errors test_cli_errors.cpp CLI)
# Issue 19: every option of every command acts or is refused; a new option needs a row.
polyvol_add_test(test_cli_options test_cli_options.cpp CLI)
if(TARGET polyvol-tetgen)
  add_dependencies(test_cli_options polyvol-tetgen)
  target_compile_definitions(test_cli_options PRIVATE POLYVOL_HAVE_TETGEN=1)
endif()
polyvol_add_test(test_fuzz_regressions test_fuzz_regressions.cpp LIBS ${convert} polyvol::render)
target_compile_definitions(test_fuzz_regressions PRIVATE POLYVOL_FUZZ_CRASHES="${PROJECT_SOURCE_DIR}/fuzz/crashes")

# Issue 20: what mutation testing of decimate/ found untested (scripts/mutants.py).
polyvol_add_test(test_mutants_decimate test_mutants_decimate.cpp LIBS ${decimate})
polyvol_add_test(test_mutants_mesh test_mutants_mesh.cpp LIBS ${mesh})
polyvol_add_test(test_mutants_render test_mutants_render.cpp render_reference.cpp LIBS ${render})
# Issue 20: the mistakes planted by hand that the suite missed (PNG decoded by libpng here).
polyvol_add_test(test_mutants_planted test_mutants_planted.cpp render_reference.cpp LIBS polyvol::pipeline PNG::PNG CLI)
# The README's headline figures, recomputed by the command.
polyvol_add_test(test_readme_figures test_readme_figures.cpp CLI)
target_compile_definitions(test_readme_figures PRIVATE POLYVOL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
