# SPDX-License-Identifier: MIT
# Histograms, bucket strategies and decimation masks (paper sections 3.1 and 3.2).
add_library(polyvol_decimate
  src/histogram.cpp
  src/buckets.cpp
  src/mask.cpp
  src/target.cpp
  src/local.cpp)
add_library(polyvol::decimate ALIAS polyvol_decimate)
target_include_directories(polyvol_decimate PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(polyvol_decimate PUBLIC polyvol::mesh PRIVATE TBB::tbb polyvol_warnings)
