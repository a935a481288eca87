# Tests mirror the source tree: tests/<area>/ holds the Catch2 tests of <area>/.
find_package(Catch2 REQUIRED)
add_library(isoplane_test_main STATIC ${CMAKE_CURRENT_SOURCE_DIR}/test_main.cpp)
target_link_libraries(isoplane_test_main PUBLIC Catch2::Catch2)
target_include_directories(isoplane_test_main PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(isoplane_test_main PUBLIC
  ISOPLANE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ISOPLANE_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data")

# isoplane_add_test(NAME sources... LIBS libs...): one Catch2 executable registered with ctest.
# ISOPLANE_DEV_SKIP_MISSING (OFF by default, never in CI) skips tests whose sources or libraries are
# not written yet, for builds of a tree that several people are editing at once.
option(ISOPLANE_DEV_SKIP_MISSING "Skip tests whose sources or libraries do not exist yet" OFF)
function(isoplane_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  if(ISOPLANE_DEV_SKIP_MISSING)
    foreach(src ${T_SOURCES})
      get_filename_component(src_path ${src} ABSOLUTE BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
      if(NOT EXISTS ${src_path})
        message(WARNING "skipping test ${name}: ${src} does not exist yet")
        return()
      endif()
    endforeach()
    foreach(lib ${T_LIBS})
      if(NOT TARGET ${lib})
        message(WARNING "skipping test ${name}: library ${lib} does not exist yet")
        return()
      endif()
    endforeach()
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE isoplane_test_main ${T_LIBS})
  add_test(NAME ${name} COMMAND ${name} --reporter compact WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # Table::open caches decompressed tables (runtime/table_cache.h): tests keep theirs in the
  # build tree, never in the user's cache folder.
  # Exit status 77: every test case was skipped for an absent file (tests/skip.h).
  set_tests_properties(${name} PROPERTIES TIMEOUT 1200 SKIP_RETURN_CODE 77
    ENVIRONMENT "ISOPLANE_CACHE_DIR=${CMAKE_BINARY_DIR}/test-table-cache")
endfunction()

file(GLOB test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT test_dirs)
foreach(d ${test_dirs})
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
