# SPDX-License-Identifier: BSD-3-Clause
add_executable(tableaudit ${CMAKE_CURRENT_LIST_DIR}/tableaudit.cpp)
target_link_libraries(tableaudit PRIVATE isoplane_tablegen isoplane_cli)
