# SPDX-License-Identifier: BSD-3-Clause
# Tests of runtime/: symmetry, indexing, checksums and look-ups.
isoplane_add_test(runtime_test
  SOURCES symmetry_test.cpp indexing_test.cpp crc32_test.cpp sha256_test.cpp table_test.cpp mapped_files_test.cpp
  LIBS isoplane_runtime isoplane_tablegen isoplane_volume ZLIB::ZLIB)
# The C API against the C++ one.
isoplane_add_test(runtime_c_api_test
  SOURCES isoplane_c_test.cpp
  LIBS isoplane_runtime isoplane_tablegen)
# The decompressed-table cache: hits, damaged files, unwritable folders, concurrent processes.
isoplane_add_test(runtime_table_cache_test
  SOURCES table_cache_test.cpp table_cache_hostile_test.cpp
  LIBS isoplane_runtime isoplane_tablegen)

# The format's second, independent reader (runtime/reference_reader.py, written from the
# SPEC alone) against the runtime's C API, through ctypes, which needs a shared library: the
# runtime's objects linked as one for this test only.
add_library(isoplane_runtime_ctypes MODULE $<TARGET_OBJECTS:isoplane_runtime_objects>)
target_link_libraries(isoplane_runtime_ctypes PRIVATE isoplane_zstd Threads::Threads)
add_executable(make_reference_tables make_reference_tables.cpp)
target_link_libraries(make_reference_tables PRIVATE isoplane_tablegen)
if(TARGET isoplane_entry_error)
  target_link_libraries(make_reference_tables PRIVATE isoplane_entry_error)
  target_compile_definitions(make_reference_tables PRIVATE ISOPLANE_HAVE_ENTRY_ERROR)
endif()
set(reference_tables ${CMAKE_CURRENT_BINARY_DIR}/reference_tables)
add_test(NAME reference_tables_setup
  COMMAND ${CMAKE_COMMAND} -E env ISOPLANE_TABLE_CACHE=off
          sh -c "rm -rf '${reference_tables}' && mkdir -p '${reference_tables}' && '$<TARGET_FILE:make_reference_tables>' '${reference_tables}' 6")
set_tests_properties(reference_tables_setup PROPERTIES FIXTURES_SETUP reference_tables TIMEOUT 1200)
# The golden files: the corpus of tests/formats/data/table (good and damaged), the standard set
# r = 2..6 regenerated (its SHA-256 checked against tables/MANIFEST.tsv) and any standard file
# already in tables/generated; plus one table of every scheme and method, a raw file, a scene
# subset and an entry-errors file.
add_test(NAME reference_reader_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/reference_reader_test.py
          --lib $<TARGET_FILE:isoplane_runtime_ctypes>
          --reader ${PROJECT_SOURCE_DIR}/runtime/reference_reader.py
          --spec ${PROJECT_SOURCE_DIR}/runtime/SPEC.md
          --manifest ${PROJECT_SOURCE_DIR}/tables/MANIFEST.tsv --require-golden 15
          --also ${PROJECT_SOURCE_DIR}/tables/generated
          ${PROJECT_SOURCE_DIR}/tests/formats/data/table ${reference_tables})
set_tests_properties(reference_reader_test PROPERTIES FIXTURES_REQUIRED reference_tables TIMEOUT 1200
  ENVIRONMENT "ISOPLANE_CACHE_DIR=${CMAKE_BINARY_DIR}/test-table-cache")
if(ISOPLANE_TEST_HOST_ENV)
  set_property(TEST reference_reader_test APPEND PROPERTY ENVIRONMENT ${ISOPLANE_TEST_HOST_ENV})
endif()
# What the table cache checks before it trusts an entry (owner, mode, size, key, checksum tier).
isoplane_add_test(runtime_table_cache_acceptance_test
  SOURCES table_cache_acceptance_test.cpp
  LIBS isoplane_runtime isoplane_tablegen)
# The same rules as Table::open meets them: replaced entries, new keys, no unverified sharing.
isoplane_add_test(runtime_table_cache_open_test
  SOURCES table_cache_open_test.cpp
  LIBS isoplane_runtime isoplane_tablegen)
# How the symmetries carry normals, against the matrices written out.
isoplane_add_test(runtime_symmetry_normals_test SOURCES symmetry_normals_test.cpp LIBS isoplane_runtime)
