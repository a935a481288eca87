# SPDX-License-Identifier: BSD-3-Clause
# Tests of the reference ray caster (render/reference/).
isoplane_add_test(test_reference SOURCES cubic_root_test.cpp central_gradient_test.cpp reference_render_test.cpp
                  scene_tracer_test.cpp scene_rays_test.cpp
                  LIBS isoplane_reference isoplane_metrics)
