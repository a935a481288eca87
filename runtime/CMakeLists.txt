# The runtime: standard library and zstd only. The table reader's source sits in formats/table/
# beside the format's spec, and is compiled into this library.
add_library(isoplane_runtime STATIC
  names.cpp
  symmetry.cpp
  indexing.cpp
  crc32.cpp
  table.cpp
  ${PROJECT_SOURCE_DIR}/formats/table/table_reader.cpp)
target_include_directories(isoplane_runtime PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(isoplane_runtime PUBLIC PkgConfig::ZSTD Threads::Threads)
