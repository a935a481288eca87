# SPDX-License-Identifier: BSD-3-Clause
# The ground-truth ray caster (docs/design/reference.md).
add_library(isoplane_reference STATIC
  cubic_root.cpp
  trilinear_cell.cpp
  trilinear_tracer.cpp
  central_gradient.cpp
  analytic_tracer.cpp
  layered_tracer.cpp
  scene_rays.cpp
  scene_tracer.cpp
  reference_render.cpp)
target_include_directories(isoplane_reference PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(isoplane_reference PUBLIC isoplane_parallel isoplane_render isoplane_volume)
