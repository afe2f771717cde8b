# SPDX-License-Identifier: MIT
add_library(polyvol_convert
  src/file_io.cpp
  src/notes.cpp
  src/mesh_data.cpp
  src/plot3d.cpp
  src/plot3d_layout.cpp
  src/plot3d_stream.cpp
  src/plot3d_write.cpp
  src/scene_io.cpp
  src/tetrahedralize.cpp)
add_library(polyvol::convert ALIAS polyvol_convert)
target_include_directories(polyvol_convert PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(polyvol_convert PUBLIC polyvol::mesh PRIVATE polyvol_warnings)
target_sources(polyvol_convert PRIVATE
  src/format_util.cpp
  src/polydata.cpp
  src/vtk_xml_codec.cpp
  src/fields.cpp
  src/set_aside.cpp
  src/vtk_legacy.cpp)
# libdeflate compresses and inflates VTK XML's zlib blocks (several times zlib's speed; the
# same zlib streams). Debian: libdeflate-dev.
find_path(LIBDEFLATE_INCLUDE_DIR libdeflate.h)
find_library(LIBDEFLATE_LIBRARY deflate)
if(NOT LIBDEFLATE_INCLUDE_DIR OR NOT LIBDEFLATE_LIBRARY)
  message(FATAL_ERROR "libdeflate not found (libdeflate.h, libdeflate.so): install libdeflate-dev, "
                      "or set LIBDEFLATE_INCLUDE_DIR and LIBDEFLATE_LIBRARY")
endif()
target_include_directories(polyvol_convert SYSTEM PRIVATE ${LIBDEFLATE_INCLUDE_DIR})
target_link_libraries(polyvol_convert PRIVATE ${LIBDEFLATE_LIBRARY} TBB::tbb)
find_package(EXPAT REQUIRED)
target_sources(polyvol_convert PRIVATE src/vtk_xml.cpp)
target_link_libraries(polyvol_convert PRIVATE EXPAT::EXPAT)
target_sources(polyvol_convert PRIVATE src/gmsh.cpp)
target_sources(polyvol_convert PRIVATE src/tetgen_files.cpp)
target_sources(polyvol_convert PRIVATE src/off.cpp)
target_sources(polyvol_convert PRIVATE src/medit.cpp)
target_sources(polyvol_convert PRIVATE src/openfoam.cpp)
# TetGen meshing (tetgen.cpp) runs TetGen in its own helper executable, polyvol-tetgen
# (tetgen_helper/, AGPL-3.0 when built); polyvol_convert never links TetGen. Surfaces via OpenMesh.
option(POLYVOL_WITH_TETGEN "Build the TetGen helper (AGPL-3.0)" ON)
find_package(OpenMesh REQUIRED)
target_sources(polyvol_convert PRIVATE src/tetgen.cpp src/surface_io.cpp src/surface_body.cpp src/csv_points.cpp)
# OpenMesh's VectorT is left uninitialised on purpose by its default constructor; GCC 12 at
# -O1 (the sanitizer build) then warns inside OpenMesh's own PropertyT::push_back.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(src/surface_io.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
target_link_libraries(polyvol_convert PRIVATE OpenMeshCore)
if(POLYVOL_WITH_TETGEN)
  add_subdirectory(tetgen_helper)
  target_compile_definitions(polyvol_convert PRIVATE POLYVOL_TETGEN_BUILD_PATH="$<TARGET_FILE:polyvol-tetgen>")
endif()
# CGNS through the CGNS library (HDF5 inside it) and Exodus II through libexodusii (netCDF
# inside it). Debian: libcgns-dev, libexodusii-dev; neither installs a CMake package.
find_path(CGNS_INCLUDE_DIR cgnslib.h)
find_library(CGNS_LIBRARY cgns)
find_path(EXODUSII_INCLUDE_DIR exodusII.h)
find_library(EXODUSII_LIBRARY exoIIv2c)
if(NOT CGNS_INCLUDE_DIR OR NOT CGNS_LIBRARY OR NOT EXODUSII_INCLUDE_DIR OR NOT EXODUSII_LIBRARY)
  message(FATAL_ERROR "CGNS or Exodus II not found (cgnslib.h, libcgns.so, exodusII.h, libexoIIv2c.so): "
                      "install libcgns-dev and libexodusii-dev")
endif()
# libcgns and libexoIIv2c are opened by their sonames when the first such file is read
# (src/shared_library.hpp says why), so they are found here for their headers and sonames
# but not linked.
function(polyvol_soname var library)
  execute_process(COMMAND ${CMAKE_OBJDUMP} -p ${library} OUTPUT_VARIABLE dump RESULT_VARIABLE rc)
  string(REGEX MATCH "SONAME +([^ \n]+)" found "${dump}")
  if(NOT rc EQUAL 0 OR NOT CMAKE_MATCH_1)
    message(FATAL_ERROR "cannot read the soname of ${library} with ${CMAKE_OBJDUMP}")
  endif()
  set(${var} ${CMAKE_MATCH_1} PARENT_SCOPE)
endfunction()
polyvol_soname(CGNS_SONAME ${CGNS_LIBRARY})
polyvol_soname(EXODUSII_SONAME ${EXODUSII_LIBRARY})
message(STATUS "CGNS: ${CGNS_SONAME}, Exodus II: ${EXODUSII_SONAME} (opened when first used)")
target_sources(polyvol_convert PRIVATE src/cgns.cpp src/exodus.cpp)
set_source_files_properties(src/cgns.cpp PROPERTIES COMPILE_DEFINITIONS POLYVOL_CGNS_SONAME="${CGNS_SONAME}")
set_source_files_properties(src/exodus.cpp PROPERTIES COMPILE_DEFINITIONS POLYVOL_EXODUS_SONAME="${EXODUSII_SONAME}")
target_include_directories(polyvol_convert SYSTEM PRIVATE ${CGNS_INCLUDE_DIR} ${EXODUSII_INCLUDE_DIR})
target_link_libraries(polyvol_convert PRIVATE ${CMAKE_DL_LIBS})
