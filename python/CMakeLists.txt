# SPDX-License-Identifier: BSD-3-Clause
# The isoplane Python package (docs/guide/python.md), built against ISOPLANE_PYTHON (see the top-level
# CMakeLists.txt) into ${CMAKE_BINARY_DIR}/python/isoplane: the compiled module _isoplane and the
# package's Python files, so that PYTHONPATH=<build>/python makes `import isoplane` work.
pybind11_add_module(isoplane_python MODULE
  module.cpp
  table_binding.cpp
  volume_binding.cpp
  render_binding.cpp
  image_binding.cpp)
set_target_properties(isoplane_python PROPERTIES
  OUTPUT_NAME _isoplane
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/isoplane)
target_include_directories(isoplane_python PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(isoplane_python PRIVATE
  isoplane_render isoplane_reference isoplane_metrics isoplane_image isoplane_volume
  isoplane_standard_tables isoplane_tablegen isoplane_parallel isoplane_runtime
  isoplane_cli)  # the options' declarations (tools/render_args.h) check the keywords

include(GNUInstallDirs)
set(package_sources ${CMAKE_CURRENT_SOURCE_DIR}/isoplane/__init__.py ${CMAKE_CURRENT_SOURCE_DIR}/isoplane/__main__.py
                    ${CMAKE_CURRENT_SOURCE_DIR}/isoplane/_layer.py)
foreach(file ${package_sources})
  get_filename_component(name ${file} NAME)
  configure_file(${file} ${CMAKE_BINARY_DIR}/python/isoplane/${name} COPYONLY)
endforeach()

# Where `cmake --install` puts the package: ISOPLANE_PYTHON_INSTALL_DIR when given (relative:
# under the prefix); else the interpreter's own site-packages (platlib) when the prefix is the
# interpreter's (a venv's folder, or /usr/local for Debian's python3); else the
# lib/pythonX.Y/site-packages folder of the prefix, which the user then adds to PYTHONPATH.
set(ISOPLANE_PYTHON_INSTALL_DIR "" CACHE PATH "Folder the isoplane package is installed into (empty: see python/CMakeLists.txt)")
if(ISOPLANE_PYTHON_INSTALL_DIR)
  set(python_install_dir "${ISOPLANE_PYTHON_INSTALL_DIR}")
else()
  execute_process(COMMAND ${ISOPLANE_PYTHON} -c "
import os, sys, sysconfig
prefix = os.path.realpath(sys.argv[1])
if os.path.realpath(sysconfig.get_path('data')) == prefix:
    print(sysconfig.get_path('platlib'))
else:
    print(sysconfig.get_path('platlib', 'posix_prefix', {'base': prefix, 'platbase': prefix}))
" "${CMAKE_INSTALL_PREFIX}" OUTPUT_VARIABLE python_install_dir OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0 OR NOT python_install_dir)
    message(FATAL_ERROR "${ISOPLANE_PYTHON} could not name its site-packages folder: set ISOPLANE_PYTHON_INSTALL_DIR")
  endif()
endif()
if(NOT IS_ABSOLUTE "${python_install_dir}")
  set(python_install_dir "${CMAKE_INSTALL_PREFIX}/${python_install_dir}")
endif()
message(STATUS "The isoplane Python package installs into ${python_install_dir}")
# Under the prefix it is installed by a relative destination, so that `cmake --install --prefix P`
# moves it with the tools (and _paths.py, relative, stays right).
file(RELATIVE_PATH python_install_rel "${CMAKE_INSTALL_PREFIX}" "${python_install_dir}")
if(python_install_rel MATCHES "^\\.\\.")
  set(python_install_destination "${python_install_dir}")
else()
  set(python_install_destination "${python_install_rel}")
endif()

# _paths.py: the tools' folder and the installed table folder, relative to the package's folder.
function(isoplane_python_paths out_file package_dir tools_dir tables_dir)
  file(RELATIVE_PATH ISOPLANE_PY_TOOLS_REL "${package_dir}" "${tools_dir}")
  set(ISOPLANE_PY_TABLES_REL "")
  if(tables_dir)
    file(RELATIVE_PATH ISOPLANE_PY_TABLES_REL "${package_dir}" "${tables_dir}")
  endif()
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/isoplane/_paths.py.in ${out_file} @ONLY)
endfunction()
isoplane_python_paths(${CMAKE_BINARY_DIR}/python/isoplane/_paths.py ${CMAKE_BINARY_DIR}/python/isoplane
                      ${CMAKE_RUNTIME_OUTPUT_DIRECTORY} "")
isoplane_python_paths(${CMAKE_CURRENT_BINARY_DIR}/installed/_paths.py ${python_install_dir}/isoplane
                      ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/isoplane/tables)

install(TARGETS isoplane_python LIBRARY DESTINATION ${python_install_destination}/isoplane COMPONENT python)
install(FILES ${package_sources} ${CMAKE_CURRENT_BINARY_DIR}/installed/_paths.py
        DESTINATION ${python_install_destination}/isoplane COMPONENT python)

# The HDF5 reader's child process, found from the module's folder as ../bin.
add_dependencies(isoplane_python isoplane-hdf5-check)
