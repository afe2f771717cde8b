# SPDX-License-Identifier: MIT
add_executable(polyvol
  main.cpp
  scene_options.cpp
  cmd_info.cpp
  cmd_convert.cpp
  cmd_decimate.cpp
  histogram_plot.cpp
  cmd_render.cpp)
target_link_libraries(polyvol PRIVATE polyvol::mesh polyvol::convert CLI11::CLI11
                                      nlohmann_json::nlohmann_json polyvol_warnings
                                      polyvol::decimate polyvol::render TBB::tbb)
target_sources(polyvol PRIVATE cmd_tetrahedralize.cpp)
if(TARGET polyvol-tetgen)
  add_dependencies(polyvol polyvol-tetgen)  # built beside polyvol, where it is looked for first
endif()
