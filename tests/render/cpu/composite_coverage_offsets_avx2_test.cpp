// SPDX-License-Identifier: BSD-3-Clause
// planeOffsets8Avx2 (render/cpu/composite_coverage_offsets_avx2.h) gives planeOffset's float
// (render/coverage.h) bit for bit in every one of its eight lanes, on the cells
// tests/render/plane_offset_cases.h makes (random, degenerate fits, infinite and NaN samples).
#include <catch2/catch.hpp>

#include "render/cpu/composite_coverage_offsets_avx2.h"
#include "render/mask_kernel.h"
#include "tests/render/plane_offset_cases.h"
#include "tests/skip.h"

using namespace isoplane;
using namespace isoplane::plane_offset_cases;

TEST_CASE("planeOffsets8Avx2 is planeOffset in each of its eight lanes, bit for bit", "[coverage][avx2]") {
#if ISOPLANE_MASKS_AVX2
    if (!maskKernelRuns(MaskKernel::Avx2)) {
#endif
        ++isoplane_test::skippedFiles();
        WARN("skipped: this build or CPU does not run AVX2");
        return;
#if ISOPLANE_MASKS_AVX2
    }
    std::mt19937 rng(43);
    checkLanes<8>([](const FragmentShape* const* shapes, const float* const* values, const float* isos,
                     float* out) { planeOffsets8Avx2(shapes, values, isos, out); },
                  rng, 10000, 5);
#endif
}
