# SPDX-License-Identifier: MIT
# The decimation module (histograms, bucket strategies, masks) is built by its own issue.
add_library(polyvol_decimate INTERFACE)
add_library(polyvol::decimate ALIAS polyvol_decimate)
target_include_directories(polyvol_decimate INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(polyvol_decimate INTERFACE polyvol::mesh)
