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
    size_t fitted = 0, fallback = 0;
    for (int trial = 0; trial < 10000; ++trial) {
        Cell cells[8];
        // Lanes of every kind in every position: a lane's result must not depend on its neighbours'.
        for (int c = 0; c < 8; ++c) cells[c] = randomCell(rng, trial + 5 * c);
        const FragmentShape* shapes[8];
        const float* values[8];
        float isos[8], got[8];
        for (int c = 0; c < 8; ++c) shapes[c] = &cells[c].shape, values[c] = cells[c].value, isos[c] = cells[c].iso;
        planeOffsets8Avx2(shapes, values, isos, got);
        for (int c = 0; c < 8; ++c) {
            const float want = planeOffset(cells[c].shape, cells[c].value, cells[c].iso);
            INFO("trial " << trial << ", lane " << c << ": " << got[c] << " against " << want);
            REQUIRE(bitsOf(got[c]) == bitsOf(want));
            (bitsOf(want) == bitsOf(cells[c].shape.rho) ? fallback : fitted) += 1;
        }
    }
    // Both branches met often, or equal outputs would prove little.
    CHECK(fitted > 20000);
    CHECK(fallback > 5000);
#endif
}
