# SPDX-License-Identifier: BSD-3-Clause
# One bench/<name>.cmake per benchmark program (each prints JSON lines); a new one gets a line here.
include(${CMAKE_CURRENT_SOURCE_DIR}/tablegen.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/table_open.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/table_error.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/render.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/png_write.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/memory.cmake)
