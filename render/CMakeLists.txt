# SPDX-License-Identifier: BSD-3-Clause
# The renderer library (its sources in render/sources.cmake), the reference ray caster, the image
# metrics and the scene tuples.
add_subdirectory(stats)
include(${CMAKE_CURRENT_SOURCE_DIR}/sources.cmake)
add_subdirectory(reference)
add_subdirectory(metrics)
add_subdirectory(scene)
add_subdirectory(distributed)
add_subdirectory(sequence)
