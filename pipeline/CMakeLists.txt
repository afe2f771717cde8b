# SPDX-License-Identifier: MIT
# The pipeline: scenes from specs, prepared decimations and their levels, render requests,
# the error metric and the sweep, and their JSON reports; every front end calls it.
add_library(polyvol_pipeline
  src/scene.cpp
  src/level.cpp
  src/render.cpp
  src/metric.cpp
  src/sweep.cpp
  src/session.cpp
  src/budget.cpp
  src/report.cpp)
add_library(polyvol::pipeline ALIAS polyvol_pipeline)
target_include_directories(polyvol_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(polyvol_pipeline PUBLIC polyvol::mesh polyvol::convert polyvol::decimate polyvol::render
                                              nlohmann_json::nlohmann_json
                                       PRIVATE TBB::tbb polyvol_warnings)
