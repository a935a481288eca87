# SPDX-License-Identifier: BSD-3-Clause
# The renderer's statistics: their one list, summation and JSON (render/stats/render_stats.h).
add_library(isoplane_render_stats STATIC ${CMAKE_CURRENT_SOURCE_DIR}/render_stats.cpp)
target_include_directories(isoplane_render_stats PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(isoplane_render_stats PUBLIC isoplane_json)
