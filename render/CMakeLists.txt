# SPDX-License-Identifier: MIT

add_library(polyvol_render
  src/image_io.cpp
  src/image.cpp
  src/transfer_function.cpp
  src/camera.cpp
  src/segment_integration.cpp
  src/walls.cpp
  src/scene_cache.cpp
  src/projection.cpp
  src/binning.cpp
  src/rasterize.cpp
  src/composite.cpp
  src/renderer.cpp
  src/xray_error.cpp)
add_library(polyvol::render ALIAS polyvol_render)
target_include_directories(polyvol_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(polyvol_render PUBLIC polyvol::mesh
                                     PRIVATE PNG::PNG TBB::tbb nlohmann_json::nlohmann_json polyvol_warnings)
