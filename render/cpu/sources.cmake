# SPDX-License-Identifier: BSD-3-Clause
# The CPU traversal's units (render/cpu/, docs/design/cpu-kernels.md), part of isoplane_render:
# one thin translation unit per sample type so that the instantiations compile in parallel.
target_sources(isoplane_render PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/traversal.cpp
  ${CMAKE_CURRENT_LIST_DIR}/refinement.cpp
  ${CMAKE_CURRENT_LIST_DIR}/band_kept.cpp
  ${CMAKE_CURRENT_LIST_DIR}/band_quantized.cpp
  ${CMAKE_CURRENT_LIST_DIR}/band_uint8.cpp
  ${CMAKE_CURRENT_LIST_DIR}/band_int8.cpp
  ${CMAKE_CURRENT_LIST_DIR}/band_int16.cpp
  ${CMAKE_CURRENT_LIST_DIR}/band_uint16.cpp
  ${CMAKE_CURRENT_LIST_DIR}/band_int32.cpp
  ${CMAKE_CURRENT_LIST_DIR}/band_uint32.cpp
  ${CMAKE_CURRENT_LIST_DIR}/band_float32.cpp
  ${CMAKE_CURRENT_LIST_DIR}/band_float64.cpp
)
