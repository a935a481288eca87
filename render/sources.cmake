# The renderer library: paper sections 3 to 5 (isorender issue) and the fast traversal (issue 5).
add_library(isoplane_render STATIC
  ${CMAKE_CURRENT_LIST_DIR}/view.cpp
  ${CMAKE_CURRENT_LIST_DIR}/shading.cpp
)
target_include_directories(isoplane_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(isoplane_render PUBLIC isoplane_runtime isoplane_volume isoplane_image Threads::Threads)
