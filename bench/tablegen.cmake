# SPDX-License-Identifier: BSD-3-Clause
add_executable(tablegen_bench ${CMAKE_CURRENT_LIST_DIR}/tablegen_bench.cpp)
target_link_libraries(tablegen_bench PRIVATE isoplane_tablegen isoplane_json)
add_executable(lookup_bench ${CMAKE_CURRENT_LIST_DIR}/lookup_bench.cpp)
target_link_libraries(lookup_bench PRIVATE isoplane_tablegen isoplane_volume isoplane_json)
target_compile_definitions(lookup_bench PRIVATE ISOPLANE_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")
add_executable(table_set_bench ${CMAKE_CURRENT_LIST_DIR}/table_set_bench.cpp)
target_link_libraries(table_set_bench PRIVATE isoplane_tablegen isoplane_json)
