# Tests of tablegen/: fits, clipping, entries, the reference path, audit and determinism.
isoplane_add_test(tablegen_test
  SOURCES plane_clip_test.cpp plane_fit_test.cpp entry_test.cpp determinism_test.cpp audit_test.cpp
    vector_area_entry_test.cpp table_set_test.cpp
  LIBS isoplane_tablegen)
