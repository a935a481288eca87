# SPDX-License-Identifier: BSD-3-Clause
add_executable(tableinfo ${CMAKE_CURRENT_LIST_DIR}/tableinfo.cpp)
target_link_libraries(tableinfo PRIVATE isoplane_runtime isoplane_cli)
