# SPDX-License-Identifier: BSD-3-Clause
# Tests of the CPU traversal's units (render/cpu/), each against its own contract on a traversal
# set up by hand (cpu_scene.h).
isoplane_add_test(render_cpu_test
  SOURCES volume_scan_test.cpp block_above_test.cpp kept_cells_test.cpp occlusion_test.cpp refinement_test.cpp
          surface_collection_test.cpp band_loop_test.cpp composite_over_test.cpp layered_band_loop_test.cpp
          second_sheets_test.cpp
          ../test_tables.cpp
  LIBS isoplane_render isoplane_tablegen)
isoplane_add_test(render_cpu_magnified_shading_test
  SOURCES magnified_shading_test.cpp ../test_tables.cpp
  LIBS isoplane_render isoplane_tablegen isoplane_reference isoplane_metrics)
# A cut cell's plane from its real samples (render/cpu/cut_cell_plane.h).
isoplane_add_test(render_cpu_cut_cell_plane_test SOURCES cut_cell_plane_test.cpp LIBS isoplane_render)
# The AVX2 cut masks against FragmentCut::mask (render/cpu/cut_masks_avx2.h).
isoplane_add_test(render_cpu_cut_masks_avx2_test SOURCES cut_masks_avx2_test.cpp LIBS isoplane_render)
# The coverage composite's eight plane offsets a vector against planeOffset
# (render/cpu/composite_coverage_offsets_avx2.h).
isoplane_add_test(render_cpu_composite_coverage_offsets_avx2_test SOURCES composite_coverage_offsets_avx2_test.cpp
                  LIBS isoplane_render)
# Plane offsets gathered and computed several cells a vector (render/cpu/pending_plane_offsets.h).
isoplane_add_test(render_cpu_pending_plane_offsets_test SOURCES pending_plane_offsets_test.cpp LIBS isoplane_render)
# Which blocks' back sides a cut frame skips (render/cpu/cut_fragment_plan.h).
isoplane_add_test(render_cpu_cut_fragment_plan_test SOURCES cut_fragment_plan_test.cpp LIBS isoplane_render)
# The eight-lane magnified shading kernels and second-sheet test against the four-lane ones
# (render/cpu/magnified_shading_avx2.h, render/cpu/second_sheets_avx2.h).
isoplane_add_test(render_cpu_magnified_shading_avx2_test SOURCES magnified_shading_avx2_test.cpp LIBS isoplane_render)
isoplane_add_test(render_cpu_second_sheets_avx2_test SOURCES second_sheets_avx2_test.cpp LIBS isoplane_render)
# The fragment colours eight at a time against the one-fragment form (render/cpu/fragment_colors_avx2.h).
isoplane_add_test(render_cpu_fragment_colors_avx2_test SOURCES fragment_colors_avx2_test.cpp LIBS isoplane_render)
# A perspective box's prepared entries and their shapes made together (render/cpu/box_entries.h).
isoplane_add_test(render_cpu_box_entries_test SOURCES box_entries_test.cpp LIBS isoplane_render)
