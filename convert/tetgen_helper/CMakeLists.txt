# SPDX-License-Identifier: MIT
# polyvol-tetgen: the only polyvol program that links TetGen (AGPL-3.0). The helper's own
# source is MIT; the built executable is a combined work under the AGPL-3.0. polyvol's
# libraries and the polyvol command talk to it through files (convert/src/tetgen.cpp) and
# never link it, so a TetGen abort or exit() cannot take the caller down.
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
find_library(TETGEN_LIBRARY NAMES tet tetgen REQUIRED)

add_executable(polyvol-tetgen main.cpp)
# TetGen's header warns under our flags: include it as a system header.
target_include_directories(polyvol-tetgen SYSTEM PRIVATE ${TETGEN_INCLUDE_DIR})
# The wire format header only (standard library, no polyvol library is linked).
target_include_directories(polyvol-tetgen PRIVATE ${PROJECT_SOURCE_DIR}/convert/include)
target_compile_definitions(polyvol-tetgen PRIVATE TETLIBRARY)
target_link_libraries(polyvol-tetgen PRIVATE ${TETGEN_LIBRARY} polyvol_warnings)
# Beside the polyvol command, where polyvol looks for it first.
set_target_properties(polyvol-tetgen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/cli)
