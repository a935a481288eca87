# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.20)
project(isoplane VERSION 0.3.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(ISOPLANE_BUILD_TESTS "Build the Catch2 test suite" ON)
option(ISOPLANE_BUILD_BENCH "Build the benchmarks" ON)
option(ISOPLANE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ISOPLANE_WERROR "Treat warnings as errors" OFF)
# Only the runtime library, its headers and its CMake/pkg-config package: needs nothing but a
# C++17 compiler and zstd (no Eigen, Ceres, HDF5, PNG, zlib or Catch2), for renderers that only
# read tables. BUILD_SHARED_LIBS=ON installs a shared libisoplane instead of the static one.
option(ISOPLANE_RUNTIME_ONLY "Build and install only the runtime library" OFF)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Table bytes must not depend on the compiler's choice to fuse multiply-adds.
add_compile_options(-Wall -Wextra -ffp-contract=off)
# The minimum instruction set (x86-64-v2: SSE4.2, SSSE3, POPCNT; every x86-64 CPU since 2009).
# The runtime's look-up and the renderer's vector types (common/simd.h) use SSE4.1 where present
# and plain C++ with the same results elsewhere. v2 has no FMA, so float results do not depend on
# it. The value is ignored on other processors.
set(ISOPLANE_ARCH "x86-64-v2" CACHE STRING "-march value on x86-64 (empty: the compiler's default)")
if(ISOPLANE_ARCH AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_compile_options(-march=${ISOPLANE_ARCH})
endif()
# The plain C++ backend of common/simd.h even where SSE4.1 is there: a CI job builds it to check
# that both backends render the same images.
option(ISOPLANE_SIMD_SCALAR "Use the plain C++ backend of common/simd.h on every target" OFF)
if(ISOPLANE_SIMD_SCALAR)
  add_compile_definitions(ISOPLANE_SIMD_SCALAR)
endif()
if(ISOPLANE_WERROR)
  add_compile_options(-Werror)
endif()
if(ISOPLANE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
# zstd through pkg-config where there is one (PkgConfig::ZSTD is used beyond the runtime), else by
# name, so that a runtime-only build needs no pkg-config.
if(NOT ISOPLANE_RUNTIME_ONLY)
  find_package(PkgConfig REQUIRED)
else()
  find_package(PkgConfig QUIET)
endif()
if(PKG_CONFIG_FOUND)
  pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
endif()
add_library(isoplane_zstd INTERFACE)
if(TARGET PkgConfig::ZSTD)
  target_link_libraries(isoplane_zstd INTERFACE PkgConfig::ZSTD)
else()
  find_path(ISOPLANE_ZSTD_INCLUDE_DIR zstd.h REQUIRED)
  find_library(ISOPLANE_ZSTD_LIBRARY NAMES zstd REQUIRED)
  target_include_directories(isoplane_zstd INTERFACE ${ISOPLANE_ZSTD_INCLUDE_DIR})
  target_link_libraries(isoplane_zstd INTERFACE ${ISOPLANE_ZSTD_LIBRARY})
endif()

if(ISOPLANE_RUNTIME_ONLY)
  add_subdirectory(runtime)
  return()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)
find_package(PNG REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(Ceres QUIET)

# Version of the generator, recorded in every table file header. It moves only when generated
# tables change (the golden SHA-256s in tables/MANIFEST.tsv cover the header), not with the
# library's version: a release that leaves the tables alone ships the same bytes.
set(ISOPLANE_GENERATOR_VERSION "0.1.0")

add_subdirectory(common)
add_subdirectory(runtime)
add_subdirectory(formats)
add_subdirectory(tablegen)
add_subdirectory(render)
add_subdirectory(tools)
add_subdirectory(fuzz)  # libFuzzer targets; built only with clang
# The Python module (python/, docs/guide/python.md), when pybind11 is installed: built for and tested
# with ISOPLANE_PYTHON, Debian's interpreter by default (it has python3-numpy), not whichever
# python3 comes first on PATH.
option(ISOPLANE_BUILD_PYTHON "Build the Python module when pybind11 is found" ON)
set(ISOPLANE_PYTHON "/usr/bin/python3" CACHE FILEPATH "Python interpreter of the isoplane module")
if(ISOPLANE_BUILD_PYTHON AND EXISTS "${ISOPLANE_PYTHON}")
  set(PYTHON_EXECUTABLE "${ISOPLANE_PYTHON}")
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND)
    add_subdirectory(python)
  else()
    message(STATUS "pybind11 not found: the Python module is not built")
  endif()
endif()
if(ISOPLANE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(ISOPLANE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
