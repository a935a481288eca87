# Header-only helpers below every other layer, standard library only: the thread pool.
add_library(isoplane_parallel INTERFACE)
target_include_directories(isoplane_parallel INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(isoplane_parallel INTERFACE Threads::Threads)
