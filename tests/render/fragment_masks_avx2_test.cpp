// SPDX-License-Identifier: BSD-3-Clause
// The AVX2 mask kernel (render/fragment_masks_avx2.h) against the 128-bit one
// (render/fragment_masks.h): the same visits, in the same order, with the same masks
// (tests/render/fragment_mask_cases.h has the cases).
#include <catch2/catch.hpp>

#include "render/fragment_masks_avx2.h"
#include "render/mask_kernel.h"
#include "tests/render/fragment_mask_cases.h"
#include "tests/skip.h"

using namespace isoplane;

namespace {

#if ISOPLANE_MASKS_AVX2
[[gnu::target("avx2")]] std::vector<MaskVisit> avx2Visits(const CoverageView& view, const MaskCase& c, int K,
                                                          int rect[4]) {
    std::vector<MaskVisit> out;
    forFragmentMasksAvx2(FragmentViewConstants(view), c.shape, c.rho, K, c.fu, c.fv, c.clipped ? c.clip : nullptr, rect,
                         [&](int row, int col, uint32_t m) { out.push_back({row, col, m}); });
    return out;
}
#endif

// The AVX2 kernel's visits, or nullptr (the case counted as skipped, with a warning) where this
// build or CPU does not run it.
MaskKernelVisits avx2OrSkip() {
#if ISOPLANE_MASKS_AVX2
    if (maskKernelRuns(MaskKernel::Avx2)) return avx2Visits;
#endif
    ++isoplane_test::skippedFiles();
    WARN("skipped: this build or CPU does not run the AVX2 mask kernel");
    return nullptr;
}

}  // namespace

TEST_CASE("the AVX2 masks are the 128-bit kernel's on the fragments of real views", "[coverage][avx2]") {
    if (MaskKernelVisits kernel = avx2OrSkip()) compareOnRealViews(kernel);
}

TEST_CASE("the AVX2 masks are the 128-bit kernel's for edge-valued slab coefficients", "[coverage][avx2]") {
    if (MaskKernelVisits kernel = avx2OrSkip()) compareOnEdgeValuedShapes(kernel);
}
