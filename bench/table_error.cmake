# SPDX-License-Identifier: BSD-3-Clause
if(TARGET isoplane_entry_error)
  add_executable(table_error_bench ${CMAKE_CURRENT_LIST_DIR}/table_error_summary.cpp)
  target_link_libraries(table_error_bench PRIVATE isoplane_entry_error isoplane_json)
endif()
