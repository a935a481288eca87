# SPDX-License-Identifier: BSD-3-Clause
# The hostile-input corpus (cases.txt, files/): each case a tool command that must exit with its
# status and message, never by a signal, within 60 s and bounded memory.
isoplane_add_test(hostile_inputs_test
  SOURCES hostile_test.cpp
  LIBS isoplane_runtime)
target_compile_definitions(hostile_inputs_test PRIVATE
  HOSTILE_BIN_DIR="$<TARGET_FILE_DIR:isorender>" HOSTILE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_dependencies(hostile_inputs_test isorender isoref isocompare volinfo tablegen tableinfo tableaudit tableh5
  runtime_c_api_test
  isoplane-hdf5-check)
