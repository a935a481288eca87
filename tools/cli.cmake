# What every command-line program shares: the option parser, exit statuses, progress line and
# JSON writer (tools/cli.h, tools/json.h).
add_library(isoplane_cli STATIC ${CMAKE_CURRENT_LIST_DIR}/cli.cpp ${CMAKE_CURRENT_LIST_DIR}/json.cpp
            ${CMAKE_CURRENT_LIST_DIR}/output_paths.cpp)
target_link_libraries(isoplane_cli PUBLIC isoplane_runtime)
