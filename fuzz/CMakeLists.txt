# libFuzzer targets, one per parser (run: fuzz_volume_nrrd -max_total_time=60 CORPUS_DIR).
# libFuzzer ships with clang only. The parsers' sources are compiled into each target with
# coverage instrumentation rather than linked from the uninstrumented libraries.
if(CMAKE_CXX_COMPILER_ID MATCHES Clang)
  set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer -g)
  set(volume_dir ${PROJECT_SOURCE_DIR}/formats/volume)
  foreach(target fuzz_volume_nrrd fuzz_volume_nifti)
    add_executable(${target} ${CMAKE_CURRENT_SOURCE_DIR}/${target}.cpp
      ${volume_dir}/nrrd_header.cpp ${volume_dir}/nifti.cpp ${volume_dir}/sample_io.cpp
      ${volume_dir}/volume.cpp ${volume_dir}/nrrd_reader.cpp ${volume_dir}/hdf5_reader.cpp)
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR} ${HDF5_C_INCLUDE_DIRS})
    target_compile_options(${target} PRIVATE ${fuzz_flags})
    target_link_options(${target} PRIVATE ${fuzz_flags})
    target_link_libraries(${target} PRIVATE ZLIB::ZLIB ${HDF5_C_LIBRARIES})
  endforeach()
endif()

# The table reader, with the runtime's sources instrumented alike
# (seed corpus: tests/formats/data/table/).
if(CMAKE_CXX_COMPILER_ID MATCHES Clang)
  add_executable(fuzz_table_reader ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_table_reader.cpp
    ${PROJECT_SOURCE_DIR}/formats/table/table_reader.cpp ${PROJECT_SOURCE_DIR}/runtime/table.cpp
    ${PROJECT_SOURCE_DIR}/runtime/indexing.cpp ${PROJECT_SOURCE_DIR}/runtime/symmetry.cpp
    ${PROJECT_SOURCE_DIR}/runtime/crc32.cpp ${PROJECT_SOURCE_DIR}/runtime/names.cpp)
  target_include_directories(fuzz_table_reader PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(fuzz_table_reader PRIVATE ${fuzz_flags})
  target_link_options(fuzz_table_reader PRIVATE ${fuzz_flags})
  target_link_libraries(fuzz_table_reader PRIVATE PkgConfig::ZSTD)
endif()
