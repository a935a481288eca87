# SPDX-License-Identifier: BSD-3-Clause
# What every command-line program shares: the option parser, exit statuses, progress line, JSON
# writer (common/json.h) and the check that no output replaces an input (tools/cli.h, output_paths.h).
add_library(isoplane_cli STATIC ${CMAKE_CURRENT_LIST_DIR}/cli.cpp ${CMAKE_CURRENT_LIST_DIR}/output_paths.cpp)
target_link_libraries(isoplane_cli PUBLIC isoplane_runtime isoplane_json)
