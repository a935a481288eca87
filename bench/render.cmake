# SPDX-License-Identifier: BSD-3-Clause
add_executable(render_bench ${CMAKE_CURRENT_LIST_DIR}/render_bench.cpp)
target_link_libraries(render_bench PRIVATE isoplane_render isoplane_standard_tables isoplane_volume isoplane_runtime)
target_compile_definitions(render_bench PRIVATE ISOPLANE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
