# SPDX-License-Identifier: BSD-3-Clause
# Offline table generation: enumeration, fits, clipping, the slow reference path and the
# straightforward baseline kept for the benchmark.
add_library(isoplane_tablegen STATIC
  entry.cpp
  method_registry.cpp
  vector_area_entry.cpp
  plane_fit.cpp
  plane_clip.cpp
  enumerate.cpp
  generate.cpp
  table_set.cpp
  reference_entry.cpp
  audit.cpp
  manifest.cpp
  baseline_entry.cpp)
target_link_libraries(isoplane_tablegen PUBLIC isoplane_parallel isoplane_runtime isoplane_table_writer Eigen3::Eigen)
# The standard tables' search order and the in-process build of a missing one, for the tools,
# the Python module and the benchmarks.
add_library(isoplane_standard_tables STATIC standard_tables.cpp)
target_include_directories(isoplane_standard_tables PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(isoplane_standard_tables PUBLIC isoplane_tablegen isoplane_file_io)
include(${CMAKE_CURRENT_LIST_DIR}/entry_error.cmake)
