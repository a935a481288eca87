# SPDX-License-Identifier: BSD-3-Clause
# The standard table locator shared by isorender and the render benchmark: finds a standard table
# in the search order of table_locator.h and builds a missing one in-process with the tablegen library.
add_library(isoplane_table_locator STATIC ${CMAKE_CURRENT_LIST_DIR}/table_locator.cpp)
target_include_directories(isoplane_table_locator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(isoplane_table_locator PUBLIC isoplane_tablegen isoplane_file_io)
