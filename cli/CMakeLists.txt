# SPDX-License-Identifier: MIT
add_executable(polyvol
  main.cpp
  scene_options.cpp
  cmd_info.cpp)
target_link_libraries(polyvol PRIVATE polyvol::mesh polyvol::convert CLI11::CLI11
                                      nlohmann_json::nlohmann_json polyvol_warnings)
