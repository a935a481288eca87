# SPDX-License-Identifier: BSD-3-Clause
add_executable(tableh5 ${CMAKE_CURRENT_LIST_DIR}/tableh5.cpp)
target_link_libraries(tableh5 PRIVATE isoplane_table_hdf5 isoplane_cli)
