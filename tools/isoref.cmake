# SPDX-License-Identifier: BSD-3-Clause
add_executable(isoref ${CMAKE_CURRENT_LIST_DIR}/isoref.cpp)
target_link_libraries(isoref PRIVATE isoplane_reference isoplane_image isoplane_volume isoplane_cli)
