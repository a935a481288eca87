# SPDX-License-Identifier: BSD-3-Clause
# Per-entry table error against the trilinear isosurface, with the orthogonal plane fit (Ceres).
# Built only when Ceres is installed; tableerror and its tests depend on it.
if(TARGET Ceres::ceres OR TARGET ceres)
  add_library(isoplane_entry_error STATIC
    ${CMAKE_CURRENT_LIST_DIR}/entry_error.cpp
    ${CMAKE_CURRENT_LIST_DIR}/orthogonal_plane_fit.cpp)
  if(TARGET Ceres::ceres)
    set(isoplane_ceres_target Ceres::ceres)
  else()
    set(isoplane_ceres_target ceres)
  endif()
  target_link_libraries(isoplane_entry_error PUBLIC isoplane_tablegen isoplane_table_writer Eigen3::Eigen
    PRIVATE ${isoplane_ceres_target} isoplane_parallel)
else()
  message(STATUS "Ceres not found: isoplane_entry_error, tableerror and their tests are not built")
endif()
