# Tests of tablegen/entry_error and tablegen/orthogonal_plane_fit (built only with Ceres).
if(TARGET isoplane_entry_error)
  isoplane_add_test(tablegen_error_test
    SOURCES trilinear_surface_test.cpp orthogonal_fit_test.cpp table_errors_test.cpp
    LIBS isoplane_entry_error)
endif()
# tableerror run as a user would.
if(TARGET tableerror)
  isoplane_add_test(tablegen_error_tool_test SOURCES tool_test.cpp LIBS isoplane_entry_error)
  target_compile_definitions(tablegen_error_tool_test PRIVATE TABLEERROR_EXE="$<TARGET_FILE:tableerror>")
  add_dependencies(tablegen_error_tool_test tableerror)
endif()
