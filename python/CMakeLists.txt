# The isoplane Python module (docs/python.md), built against ISOPLANE_PYTHON (see the top-level
# CMakeLists.txt) into ${CMAKE_BINARY_DIR}/python: PYTHONPATH=<build>/python makes `import isoplane` work.
pybind11_add_module(isoplane_python MODULE
  module.cpp
  table_binding.cpp
  volume_binding.cpp
  render_binding.cpp
  image_binding.cpp)
set_target_properties(isoplane_python PROPERTIES
  OUTPUT_NAME isoplane
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_include_directories(isoplane_python PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(isoplane_python PRIVATE
  isoplane_render isoplane_reference isoplane_metrics isoplane_image isoplane_volume
  isoplane_table_locator isoplane_tablegen isoplane_parallel isoplane_runtime)
# The HDF5 reader's child process, found from the module's folder as ../bin.
add_dependencies(isoplane_python isoplane-hdf5-check)
