// SPDX-License-Identifier: BSD-3-Clause
// The straightforward way to compute an entry, kept only as the benchmark's baseline
// (bench/tablegen_bench.cpp): per entry, build the design matrix of the marked vertices and solve
// it with Eigen's column-pivoting Householder QR, then clip a large square lying in the plane
// against the cube's six faces with a generic 3-D Sutherland-Hodgman clipper.
#pragma once

#include "tablegen/entry.h"

namespace isoplane {

EntryValue baselineEntry(const uint8_t v[8], int r, double level, Method method);

}  // namespace isoplane
