# SPDX-License-Identifier: BSD-3-Clause
# Volume input (SPEC.md): NRRD, NIfTI-1, NumPy .npy, raw, HDF5, and the built-in test volumes.
add_library(isoplane_volume STATIC
  volume.cpp
  registry.cpp
  sample_io.cpp
  nrrd_header.cpp
  nrrd_reader.cpp
  nifti.cpp
  npy_reader.cpp
  hdf5_reader.cpp
  builtin.cpp
  slab.cpp
  sample_step.cpp
  orientation.cpp
  dicom.cpp
  volume_files.cpp)
target_include_directories(isoplane_volume PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(isoplane_volume PUBLIC ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(isoplane_volume PRIVATE ${HDF5_C_DEFINITIONS})
# Only runtime/isoplane.h (isoplane::Error, header-only) is used from the runtime.
target_link_libraries(isoplane_volume PUBLIC ZLIB::ZLIB ${HDF5_C_LIBRARIES})

# DICOM series through GDCM (Debian: libgdcm-dev). Optional for a hand-made build; scripts/build.sh
# (and so CI) sets ISOPLANE_REQUIRE_GDCM.
option(ISOPLANE_REQUIRE_GDCM "Fail the configuration when GDCM (DICOM series) is missing" OFF)
if(ISOPLANE_REQUIRE_GDCM)
  find_package(GDCM REQUIRED)
else()
  find_package(GDCM QUIET)
endif()
if(GDCM_FOUND)
  target_compile_definitions(isoplane_volume PRIVATE ISOPLANE_HAVE_GDCM=1)
  # GDCM's libraries build their dictionaries when loaded (about 13 ms of CPU per process), so
  # they live in a module that dicom.cpp loads on the first DICOM file (dicom_slice.h); it sits
  # beside the tools, where helperFolders() looks, in the build and in an installation.
  add_library(isoplane_dicom_gdcm MODULE dicom_gdcm.cpp)
  target_include_directories(isoplane_dicom_gdcm PRIVATE ${PROJECT_SOURCE_DIR} ${GDCM_INCLUDE_DIRS})
  target_link_libraries(isoplane_dicom_gdcm PRIVATE gdcmMSFF)
  set_target_properties(isoplane_dicom_gdcm PROPERTIES PREFIX "lib" OUTPUT_NAME isoplane_dicom_gdcm
                        LIBRARY_OUTPUT_DIRECTORY "${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  add_dependencies(isoplane_volume isoplane_dicom_gdcm)
  include(GNUInstallDirs)
  install(TARGETS isoplane_dicom_gdcm LIBRARY DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT tools)
else()
  target_compile_definitions(isoplane_volume PRIVATE ISOPLANE_HAVE_GDCM=0)
  message(WARNING "GDCM not found (Debian: libgdcm-dev): DICOM series are not read (isorender DIR fails with a message)")
endif()
set(ISOPLANE_HAVE_GDCM ${GDCM_FOUND} CACHE INTERNAL "GDCM found: DICOM series are read")

# Where the HDF5 reader looks for its helper program (tools/hdf5_check.cmake) besides
# $ISOPLANE_LIBEXEC and the folder of the program or module that holds the reader.
include(GNUInstallDirs)
target_compile_definitions(isoplane_volume PRIVATE
  ISOPLANE_BUILD_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  ISOPLANE_INSTALL_BIN_DIR="${CMAKE_INSTALL_FULL_BINDIR}"
  ISOPLANE_INSTALL_LIBEXEC_DIR="${CMAKE_INSTALL_FULL_LIBEXECDIR}/isoplane")
target_link_libraries(isoplane_volume PUBLIC ${CMAKE_DL_LIBS})
