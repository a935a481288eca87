# SPDX-License-Identifier: BSD-3-Clause
# The renderer library: paper sections 3 to 5 and the traversal with skipping and threads (docs/design/renderer.md).
add_library(isoplane_render STATIC
  ${CMAKE_CURRENT_LIST_DIR}/camera/camera.cpp
  ${CMAKE_CURRENT_LIST_DIR}/shading.cpp
  ${CMAKE_CURRENT_LIST_DIR}/quantize.cpp
  ${CMAKE_CURRENT_LIST_DIR}/minmax_blocks.cpp
  ${CMAKE_CURRENT_LIST_DIR}/camera/projection_table.cpp
  ${CMAKE_CURRENT_LIST_DIR}/camera/perspective.cpp
  ${CMAKE_CURRENT_LIST_DIR}/coverage.cpp
  ${CMAKE_CURRENT_LIST_DIR}/fragment_shapes.cpp
  ${CMAKE_CURRENT_LIST_DIR}/mask_kernel.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cutaway.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cutaway_caps.cpp
  ${CMAKE_CURRENT_LIST_DIR}/normal_shading.cpp
  ${CMAKE_CURRENT_LIST_DIR}/intensity_table.cpp
  ${CMAKE_CURRENT_LIST_DIR}/plan/frame_plan.cpp
  ${CMAKE_CURRENT_LIST_DIR}/plan/frame_steps.cpp
  ${CMAKE_CURRENT_LIST_DIR}/plan/render_frame.cpp
  ${CMAKE_CURRENT_LIST_DIR}/plan/perspective_blocks.cpp
  ${CMAKE_CURRENT_LIST_DIR}/schedule.cpp
  ${CMAKE_CURRENT_LIST_DIR}/surface_cells.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ops/registry.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ops/over_resolve.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scene_refusal.cpp
  ${CMAKE_CURRENT_LIST_DIR}/table_answers.cpp
)
target_include_directories(isoplane_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(isoplane_render PUBLIC isoplane_parallel isoplane_runtime isoplane_volume isoplane_image
                      isoplane_render_stats)
include(${CMAKE_CURRENT_LIST_DIR}/cpu/sources.cmake)
