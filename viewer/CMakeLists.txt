# SPDX-License-Identifier: MIT
# The web viewer: `polyvol serve`'s HTTP and WebSocket server over the pipeline, and the
# page it ships (viewer/web/, embedded in the program: nothing is fetched at run time).
find_package(Boost 1.81 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)

set(web_files index.html viewer.js viewer.css)
set(web_sources)
string(REPLACE ";" "," web_files_arg "${web_files}")
foreach(f IN LISTS web_files)
  list(APPEND web_sources ${CMAKE_CURRENT_SOURCE_DIR}/web/${f})
endforeach()
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp
  COMMAND ${CMAKE_COMMAND} "-DDIR=${CMAKE_CURRENT_SOURCE_DIR}/web" "-DFILES=${web_files_arg}"
          "-DOUT=${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp" -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${web_sources} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  COMMENT "Embedding the viewer's page"
  VERBATIM)

add_library(polyvol_viewer
  src/server.cpp
  src/view_tab.cpp
  src/encode.cpp
  src/client.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
add_library(polyvol::viewer ALIAS polyvol_viewer)
target_include_directories(polyvol_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(polyvol_viewer PUBLIC polyvol::pipeline
                                     PRIVATE Boost::headers Threads::Threads PkgConfig::TURBOJPEG
                                             nlohmann_json::nlohmann_json polyvol_warnings)
# Beast's headers are not ours to warn about.
target_compile_definitions(polyvol_viewer PRIVATE BOOST_ASIO_NO_DEPRECATED BOOST_BEAST_USE_STD_STRING_VIEW)
