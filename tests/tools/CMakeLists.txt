# SPDX-License-Identifier: BSD-3-Clause
# The table tools run as programs: exit codes, messages and output formats.
isoplane_add_test(table_tools_test
  SOURCES table_tools_test.cpp
  LIBS isoplane_runtime)
target_compile_definitions(table_tools_test PRIVATE
  TABLEGEN_EXE="$<TARGET_FILE:tablegen>" TABLEINFO_EXE="$<TARGET_FILE:tableinfo>"
  TABLEAUDIT_EXE="$<TARGET_FILE:tableaudit>" TABLEH5_EXE="$<TARGET_FILE:tableh5>")
add_dependencies(table_tools_test tablegen tableinfo tableaudit tableh5)

isoplane_add_test(isorender_test
  SOURCES isorender_test.cpp isorender_volumes_test.cpp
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

# The distributed renderer under mpirun, when MPI was found. CI runs as root, which Open MPI refuses
# unless told otherwise: the permission is given to these tests only. Shared-memory transfers copy
# through the shared segment instead of process_vm_readv, which containers without ptrace rights
# refuse.
if(ISOPLANE_HAVE_MPI)
  isoplane_add_test(isorender_mpi_test
    SOURCES isorender_mpi_test.cpp
    LIBS isoplane_runtime ${HDF5_C_LIBRARIES})
  target_include_directories(isorender_mpi_test PRIVATE ${HDF5_C_INCLUDE_DIRS})
  target_compile_definitions(isorender_mpi_test PRIVATE ISORENDER_EXE="$<TARGET_FILE:isorender>"
    ISORENDER_MPI_EXE="$<TARGET_FILE:isorender-mpi>" MPIEXEC_EXE="${MPIEXEC_EXECUTABLE}"
    HOSTILE_FILES_DIR="${PROJECT_SOURCE_DIR}/tests/hostile/files")
  add_dependencies(isorender_mpi_test isorender isorender-mpi tablegen)
  set_tests_properties(isorender_mpi_test PROPERTIES
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_btl_vader_single_copy_mechanism=none")
endif()

# The conventions every tool keeps (docs/tools.md); nlohmann-json checks that --json output parses.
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

# The standard table search order (tools/table_locator.h).
isoplane_add_test(tools_table_locator_test
  SOURCES table_locator_test.cpp
  LIBS isoplane_table_locator)

# No tool writes over its inputs (tools/output_paths.h): the check, and every tool that writes.
isoplane_add_test(output_paths_test
  SOURCES output_paths_test.cpp
  LIBS isoplane_cli)
target_compile_definitions(output_paths_test PRIVATE ISORENDER_EXE_DIR="$<TARGET_FILE_DIR:isorender>")
add_dependencies(output_paths_test isorender isoref isocompare tableh5 tablegen)
if(ISOPLANE_HAVE_MPI)
  target_compile_definitions(output_paths_test PRIVATE ISORENDER_MPI_EXE="$<TARGET_FILE:isorender-mpi>"
    MPIEXEC_EXE="${MPIEXEC_EXECUTABLE}")
  add_dependencies(output_paths_test isorender-mpi)
endif()

# isoview over loopback (token, 200+ malformed requests, isorender's bytes, two tabs, signals) and
# its page in headless Chromium, both driven by Debian's python3 with the built programs.
if(TARGET isoview)
  isoplane_add_test(isoview_session_test
    SOURCES isoview_session_test.cpp isoview_frames_test.cpp
    LIBS isoplane_isoview)
  foreach(script server browser)
    add_test(NAME isoview_${script}_test
      COMMAND ${ISOPLANE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/isoview_${script}_test.py
        $<TARGET_FILE:isoview> $<TARGET_FILE:isorender> ${CMAKE_BINARY_DIR}/test-data-home/isoplane/tables
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(isoview_${script}_test PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77
      ENVIRONMENT "ISOPLANE_CACHE_DIR=${CMAKE_BINARY_DIR}/test-table-cache;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
  add_dependencies(isoview_session_test isoview isorender)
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

# The render options declared once (tools/render_args.h, render_cli.h) on every renderer's --help.
isoplane_add_test(tools_render_args_test
  SOURCES render_args_test.cpp
  LIBS isoplane_cli isoplane_render isoplane_reference isoplane_table_locator)
target_compile_definitions(tools_render_args_test PRIVATE ISORENDER_EXE="$<TARGET_FILE:isorender>"
  ISOREF_EXE="$<TARGET_FILE:isoref>")
add_dependencies(tools_render_args_test isorender isoref)
if(TARGET isoview)
  target_compile_definitions(tools_render_args_test PRIVATE ISOVIEW_EXE="$<TARGET_FILE:isoview>")
  add_dependencies(tools_render_args_test isoview)
endif()
if(ISOPLANE_HAVE_MPI)
  target_compile_definitions(tools_render_args_test PRIVATE ISORENDER_MPI_EXE="$<TARGET_FILE:isorender-mpi>")
  add_dependencies(tools_render_args_test isorender-mpi)
endif()
