# SPDX-License-Identifier: BSD-3-Clause
# Tests of the distributed render's library (render/distributed/): the slab plan, and the tile
# compositor with N parts simulated on threads of one process (no MPI).
isoplane_add_test(render_distributed_test
  SOURCES slab_plan_test.cpp tile_compositor_test.cpp ../test_tables.cpp
  LIBS isoplane_distributed isoplane_tablegen)
