# SPDX-License-Identifier: BSD-3-Clause
add_executable(tablegen ${CMAKE_CURRENT_LIST_DIR}/tablegen.cpp)
target_link_libraries(tablegen PRIVATE isoplane_tablegen isoplane_scene isoplane_cli isoplane_standard_tables)
