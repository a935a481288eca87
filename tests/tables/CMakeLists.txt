# SPDX-License-Identifier: BSD-3-Clause
# The standard table set's manifest and golden checksums (tables/MANIFEST.tsv).
isoplane_add_test(tables_manifest_test
  SOURCES manifest_test.cpp
  LIBS isoplane_tablegen)
