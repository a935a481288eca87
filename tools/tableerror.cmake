# SPDX-License-Identifier: BSD-3-Clause
if(TARGET isoplane_entry_error)
  add_executable(tableerror ${CMAKE_CURRENT_LIST_DIR}/tableerror.cpp)
  target_link_libraries(tableerror PRIVATE isoplane_entry_error isoplane_cli)
endif()
