# SPDX-License-Identifier: BSD-3-Clause
# Tests of the renderer (render/), then of its subfolders.
isoplane_add_test(render_units_test
  SOURCES quantize_test.cpp composite_test.cpp intensity_table_test.cpp
          minmax_blocks_test.cpp fragment_masks_test.cpp schedule_test.cpp
  LIBS isoplane_render)
isoplane_add_test(render_central_gradient_test
  SOURCES central_gradient_test.cpp
  LIBS isoplane_render isoplane_reference)
isoplane_add_test(render_normal_shading_test
  SOURCES normal_shading_test.cpp
  LIBS isoplane_render)
# Image orientation against a right-handed viewer, worked out without the camera code.
isoplane_add_test(render_orientation_test
  SOURCES renderer_orientation_test.cpp test_tables.cpp
  LIBS isoplane_render isoplane_reference isoplane_image isoplane_tablegen)
target_compile_definitions(render_orientation_test PRIVATE ISORENDER_EXE="$<TARGET_FILE:isorender>")
add_dependencies(render_orientation_test isorender)
# Golden images of four small scenes (tests/render/golden/; how to update them: renderer_golden_test.cpp).
isoplane_add_test(render_golden_test
  SOURCES renderer_golden_test.cpp test_tables.cpp
  LIBS isoplane_render isoplane_image isoplane_tablegen)
isoplane_add_test(render_scene_test
  SOURCES renderer_scene_test.cpp test_tables.cpp
  LIBS isoplane_render isoplane_tablegen)
isoplane_add_test(render_surface_cells_test
  SOURCES surface_cells_test.cpp test_tables.cpp
  LIBS isoplane_render isoplane_tablegen)
if(TARGET isoplane_entry_error)  # built when Ceres is found
  isoplane_add_test(render_refine_test
    SOURCES renderer_refine_test.cpp test_tables.cpp
    LIBS isoplane_render isoplane_tablegen isoplane_entry_error)
endif()
add_subdirectory(camera)
add_subdirectory(plan)
add_subdirectory(metrics)
add_subdirectory(reference)
add_subdirectory(scene)
# Table answers that cannot be right, as RenderStats counts them.
isoplane_add_test(render_renderer_test
  SOURCES renderer_test.cpp
  LIBS isoplane_render isoplane_tablegen)
# A renderer reused between images draws each as a fresh one does.
isoplane_add_test(render_renderer_reuse_test
  SOURCES renderer_reuse_test.cpp test_tables.cpp
  LIBS isoplane_render isoplane_tablegen)
# The vector kernels in both backends of common/simd.h on one scene, bit for bit: simd_scene.cpp
# compiled once as it is and once with the plain C++ backend forced.
add_library(render_simd_scene_scalar OBJECT simd_scene.cpp)
target_compile_definitions(render_simd_scene_scalar PRIVATE ISOPLANE_TEST_SCALAR_SCENE)
target_link_libraries(render_simd_scene_scalar PRIVATE isoplane_render)
isoplane_add_test(render_simd_test
  SOURCES simd_test.cpp simd_scene.cpp $<TARGET_OBJECTS:render_simd_scene_scalar>
  LIBS isoplane_render)
add_subdirectory(ops)
add_subdirectory(distributed)
add_subdirectory(sequence)
add_subdirectory(stats)
add_subdirectory(cpu)
# The coverage operator's contracts: the footprint's bounds hold every covered pixel; crack
# closing fills exactly the pixels its rule names.
isoplane_add_test(render_coverage_bounds_test SOURCES coverage_bounds_test.cpp LIBS isoplane_render)
isoplane_add_test(render_coverage_cracks_test SOURCES coverage_cracks_test.cpp LIBS isoplane_render)
# What the kept surface cells are keyed by, and that a change of any of it collects them again.
isoplane_add_test(render_surface_cells_key_test SOURCES surface_cells_key_test.cpp LIBS isoplane_render)
isoplane_add_test(render_renderer_kept_cells_test
  SOURCES renderer_kept_cells_test.cpp test_tables.cpp
  LIBS isoplane_render isoplane_tablegen)
# The refinement's sub-cells: their view, their offsets, their masks in the parent's coordinates.
isoplane_add_test(render_coverage_subcell_test SOURCES coverage_subcell_test.cpp LIBS isoplane_render)
# Partial images replayed in visibility order, with N simulated parts in one process.
isoplane_add_test(render_partial_image_replay_test
  SOURCES partial_image_replay_test.cpp test_tables.cpp
  LIBS isoplane_render isoplane_tablegen)
