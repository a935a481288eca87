# SPDX-License-Identifier: BSD-3-Clause
# The runtime: standard library and zstd only. It reads table files: their spec (SPEC.md), layout
# (table_layout.h) and reader live here; formats/table/ holds the writer and the HDF5 interchange.
#
# The sources are compiled once, with hidden visibility (only ISOPLANE_API names leave a shared
# library), into isoplane_runtime_objects, and linked from there into
#   - isoplane_runtime: static, what the rest of this tree links (tablegen, render and the tools
#     also use internals that a shared library hides);
#   - with BUILD_SHARED_LIBS=ON, isoplane_runtime_shared: libisoplane.so for other programs.
# The installed and exported library (isoplane::runtime, libisoplane) is the shared one when
# BUILD_SHARED_LIBS is ON and the static one otherwise.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The checked-in version header must say what the project says.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/isoplane_version.h version_lines REGEX "#define ISOPLANE_VERSION_(MAJOR|MINOR|PATCH) ")
string(REGEX REPLACE ".*MAJOR ([0-9]+).*MINOR ([0-9]+).*PATCH ([0-9]+).*" "\\1.\\2.\\3" header_version "${version_lines}")
if(NOT header_version VERSION_EQUAL PROJECT_VERSION)
  message(FATAL_ERROR "runtime/isoplane_version.h says ${header_version}, the project says ${PROJECT_VERSION}: update the header")
endif()

add_library(isoplane_runtime_objects OBJECT
  names.cpp
  symmetry.cpp
  indexing.cpp
  crc32.cpp
  table.cpp
  sha256.cpp
  table_cache.cpp
  table_cache_io.cpp
  version.cpp
  isoplane_c.cpp
  table_reader.cpp)
set_target_properties(isoplane_runtime_objects PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON POSITION_INDEPENDENT_CODE ON)
target_include_directories(isoplane_runtime_objects PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(isoplane_runtime_objects PRIVATE isoplane_zstd)

# The C++ standard library as the C++ compiler links it (stdc++ for GCC, c++ for clang's libc++),
# and libm: a static libisoplane is C++ inside, and a C program's link (project(x LANGUAGES C))
# adds neither by itself.
set(ISOPLANE_CXX_RUNTIME stdc++)
foreach(lib stdc++ c++)
  if(lib IN_LIST CMAKE_CXX_IMPLICIT_LINK_LIBRARIES)
    set(ISOPLANE_CXX_RUNTIME ${lib})
    break()
  endif()
endforeach()

add_library(isoplane_runtime STATIC $<TARGET_OBJECTS:isoplane_runtime_objects>)
target_include_directories(isoplane_runtime PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(isoplane_runtime PUBLIC
  $<BUILD_INTERFACE:isoplane_zstd> $<INSTALL_INTERFACE:isoplane::zstd> Threads::Threads
  $<INSTALL_INTERFACE:${ISOPLANE_CXX_RUNTIME}> $<INSTALL_INTERFACE:m>)

if(BUILD_SHARED_LIBS)
  add_library(isoplane_runtime_shared SHARED $<TARGET_OBJECTS:isoplane_runtime_objects>)
  target_include_directories(isoplane_runtime_shared PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(isoplane_runtime_shared PRIVATE isoplane_zstd Threads::Threads)
  # 0.x: any minor version may change the ABI, so the SONAME carries major.minor.
  set_target_properties(isoplane_runtime_shared PROPERTIES
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  set(package_library isoplane_runtime_shared)
  set(ISOPLANE_PACKAGE_SHARED ON)
else()
  set(package_library isoplane_runtime)
  set(ISOPLANE_PACKAGE_SHARED OFF)
endif()
set_target_properties(${package_library} PROPERTIES OUTPUT_NAME isoplane EXPORT_NAME runtime)
add_library(isoplane::runtime ALIAS ${package_library})

set(public_headers isoplane.h isoplane_c.h isoplane_export.h isoplane_version.h)
install(FILES ${public_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/isoplane)
install(TARGETS ${package_library} EXPORT isoplaneTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/isoplane)
install(EXPORT isoplaneTargets NAMESPACE isoplane:: DESTINATION ${cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/isoplaneConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/isoplaneConfig.cmake INSTALL_DESTINATION ${cmake_dir})
# 0.x: minor versions are not compatible with each other.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/isoplaneConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/isoplaneConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/isoplaneConfigVersion.cmake
  DESTINATION ${cmake_dir})

# pkg-config: relative to the .pc file, so that the installed tree can be moved. A static
# library's dependencies go into Libs, since without a shared library there is nothing for
# them to be private to; pkg-config --libs then links a C program as it is.
string(REGEX REPLACE "[^/]+" ".." pc_up "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
else()
  set(PC_PREFIX "\${pcfiledir}/${pc_up}")
endif()
# An install folder as the .pc file spells it: as given when absolute, else under ${prefix}.
function(isoplane_pc_dir out dir)
  if(IS_ABSOLUTE "${dir}")
    set(${out} "${dir}" PARENT_SCOPE)
  else()
    set(${out} "\${prefix}/${dir}" PARENT_SCOPE)
  endif()
endfunction()
isoplane_pc_dir(PC_LIBDIR_FULL "${CMAKE_INSTALL_LIBDIR}")
isoplane_pc_dir(PC_INCLUDEDIR_FULL "${CMAKE_INSTALL_INCLUDEDIR}")
if(ISOPLANE_PACKAGE_SHARED)
  set(PC_LIBS "-L\${libdir} -lisoplane")
  set(PC_LIBS_PRIVATE "-lzstd -l${ISOPLANE_CXX_RUNTIME} -lm -pthread")
else()
  set(PC_LIBS "-L\${libdir} -lisoplane -lzstd -l${ISOPLANE_CXX_RUNTIME} -lm -pthread")
  set(PC_LIBS_PRIVATE "")
endif()
configure_file(${PROJECT_SOURCE_DIR}/cmake/isoplane.pc.in ${CMAKE_CURRENT_BINARY_DIR}/isoplane.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/isoplane.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
