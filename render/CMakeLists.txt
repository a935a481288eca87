# The renderer library (its sources in render/sources.cmake), the reference ray caster, the image
# metrics and the scene tuples.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sources.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/sources.cmake)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/reference/CMakeLists.txt)
  add_subdirectory(reference)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/metrics/CMakeLists.txt)
  add_subdirectory(metrics)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/scene/CMakeLists.txt)
  add_subdirectory(scene)
endif()
