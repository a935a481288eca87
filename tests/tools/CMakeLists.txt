# SPDX-License-Identifier: BSD-3-Clause
# The tools' own units (tools/): the table locator, output paths, the viewer's session and frames;
# and the distributed renderer under mpirun. The tools run as a user runs them are in tests/e2e/.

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
    SOURCES isoview_session_test.cpp isoview_frames_test.cpp isoview_scene_test.cpp ../render/test_tables.cpp
    LIBS isoplane_isoview isoplane_tablegen)
  foreach(script server browser scene_browser)
    add_test(NAME isoview_${script}_test
      COMMAND ${ISOPLANE_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/isoview_${script}_test.py
        $<TARGET_FILE:isoview> $<TARGET_FILE:isorender> ${CMAKE_BINARY_DIR}/test-data-home/isoplane/tables
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(isoview_${script}_test PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77
      ENVIRONMENT "ISOPLANE_CACHE_DIR=${CMAKE_BINARY_DIR}/test-table-cache;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
  add_dependencies(isoview_session_test isoview isorender)
endif()

# The render options declared once (tools/render_args.h, render_cli.h) on every renderer's --help.
isoplane_add_test(tools_render_args_test
  SOURCES render_args_test.cpp
  LIBS isoplane_cli isoplane_render isoplane_reference isoplane_standard_tables isoplane_isoview)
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
