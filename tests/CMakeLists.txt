# SPDX-License-Identifier: BSD-3-Clause
# Tests mirror the source tree: tests/<area>/ holds the Catch2 tests of <area>/ (tests/render/
# reference/ those of render/reference/, and so on); hardcases/, hostile/, package/, structure/
# and python/ test the whole tree; e2e/ runs the tools as programs.
#
# To add a test:
#   1. write tests/<area>/<name>_test.cpp with TEST_CASEs (Catch2 2.13; helpers in
#      tests/test_util.h; a file outside the tree only through tests/skip.h);
#   2. add it to an isoplane_add_test(...) in tests/<area>/CMakeLists.txt, either to the SOURCES
#      of that folder's existing executable or as a new one:
#        isoplane_add_test(<area>_<name>_test SOURCES <name>_test.cpp LIBS isoplane_<library>)
#   3. a new folder also needs its add_subdirectory() line below (or in its parent folder's
#      CMakeLists.txt); nothing is picked up by globbing, so a file not listed is not built.
# Run it with `ctest -R <name>` in the build folder, and make it fail once on purpose.
find_package(Catch2 REQUIRED)
add_library(isoplane_test_main STATIC ${CMAKE_CURRENT_SOURCE_DIR}/test_main.cpp)
target_link_libraries(isoplane_test_main PUBLIC Catch2::Catch2)
target_include_directories(isoplane_test_main PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(isoplane_test_main PUBLIC
  ISOPLANE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ISOPLANE_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")

# isoplane_add_test(NAME SOURCES sources... LIBS libs...): one Catch2 executable registered with
# ctest, run in its build folder.
function(isoplane_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE isoplane_test_main ${T_LIBS})
  add_test(NAME ${name} COMMAND ${name} --reporter compact WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # Table::open caches decompressed tables (runtime/table_cache.h): tests keep theirs in the
  # build tree, never in the user's cache folder; a tool run without --tables builds its
  # standard table in the build tree too, never in the user's data folder.
  # Exit status 77: every test case was skipped for an absent file (tests/skip.h).
  set_tests_properties(${name} PROPERTIES TIMEOUT 1200 SKIP_RETURN_CODE 77
    ENVIRONMENT "ISOPLANE_CACHE_DIR=${CMAKE_BINARY_DIR}/test-table-cache;XDG_DATA_HOME=${CMAKE_BINARY_DIR}/test-data-home")
endfunction()

# Tests that load the sanitized libraries into Python (ctypes, the module) need the sanitizers'
# runtimes loaded first, and Python's own allocations at exit are not this project's leaks.
set(ISOPLANE_TEST_HOST_ENV "")
if(ISOPLANE_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so
                  OUTPUT_VARIABLE ubsan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(ISOPLANE_TEST_HOST_ENV "LD_PRELOAD=${asan_runtime}:${ubsan_runtime}"
      "ASAN_OPTIONS=detect_leaks=0:halt_on_error=1:abort_on_error=1")
endif()

add_subdirectory(common)
add_subdirectory(runtime)
add_subdirectory(formats)
add_subdirectory(tablegen)
add_subdirectory(tables)
add_subdirectory(render)
add_subdirectory(tools)
add_subdirectory(e2e)
add_subdirectory(hardcases)
add_subdirectory(hostile)
add_subdirectory(package)
add_subdirectory(structure)
add_subdirectory(python)
add_subdirectory(bench)
