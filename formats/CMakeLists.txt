# Each on-disk format lives in its own folder with its SPEC.md, reader and writer.
foreach(part table volume image)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