isoplane_add_test(render_renderer_kept_quantization_test
  SOURCES renderer_kept_quantization_test.cpp test_tables.cpp
  LIBS isoplane_render isoplane_tablegen)
# Refinement's sub-cells, made again from their definition, against a one-cell render's records.
if(TARGET isoplane_entry_error)
  isoplane_add_test(render_refine_order_test
    SOURCES renderer_refine_order_test.cpp
    LIBS isoplane_render isoplane_tablegen isoplane_entry_error)
endif()
isoplane_add_test(render_composite_fill_test SOURCES composite_fill_test.cpp LIBS isoplane_render)
isoplane_add_test(render_quantize_clamp_test SOURCES quantize_clamp_test.cpp LIBS isoplane_render)
if(TARGET isoplane_entry_error)
  isoplane_add_test(render_refine_order_spacing_test
    SOURCES renderer_refine_order_spacing_test.cpp
    LIBS isoplane_render isoplane_tablegen isoplane_entry_error)
endif()
# Cut-aways: crops and clip planes, their cut fragments and caps, against images without a cut.
isoplane_add_test(render_cutaway_test
  SOURCES cutaway_test.cpp test_tables.cpp
  LIBS isoplane_render isoplane_reference isoplane_metrics isoplane_tablegen)
# A cap face's material map: every box's verdict that of its samples.
isoplane_add_test(render_cutaway_cap_material_test
  SOURCES cutaway_cap_material_test.cpp
  LIBS isoplane_render)
# The caps: every capped sub-sample the per-sub-sample test's, in one band or many.
isoplane_add_test(render_cutaway_caps_test
  SOURCES cutaway_caps_test.cpp
  LIBS isoplane_render)
# A block's cut rows: every cell's verdict the per-cell box test's.
isoplane_add_test(render_cutaway_rows_test
  SOURCES cutaway_rows_test.cpp
  LIBS isoplane_render)
# Cut-aways reading the kept surface cells: every view the bits of the volume scan's.
isoplane_add_test(render_cutaway_kept_test
  SOURCES cutaway_kept_test.cpp test_tables.cpp
  LIBS isoplane_render isoplane_tablegen)
# The perspective camera end to end: against the orthographic image, threads, an eye inside.
isoplane_add_test(render_renderer_perspective_test
  SOURCES renderer_perspective_test.cpp test_tables.cpp
  LIBS isoplane_render isoplane_tablegen isoplane_metrics)
# The coverage kernels' lane operations beyond common/simd.h.
isoplane_add_test(render_simd_lanes_test SOURCES simd_lanes_test.cpp LIBS isoplane_render)
# Four cells' plane offsets at once against planeOffset, bit for bit.
isoplane_add_test(render_simd_plane_offsets_test SOURCES simd_plane_offsets_test.cpp LIBS isoplane_render)
# A fragment's shape bit for bit against the plain form of its contract.
isoplane_add_test(render_coverage_shape_test SOURCES coverage_test.cpp LIBS isoplane_render)
# Many tuples' shapes at once (both kernels) against one at a time, bit for bit.
isoplane_add_test(render_fragment_shapes_test SOURCES fragment_shapes_test.cpp LIBS isoplane_render)
# The scene rule (render/scene_refusal.h) against what the renderer draws, pair by pair.
isoplane_add_test(render_scene_refusal_test
  SOURCES scene_refusal_test.cpp test_tables.cpp
  LIBS isoplane_render isoplane_tablegen)
# The AVX2 mask kernel against the 128-bit one, mask for mask; images the same with either kernel.
isoplane_add_test(render_mask_kernel_test
  SOURCES fragment_masks_avx2_test.cpp fragment_masks_avx512_test.cpp mask_kernel_test.cpp test_tables.cpp
  LIBS isoplane_render isoplane_tablegen)
# The rims of cut-aways against the reference: crops at least as close as the uncut image.
isoplane_add_test(render_cutaway_rim_test
  SOURCES cutaway_rim_test.cpp test_tables.cpp
  LIBS isoplane_render isoplane_reference isoplane_metrics isoplane_tablegen)
# A cut-away's slits against the reference: rays that meet no surface, not closed as cracks.
isoplane_add_test(render_cutaway_see_through_test
  SOURCES cutaway_see_through_test.cpp test_tables.cpp
  LIBS isoplane_render isoplane_reference isoplane_metrics isoplane_tablegen)
