# SPDX-License-Identifier: BSD-3-Clause
add_executable(png_write_bench ${CMAKE_CURRENT_LIST_DIR}/png_write_bench.cpp)
target_include_directories(png_write_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(png_write_bench PRIVATE isoplane_image isoplane_json PNG::PNG)
