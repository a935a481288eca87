# Scene tables: tablegen's subset writer and the renderer accepting it in place of the full table.
isoplane_add_test(scene_table_test
  SOURCES scene_table_test.cpp
  LIBS isoplane_scene isoplane_tablegen)
