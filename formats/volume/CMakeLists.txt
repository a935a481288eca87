# Volume input (SPEC.md): NRRD, NIfTI-1, NumPy .npy, raw, HDF5, and the built-in test volumes.
add_library(isoplane_volume STATIC
  volume.cpp
  sample_io.cpp
  nrrd_header.cpp
  nrrd_reader.cpp
  nifti.cpp
  npy_reader.cpp
  hdf5_reader.cpp
  builtin.cpp
  slab.cpp
  volume_files.cpp)
target_include_directories(isoplane_volume PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(isoplane_volume PUBLIC ${HDF5_C_INCLUDE_DIRS})
target_compile_definitions(isoplane_volume PRIVATE ${HDF5_C_DEFINITIONS})
# Only runtime/isoplane.h (isoplane::Error, header-only) is used from the runtime.
target_link_libraries(isoplane_volume PUBLIC ZLIB::ZLIB ${HDF5_C_LIBRARIES})
