# Tests of runtime/: symmetry, indexing, checksums and look-ups.
isoplane_add_test(runtime_test
  SOURCES symmetry_test.cpp indexing_test.cpp crc32_test.cpp table_test.cpp mapped_files_test.cpp
  LIBS isoplane_runtime isoplane_tablegen isoplane_volume ZLIB::ZLIB)
# The C API against the C++ one.
isoplane_add_test(runtime_c_api_test
  SOURCES c_api_test.cpp
  LIBS isoplane_runtime isoplane_tablegen)
