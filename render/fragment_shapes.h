// SPDX-License-Identifier: BSD-3-Clause
// The fragment shapes of many tuples at once (render/coverage.h's makeFragmentShape), for the
// entries a block or the kept cells meet for the first time at a view. One shape is a chain of
// short, branchy steps (the edge crossings of the tuple's above-pattern, the slab coefficients,
// the screen box of the cell's part near the plane): in AVX2, four tuples go through them side
// by side, one tuple a 64-bit lane. Each lane does the scalar arithmetic in the scalar order:
// the centroid's sums take the same non-zero terms in the same order (a +0 term leaves a sum of
// non-negative terms as it is, so an edge without a crossing adds a masked zero), the slabs and
// the box's points are the same products and sums, and a box is a minimum and a maximum of the
// same points (the order does not matter, a masked point is left out by a blend, and a signed
// zero does not survive the rounding to 1/256 pixel). So every shape keeps its bits
// (tests/render/fragment_shapes_test.cpp compares them by memcmp with makeFragmentShape).
#pragma once

#include <cstddef>
#include <cstdint>

#include "render/coverage.h"
#include "render/mask_kernel.h"

namespace isoplane {

// For k < count: ok[k] = makeFragmentShape(view, normal[k], tuple[k], level, out[k]), and where
// ok[k] out[k] is that shape bit for bit; where not, out[k] is unspecified. kernel: Avx2 and
// Avx512 run four tuples a step (where maskKernelRuns(Avx2); otherwise, and for Baseline, one at a time
// through makeFragmentShape). The shapes follow the mask kernel's choice: the composites pass
// maskKernel().
void makeFragmentShapes(MaskKernel kernel, const CoverageView& view, double level, size_t count,
                        const float* const normal[], const uint8_t* const tuple[], FragmentShape* const out[], bool ok[]);

}  // namespace isoplane
