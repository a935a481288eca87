# SPDX-License-Identifier: BSD-3-Clause
# isorender-mpi: the distributed renderer, built only where MPI is found (Debian: libopenmpi-dev).
find_package(MPI QUIET COMPONENTS C)
if(MPI_C_FOUND AND TARGET isoplane_distributed_mpi)
  add_executable(isorender-mpi ${CMAKE_CURRENT_LIST_DIR}/isorender_mpi.cpp ${CMAKE_CURRENT_LIST_DIR}/mpi_agreement.cpp
                 ${CMAKE_CURRENT_LIST_DIR}/mpi_liveness.cpp)
  target_link_libraries(isorender-mpi PRIVATE isoplane_distributed_mpi isoplane_render isoplane_volume isoplane_image
                        isoplane_runtime isoplane_standard_tables isoplane_cli MPI::MPI_C)
  # The C API from C++: without these, mpi.h pulls in the deprecated C++ bindings and their library.
  target_compile_definitions(isorender-mpi PRIVATE OMPI_SKIP_MPICXX=1 MPICH_SKIP_MPICXX=1)
  set(ISOPLANE_HAVE_MPI ON CACHE INTERNAL "isorender-mpi is built")
else()
  message(STATUS "MPI not found: isorender-mpi and its tests are not built")
  set(ISOPLANE_HAVE_MPI OFF CACHE INTERNAL "isorender-mpi is built")
endif()
