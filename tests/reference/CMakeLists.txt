isoplane_add_test(test_metrics SOURCES metrics_test.cpp LIBS isoplane_metrics)
if(TARGET isoplane_reference)
  isoplane_add_test(test_reference SOURCES cubic_root_test.cpp central_gradient_test.cpp reference_render_test.cpp
                    LIBS isoplane_reference isoplane_metrics)
endif()
# The command-line wrappers, run as a user would.
if(TARGET isocompare AND TARGET isoref)
  isoplane_add_test(test_reference_tools SOURCES tools_test.cpp LIBS isoplane_image isoplane_metrics)
  target_compile_definitions(test_reference_tools PRIVATE
    ISOCOMPARE_EXE="$<TARGET_FILE:isocompare>" ISOREF_EXE="$<TARGET_FILE:isoref>")
  add_dependencies(test_reference_tools isocompare isoref)
endif()
