# SPDX-License-Identifier: BSD-3-Clause
# Scene tuples for scene tables (tablegen --scene).
add_library(isoplane_scene STATIC scene_tuples.cpp)
target_link_libraries(isoplane_scene PUBLIC isoplane_render)
