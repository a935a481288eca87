# SPDX-License-Identifier: BSD-3-Clause
# Tests of formats/volume/'s registries: the format rows (one file of every format) and the
# sample type rows.
isoplane_add_test(volume_registry_test
  SOURCES registry_test.cpp scalar_type_test.cpp
  LIBS isoplane_volume)
add_dependencies(volume_registry_test isoplane-hdf5-check)  # the HDF5 reader's child process
if(ISOPLANE_HAVE_GDCM)
  find_package(GDCM REQUIRED)  # its imported targets are per folder
  target_link_libraries(volume_registry_test PRIVATE gdcmMSFF)
  target_compile_definitions(volume_registry_test PRIVATE ISOPLANE_HAVE_GDCM=1)
else()
  target_compile_definitions(volume_registry_test PRIVATE ISOPLANE_HAVE_GDCM=0)
endif()
isoplane_add_test(volume_sample_step_test SOURCES sample_step_test.cpp LIBS isoplane_volume)
