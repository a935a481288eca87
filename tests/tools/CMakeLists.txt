# The table tools run as programs: exit codes, messages and output formats.
isoplane_add_test(table_tools_test
  SOURCES table_tools_test.cpp
  LIBS isoplane_runtime)
target_compile_definitions(table_tools_test PRIVATE
  TABLEGEN_EXE="$<TARGET_FILE:tablegen>" TABLEINFO_EXE="$<TARGET_FILE:tableinfo>"
  TABLEAUDIT_EXE="$<TARGET_FILE:tableaudit>" TABLEH5_EXE="$<TARGET_FILE:tableh5>")
add_dependencies(table_tools_test tablegen tableinfo tableaudit tableh5)

isoplane_add_test(isorender_test
  SOURCES isorender_test.cpp
  LIBS isoplane_runtime)
target_compile_definitions(isorender_test PRIVATE ISORENDER_EXE="$<TARGET_FILE:isorender>")
add_dependencies(isorender_test isorender tablegen)
