# SPDX-License-Identifier: BSD-3-Clause
# Image metrics shared by isocompare and the benchmarks (docs/design/reference.md).
add_library(isoplane_metrics STATIC
  pixel_errors.cpp
  ssim.cpp
  difference_image.cpp
  metrics_json.cpp)
target_include_directories(isoplane_metrics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(isoplane_metrics PUBLIC isoplane_json)
