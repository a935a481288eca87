# One bench/<name>.cmake per benchmark program; each prints JSON lines.
file(GLOB bench_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
list(SORT bench_files)
foreach(f ${bench_files})
  include(${f})
endforeach()
