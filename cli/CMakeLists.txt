# SPDX-License-Identifier: MIT
add_executable(polyvol
  main.cpp
  memory_option.cpp
  note_log.cpp
  scene_options.cpp
  level_options.cpp
  histogram_plot.cpp
  plot_canvas.cpp
  line_plot.cpp
  cmd_info.cpp
  cmd_convert.cpp
  cmd_tetrahedralize.cpp
  cmd_decimate.cpp
  cmd_render.cpp
  cmd_error.cpp
  cmd_bench.cpp
  cmd_serve.cpp)
target_link_libraries(polyvol PRIVATE polyvol::pipeline polyvol::viewer CLI11::CLI11 nlohmann_json::nlohmann_json polyvol_warnings)
if(TARGET polyvol-tetgen)
  add_dependencies(polyvol polyvol-tetgen)  # built beside polyvol, where it is looked for first
endif()
