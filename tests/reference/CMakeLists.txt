isoplane_add_test(test_metrics SOURCES metrics_test.cpp LIBS isoplane_metrics)
if(TARGET isoplane_reference)
  isoplane_add_test(test_reference SOURCES cubic_root_test.cpp reference_render_test.cpp
                    LIBS isoplane_reference isoplane_metrics)
endif()
