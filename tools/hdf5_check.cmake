# SPDX-License-Identifier: BSD-3-Clause
# The child process of the HDF5 reader's isolation (formats/volume/hdf5_reader.cpp finds it beside
# the tools, or in $ISOPLANE_LIBEXEC).
add_executable(isoplane-hdf5-check ${CMAKE_CURRENT_LIST_DIR}/hdf5_check.cpp)
target_link_libraries(isoplane-hdf5-check PRIVATE isoplane_volume)
