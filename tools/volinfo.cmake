# SPDX-License-Identifier: BSD-3-Clause
add_executable(volinfo ${CMAKE_CURRENT_LIST_DIR}/volinfo.cpp)
target_link_libraries(volinfo PRIVATE isoplane_volume isoplane_cli)
