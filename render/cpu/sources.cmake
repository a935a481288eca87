# SPDX-License-Identifier: BSD-3-Clause
# The CPU traversal's units (render/cpu/, docs/design/cpu-kernels.md), part of isoplane_render.
# The sample types' instantiations are split into two translation units of about equal size
# (band_narrow.cpp, band_wide.cpp): a 2-core build compiles them side by side, and more units would
# each parse the same headers again for little instantiation work.
target_sources(isoplane_render PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/traversal.cpp
  ${CMAKE_CURRENT_LIST_DIR}/refinement.cpp
  ${CMAKE_CURRENT_LIST_DIR}/band_narrow.cpp
  ${CMAKE_CURRENT_LIST_DIR}/band_wide.cpp
)
