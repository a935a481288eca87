# Tests of tablegen/entry_error and tablegen/orthogonal_plane_fit (built only with Ceres).
if(TARGET isoplane_entry_error)
  isoplane_add_test(tablegen_error_test
    SOURCES trilinear_surface_test.cpp orthogonal_fit_test.cpp table_errors_test.cpp
    LIBS isoplane_entry_error)
endif()
