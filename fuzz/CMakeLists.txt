# SPDX-License-Identifier: BSD-3-Clause
# libFuzzer targets, one per parser and one for the PNG encoder (scripts/fuzz.sh builds and runs them all; seeds in
# fuzz/corpus/<target>/). libFuzzer ships with clang only. The parsers' sources are compiled
# into object libraries with coverage and sanitizer instrumentation, rather than linked from the
# uninstrumented libraries; -fno-sanitize-recover makes every UBSan report a finding.
if(CMAKE_CXX_COMPILER_ID MATCHES Clang)
  set(fuzz_compile -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
  set(fuzz_link -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
  set(src ${PROJECT_SOURCE_DIR})

  function(fuzz_objects name)
    add_library(${name} OBJECT ${ARGN})
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${HDF5_C_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})
    target_compile_options(${name} PRIVATE ${fuzz_compile})
    target_compile_definitions(${name} PRIVATE ${HDF5_C_DEFINITIONS}
      ISOPLANE_GENERATOR_VERSION="${ISOPLANE_GENERATOR_VERSION}")
    target_link_libraries(${name} PRIVATE PkgConfig::ZSTD PNG::PNG ZLIB::ZLIB Eigen3::Eigen)
  endfunction()
  fuzz_objects(fuzz_runtime_objs ${src}/runtime/table_reader.cpp ${src}/runtime/table.cpp ${src}/runtime/table_cache.cpp
    ${src}/runtime/table_cache_io.cpp ${src}/runtime/indexing.cpp ${src}/runtime/symmetry.cpp ${src}/runtime/crc32.cpp ${src}/runtime/names.cpp
    ${src}/runtime/sha256.cpp)
  fuzz_objects(fuzz_volume_objs ${src}/formats/volume/nrrd_header.cpp ${src}/formats/volume/nifti.cpp
    ${src}/formats/volume/sample_io.cpp ${src}/formats/volume/volume.cpp ${src}/formats/volume/nrrd_reader.cpp
    ${src}/formats/volume/hdf5_reader.cpp ${src}/formats/volume/npy_reader.cpp)
  fuzz_objects(fuzz_image_objs ${src}/formats/image/png_read.cpp ${src}/formats/image/raw_rgba.cpp
    ${src}/formats/file_io.cpp)

  # fuzz_add(NAME OBJECTS... [LIBS ...])
  function(fuzz_add name)
    cmake_parse_arguments(F "" "" "OBJECTS;LIBS" ${ARGN})
    set(objects)
    foreach(o ${F_OBJECTS})
      list(APPEND objects $<TARGET_OBJECTS:${o}>)
    endforeach()
    add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp ${objects})
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${HDF5_C_INCLUDE_DIRS})
    target_compile_options(${name} PRIVATE ${fuzz_compile})
    target_link_options(${name} PRIVATE ${fuzz_link})
    target_link_libraries(${name} PRIVATE ${F_LIBS} PkgConfig::ZSTD ZLIB::ZLIB Threads::Threads)
  endfunction()

  fuzz_add(fuzz_table_reader OBJECTS fuzz_runtime_objs)
  fuzz_add(fuzz_table_lookup OBJECTS fuzz_runtime_objs)
  fuzz_add(fuzz_table_cache OBJECTS fuzz_runtime_objs)
  fuzz_add(fuzz_volume_nrrd OBJECTS fuzz_volume_objs LIBS ${HDF5_C_LIBRARIES})
  fuzz_add(fuzz_volume_nifti OBJECTS fuzz_volume_objs LIBS ${HDF5_C_LIBRARIES})
  fuzz_add(fuzz_volume_hdf5 OBJECTS fuzz_volume_objs LIBS ${HDF5_C_LIBRARIES})
  fuzz_objects(fuzz_table_hdf5_objs ${src}/formats/table/table_hdf5.cpp ${src}/formats/table/table_writer.cpp
    ${src}/formats/file_io.cpp)
  fuzz_add(fuzz_table_hdf5 OBJECTS fuzz_table_hdf5_objs fuzz_runtime_objs LIBS ${HDF5_C_LIBRARIES})
  fuzz_add(fuzz_volume_npy OBJECTS fuzz_volume_objs LIBS ${HDF5_C_LIBRARIES})
  fuzz_add(fuzz_image_png OBJECTS fuzz_image_objs LIBS PNG::PNG)
  fuzz_add(fuzz_image_raw OBJECTS fuzz_image_objs LIBS PNG::PNG)
  fuzz_objects(fuzz_png_deflate_objs ${src}/formats/image/png_deflate.cpp)
  fuzz_add(fuzz_png_deflate OBJECTS fuzz_png_deflate_objs)
  add_executable(fuzz_manifest ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_manifest.cpp ${src}/tablegen/manifest.cpp
    ${src}/runtime/names.cpp)
  target_include_directories(fuzz_manifest PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_options(fuzz_manifest PRIVATE ${fuzz_compile})
  target_link_options(fuzz_manifest PRIVATE ${fuzz_link})
  # The scene path: tuples, table writer and reader instrumented; the table generator (plane
  # fits through Eigen) linked from its library, which only computes what the path consumes.
  add_executable(fuzz_scene_table ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_scene_table.cpp
    $<TARGET_OBJECTS:fuzz_runtime_objs> $<TARGET_OBJECTS:fuzz_volume_objs>
    ${src}/render/scene/scene_tuples.cpp ${src}/render/quantize.cpp ${src}/formats/table/table_writer.cpp
    ${src}/formats/file_io.cpp)
  target_include_directories(fuzz_scene_table PRIVATE ${PROJECT_SOURCE_DIR} ${HDF5_C_INCLUDE_DIRS})
  target_compile_options(fuzz_scene_table PRIVATE ${fuzz_compile})
  target_compile_definitions(fuzz_scene_table PRIVATE ISOPLANE_GENERATOR_VERSION="${ISOPLANE_GENERATOR_VERSION}")
  target_link_options(fuzz_scene_table PRIVATE ${fuzz_link})
  target_link_libraries(fuzz_scene_table PRIVATE isoplane_tablegen ${HDF5_C_LIBRARIES} PkgConfig::ZSTD
    ZLIB::ZLIB Eigen3::Eigen Threads::Threads)
endif()

# The seed corpus and the hostile corpus's crafted files are written by this generator (with any
# compiler; see make_corpus.cpp for the command).
add_executable(make_corpus ${CMAKE_CURRENT_SOURCE_DIR}/make_corpus.cpp)
target_include_directories(make_corpus PRIVATE ${PROJECT_SOURCE_DIR} ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(make_corpus PRIVATE isoplane_tablegen isoplane_image ZLIB::ZLIB ${HDF5_C_LIBRARIES})
