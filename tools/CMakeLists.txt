# SPDX-License-Identifier: BSD-3-Clause
# One tools/<name>.cmake per command-line program (and per library the programs share), so that
# each program's build lines sit with it. A new program gets its .cmake file and a line here.
include(${CMAKE_CURRENT_SOURCE_DIR}/cli.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/tablegen.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/tableinfo.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/tableaudit.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/tableh5.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/tableerror.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/volinfo.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/isorender.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/isorender_mpi.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/isoref.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/isocompare.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/hdf5_check.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/isoview.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/install.cmake)
