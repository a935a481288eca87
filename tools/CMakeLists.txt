# One tools/<name>.cmake per command-line program, so that each program's build lines sit with it.
file(GLOB tool_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
list(SORT tool_files)
foreach(f ${tool_files})
  include(${f})
endforeach()
