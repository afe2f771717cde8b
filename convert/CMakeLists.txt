# SPDX-License-Identifier: MIT
add_library(polyvol_convert
  src/file_io.cpp
  src/plot3d.cpp
  src/plot3d_layout.cpp
  src/plot3d_stream.cpp
  src/plot3d_write.cpp
  src/scene_io.cpp
  src/tetrahedralize.cpp)
add_library(polyvol::convert ALIAS polyvol_convert)
target_include_directories(polyvol_convert PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(polyvol_convert PUBLIC polyvol::mesh PRIVATE polyvol_warnings)
