# SPDX-License-Identifier: BSD-3-Clause
# Writing table files, and the HDF5 interchange. The format's spec, layout and reader belong to
# the runtime (runtime/SPEC.md, runtime/table_layout.h, runtime/table_reader.h).
add_library(isoplane_table_writer STATIC table_writer.cpp)
target_link_libraries(isoplane_table_writer PUBLIC isoplane_runtime isoplane_file_io)
target_compile_definitions(isoplane_table_writer PRIVATE ISOPLANE_GENERATOR_VERSION="${ISOPLANE_GENERATOR_VERSION}")

add_library(isoplane_table_hdf5 STATIC table_hdf5.cpp)
target_include_directories(isoplane_table_hdf5 PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(isoplane_table_hdf5 PUBLIC isoplane_table_writer ${HDF5_C_LIBRARIES})
