# SPDX-License-Identifier: MIT
add_library(polyvol_mesh
  src/topology.cpp
  src/properties.cpp
  src/grid.cpp
  src/scene.cpp
  src/surface.cpp
  src/atomic_file.cpp
  src/cell_volume.cpp)
add_library(polyvol::mesh ALIAS polyvol_mesh)
target_include_directories(polyvol_mesh PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(polyvol_mesh PUBLIC glm::glm PRIVATE TBB::tbb polyvol_warnings)
