# SPDX-License-Identifier: BSD-3-Clause
# Tests of tablegen/: fits, clipping, entries, the reference path, audit and determinism.
isoplane_add_test(tablegen_test
  SOURCES plane_clip_test.cpp plane_fit_test.cpp entry_test.cpp generate_determinism_test.cpp audit_test.cpp
    vector_area_entry_test.cpp table_set_test.cpp method_registry_test.cpp
  LIBS isoplane_tablegen)
# tablegen/entry_error and tablegen/orthogonal_plane_fit:
# built only when Ceres is found (tablegen/entry_error.cmake).
if(TARGET isoplane_entry_error)
  isoplane_add_test(tablegen_error_test
    SOURCES entry_error_surface_test.cpp orthogonal_plane_fit_test.cpp entry_error_tables_test.cpp
    LIBS isoplane_entry_error)
endif()

# The standard table search order (tablegen/standard_tables.h).
isoplane_add_test(tablegen_standard_tables_test
  SOURCES standard_tables_test.cpp
  LIBS isoplane_standard_tables)
