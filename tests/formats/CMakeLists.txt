# Tests of formats/: one executable per format.
isoplane_add_test(volume_test
  SOURCES volume_readers_test.cpp volume_errors_test.cpp volume_shared_data_test.cpp
          volume_hdf5_test.cpp volume_builtin_test.cpp
  LIBS isoplane_volume)
