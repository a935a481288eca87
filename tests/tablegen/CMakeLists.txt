# SPDX-License-Identifier: BSD-3-Clause
# Tests of tablegen/: fits, clipping, entries, the reference path, audit and determinism.
isoplane_add_test(tablegen_test
  SOURCES plane_clip_test.cpp plane_fit_test.cpp entry_test.cpp determinism_test.cpp audit_test.cpp
    vector_area_entry_test.cpp table_set_test.cpp method_registry_test.cpp
  LIBS isoplane_tablegen)
# tablegen/entry_error and tablegen/orthogonal_plane_fit, and tableerror run as a user would:
# built only when Ceres is found (tablegen/entry_error.cmake).
if(TARGET isoplane_entry_error)
  isoplane_add_test(tablegen_error_test
    SOURCES trilinear_surface_test.cpp orthogonal_fit_test.cpp table_errors_test.cpp
    LIBS isoplane_entry_error)
  isoplane_add_test(tablegen_error_tool_test SOURCES tableerror_tool_test.cpp LIBS isoplane_entry_error)
  target_compile_definitions(tablegen_error_tool_test PRIVATE TABLEERROR_EXE="$<TARGET_FILE:tableerror>")
  add_dependencies(tablegen_error_tool_test tableerror)
endif()
