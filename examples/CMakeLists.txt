# SPDX-License-Identifier: MIT
# Each example is a short program over the library API; the test suite builds and runs it.
function(polyvol_add_example name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} polyvol_warnings)
  if(POLYVOL_BUILD_TESTS)
    add_test(NAME example.${name} COMMAND ${name} ${PROJECT_SOURCE_DIR}/examples/data)
  endif()
endfunction()

polyvol_add_example(load_bluntfin polyvol::mesh polyvol::convert)
if(POLYVOL_BUILD_TESTS)
  set_tests_properties(example.load_bluntfin PROPERTIES
    PASS_REGULAR_EXPRESSION "vertices 40960, faces 115816 \\(6758 boundary\\), hexahedra 37479")
endif()
polyvol_add_example(decimate_tetrahedral polyvol::mesh polyvol::convert polyvol::decimate)
polyvol_add_example(render_overlapping polyvol::mesh polyvol::convert polyvol::render)
# The pipeline's public header alone: load, decimate to 60%, render, measure.
polyvol_add_example(pipeline_bluntfin polyvol::pipeline)
if(POLYVOL_BUILD_TESTS)
  set_tests_properties(example.pipeline_bluntfin PROPERTIES
    PASS_REGULAR_EXPRESSION "features N=[0-9]+: 6[0-9]\\.[0-9]% of 115816 faces removed.*x-ray error 0\\.[0-9]+ over 32 image pairs")
endif()
