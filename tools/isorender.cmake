# SPDX-License-Identifier: BSD-3-Clause
add_executable(isorender ${CMAKE_CURRENT_LIST_DIR}/isorender.cpp ${CMAKE_CURRENT_LIST_DIR}/frame_sequence.cpp)
target_link_libraries(isorender PRIVATE isoplane_sequence isoplane_render isoplane_standard_tables isoplane_volume isoplane_image isoplane_runtime isoplane_cli)
