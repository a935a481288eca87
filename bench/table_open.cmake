# SPDX-License-Identifier: BSD-3-Clause
add_executable(table_open_bench ${CMAKE_CURRENT_LIST_DIR}/table_open_bench.cpp)
target_link_libraries(table_open_bench PRIVATE isoplane_tablegen isoplane_json)
target_compile_definitions(table_open_bench PRIVATE ISOPLANE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
