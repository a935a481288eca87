# SPDX-License-Identifier: BSD-3-Clause
add_executable(isocompare ${CMAKE_CURRENT_LIST_DIR}/isocompare.cpp)
target_link_libraries(isocompare PRIVATE isoplane_metrics isoplane_image isoplane_cli)
