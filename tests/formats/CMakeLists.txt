# SPDX-License-Identifier: BSD-3-Clause
# Tests of formats/: one executable per format; tests/formats/volume/ and table/ mirror
# formats/volume/ and formats/table/.
isoplane_add_test(volume_test
  SOURCES volume/readers_test.cpp volume/volume_errors_test.cpp volume/volume_shared_data_test.cpp
          volume/hdf5_reader_test.cpp volume/builtin_test.cpp volume/npy_reader_test.cpp volume/orientation_test.cpp
  LIBS isoplane_volume)
add_dependencies(volume_test isoplane-hdf5-check)  # the HDF5 reader's child process

# DICOM series, written by GDCM in the test (formats/volume/dicom.h); GDCM is required by
# scripts/build.sh, so CI runs it.
if(ISOPLANE_HAVE_GDCM)
  find_package(GDCM REQUIRED)  # its imported targets are per folder
  isoplane_add_test(volume_dicom_test
    SOURCES volume/dicom_test.cpp
    LIBS isoplane_volume gdcmMSFF)
else()
  message(STATUS "GDCM not found: volume_dicom_test is not built (scripts/setup.sh installs libgdcm-dev)")
endif()

# Table format: golden and corrupted files (tests/formats/data/table/, written by make_table_corpus).
add_executable(make_table_corpus make_table_corpus.cpp)
target_link_libraries(make_table_corpus PRIVATE isoplane_tablegen)
isoplane_add_test(table_format_test
  SOURCES table_format_test.cpp
  LIBS isoplane_tablegen)
isoplane_add_test(table_hdf5_test
  SOURCES table/table_hdf5_test.cpp
  LIBS isoplane_table_hdf5 isoplane_tablegen)
target_include_directories(table_hdf5_test PRIVATE ${HDF5_C_INCLUDE_DIRS})

# The atomic writer shared by every format: destinations, the file size limit, signals.
isoplane_add_test(file_io_test
  SOURCES file_io_test.cpp
  LIBS isoplane_file_io)

add_subdirectory(image)
add_subdirectory(volume)
