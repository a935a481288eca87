# SPDX-License-Identifier: BSD-3-Clause
# The distributed render as library code: slab plan, tile compositing over an exchange of
# collectives, the in-process exchange; and the MPI exchange, built only where MPI is found.
add_library(isoplane_distributed STATIC
  ${CMAKE_CURRENT_LIST_DIR}/slab_plan.cpp
  ${CMAKE_CURRENT_LIST_DIR}/tile_compositor.cpp
  ${CMAKE_CURRENT_LIST_DIR}/thread_exchange.cpp)
target_include_directories(isoplane_distributed PUBLIC ${PROJECT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(isoplane_distributed PUBLIC isoplane_render isoplane_image Threads::Threads)

find_package(MPI QUIET COMPONENTS C)
if(MPI_C_FOUND)
  add_library(isoplane_distributed_mpi STATIC ${CMAKE_CURRENT_LIST_DIR}/mpi_exchange.cpp)
  target_link_libraries(isoplane_distributed_mpi PUBLIC isoplane_distributed MPI::MPI_C)
  # The C API from C++: without these, mpi.h pulls in the deprecated C++ bindings and their library.
  target_compile_definitions(isoplane_distributed_mpi PUBLIC OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
endif()
