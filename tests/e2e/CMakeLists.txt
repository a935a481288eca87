# SPDX-License-Identifier: BSD-3-Clause
# End-to-end tests: the tools run as programs, as a user runs them (exit codes, messages, output
# files and formats). Each test names the tool it runs; the tools' units are tested beside their
# sources (tests/tools/, tests/render/...). The ctest names are those the tests had beside the
# tools, so that scripts selecting them by name keep working.
# The table tools: exit codes, messages and output formats.
isoplane_add_test(table_tools_test
  SOURCES table_tools_test.cpp
  LIBS isoplane_runtime)
target_compile_definitions(table_tools_test PRIVATE
  TABLEGEN_EXE="$<TARGET_FILE:tablegen>" TABLEINFO_EXE="$<TARGET_FILE:tableinfo>"
  TABLEAUDIT_EXE="$<TARGET_FILE:tableaudit>" TABLEH5_EXE="$<TARGET_FILE:tableh5>")
add_dependencies(table_tools_test tablegen tableinfo tableaudit tableh5)

isoplane_add_test(isorender_test
  SOURCES isorender_test.cpp isorender_volumes_test.cpp isorender_layers_test.cpp
  LIBS isoplane_runtime isoplane_image)
target_compile_definitions(isorender_test PRIVATE ISORENDER_EXE="$<TARGET_FILE:isorender>"
  VOLINFO_EXE="$<TARGET_FILE:volinfo>")
add_dependencies(isorender_test isorender tablegen volinfo)
# The DICOM series case writes its series with GDCM.
if(ISOPLANE_HAVE_GDCM)
  find_package(GDCM REQUIRED)
  target_link_libraries(isorender_test PRIVATE gdcmMSFF)
  target_compile_definitions(isorender_test PRIVATE ISOPLANE_TEST_HAVE_GDCM=1)
endif()

# The conventions every tool keeps (docs/guide/tools.md); nlohmann-json checks that --json output parses.
find_package(nlohmann_json 3 QUIET)
if(nlohmann_json_FOUND)
  isoplane_add_test(cli_conventions_test
    SOURCES cli_conventions_test.cpp
    LIBS isoplane_runtime nlohmann_json::nlohmann_json)
  target_compile_definitions(cli_conventions_test PRIVATE
    TABLEGEN_EXE="$<TARGET_FILE:tablegen>" TABLEINFO_EXE="$<TARGET_FILE:tableinfo>"
    TABLEAUDIT_EXE="$<TARGET_FILE:tableaudit>" TABLEH5_EXE="$<TARGET_FILE:tableh5>"
    VOLINFO_EXE="$<TARGET_FILE:volinfo>" ISOCOMPARE_EXE="$<TARGET_FILE:isocompare>"
    ISOREF_EXE="$<TARGET_FILE:isoref>" ISORENDER_EXE="$<TARGET_FILE:isorender>")
  add_dependencies(cli_conventions_test tablegen tableinfo tableaudit tableh5 volinfo isocompare isoref isorender)
  if(TARGET tableerror)
    target_compile_definitions(cli_conventions_test PRIVATE TABLEERROR_EXE="$<TARGET_FILE:tableerror>")
    add_dependencies(cli_conventions_test tableerror)
  endif()
  if(ISOPLANE_HAVE_MPI)
    target_compile_definitions(cli_conventions_test PRIVATE ISORENDER_MPI_EXE="$<TARGET_FILE:isorender-mpi>"
      MPIEXEC_EXE="${MPIEXEC_EXECUTABLE}")
    add_dependencies(cli_conventions_test isorender-mpi)
  endif()
else()
  message(STATUS "nlohmann-json not found: cli_conventions_test is not built (scripts/setup.sh installs it)")
endif()

# tableaudit's JSON and --manifest, parsed as scripts parse them.
if(nlohmann_json_FOUND)
  isoplane_add_test(tableaudit_test
    SOURCES tableaudit_test.cpp
    LIBS isoplane_runtime nlohmann_json::nlohmann_json)
  target_compile_definitions(tableaudit_test PRIVATE
    TABLEGEN_EXE="$<TARGET_FILE:tablegen>" TABLEAUDIT_EXE="$<TARGET_FILE:tableaudit>"
    SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(tableaudit_test tablegen tableaudit)
endif()

# The command-line wrappers isoref and isocompare, run as a user would.
isoplane_add_test(test_reference_tools SOURCES reference_tools_test.cpp LIBS isoplane_image isoplane_metrics)
target_compile_definitions(test_reference_tools PRIVATE
  ISOCOMPARE_EXE="$<TARGET_FILE:isocompare>" ISOREF_EXE="$<TARGET_FILE:isoref>")
add_dependencies(test_reference_tools isocompare isoref)

# tableerror run as a user would: built only when Ceres is found (tablegen/entry_error.cmake).
if(TARGET tableerror)
  isoplane_add_test(tablegen_error_tool_test SOURCES tableerror_test.cpp LIBS isoplane_entry_error)
  target_compile_definitions(tablegen_error_tool_test PRIVATE TABLEERROR_EXE="$<TARGET_FILE:tableerror>")
  add_dependencies(tablegen_error_tool_test tableerror)
endif()
