# SPDX-License-Identifier: BSD-3-Clause
# Tests of the reference ray caster (render/reference/).
isoplane_add_test(test_reference SOURCES cubic_root_test.cpp central_gradient_test.cpp reference_render_test.cpp
                  LIBS isoplane_reference isoplane_metrics)
# The command-line wrappers isoref and isocompare, run as a user would.
isoplane_add_test(test_reference_tools SOURCES tools_test.cpp LIBS isoplane_image isoplane_metrics)
target_compile_definitions(test_reference_tools PRIVATE
  ISOCOMPARE_EXE="$<TARGET_FILE:isocompare>" ISOREF_EXE="$<TARGET_FILE:isoref>")
add_dependencies(test_reference_tools isocompare isoref)
