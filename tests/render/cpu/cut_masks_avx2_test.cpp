// SPDX-License-Identifier: BSD-3-Clause
// The AVX2 cut masks (render/cpu/cut_masks_avx2.h) against FragmentCut::mask (render/cutaway.h):
// the same 16 bits for every pixel, for random cuts, for cuts whose values land exactly on 0 at
// sub-samples (where the order of the float operations decides the bit), for cuts that keep
// nothing or everything, with and without a back side's exposure. (Whole cut frames drawn with
// either kernel: tests/render/mask_kernel_test.cpp.)
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "render/cpu/cut_masks_avx2.h"
#include "render/cutaway.h"
#include "render/mask_kernel.h"
#include "tests/skip.h"

using namespace isoplane;

namespace {

bool skipWithoutAvx2() {
    if (maskKernelRuns(MaskKernel::Avx2)) return false;
    ++isoplane_test::skippedFiles();
    WARN("skipped: this build or CPU does not run the AVX2 mask kernel");
    return true;
}

#if ISOPLANE_MASKS_AVX2
[[gnu::target("avx2")]] uint32_t avx2Mask(const FragmentCut& cut, int row, int col) { return cutMaskAvx2(cut, row, col); }
#endif

// Compares the two masks over a K x K footprint; returns the pixels whose mask is neither empty
// nor full (the cases where a sub-sample's bit is decided inside the pixel).
int compareFootprint(const FragmentCut& cut, int K) {
    int partial = 0;
#if ISOPLANE_MASKS_AVX2
    for (int row = 0; row < K; ++row)
        for (int col = 0; col < K; ++col) {
            const uint32_t scalar = cut.mask(row, col), wide = avx2Mask(cut, row, col);
            INFO("row " << row << " col " << col << " count " << cut.count);
            REQUIRE(scalar == wide);
            partial += scalar != 0 && scalar != (cut.exposed ? cut.exposed[row * cut.exposed_stride + col] : 0xFFFFu);
        }
#else
    (void)cut, (void)K;
#endif
    return partial;
}

FragmentCut randomCut(std::mt19937& rng, int count) {
    std::uniform_real_distribution<float> coef(-2.0f, 2.0f), offset(0.0f, 1.0f);
    FragmentCut cut;
    cut.count = count;
    cut.ou = offset(rng), cut.ov = offset(rng);
    for (int k = 0; k < count; ++k) cut.base[k] = coef(rng) * 3, cut.du[k] = coef(rng), cut.dv[k] = coef(rng);
    return cut;
}

}  // namespace

TEST_CASE("the AVX2 cut masks are FragmentCut::mask's bits on random cuts", "[cutaway][avx2]") {
    if (skipWithoutAvx2()) return;
    std::mt19937 rng(20261225);
    int partial = 0;
    for (int trial = 0; trial < 4000; ++trial) partial += compareFootprint(randomCut(rng, 1 + trial % 8), 4);
    // The random cuts cross their footprints: most masks are decided sub-sample by sub-sample.
    CHECK(partial > 2000);
}

TEST_CASE("the AVX2 cut masks agree where a sub-sample's value is exactly 0", "[cutaway][avx2]") {
    if (skipWithoutAvx2()) return;
    // Lines through sub-sample centres along the grid and its diagonals, with offsets that are
    // and are not exact in binary, and signed zeros: the bit at the line is the float test's.
    const float slopes[] = {0.0f, -0.0f, 1.0f, -1.0f, 0.5f, 3.0f, 1e-8f, -1e-8f, 0.1f};
    const float offsets[] = {0.0f, 0.125f, 0.3f, 1.0f / 3.0f, 0.7f};
    int partial = 0;
    for (float du : slopes)
        for (float dv : slopes)
            for (float ou : offsets)
                for (float ov : offsets)
                    for (float base : {0.0f, -0.0f, -0.375f, 0.875f, -1.625f, 1e-7f, -1e-7f}) {
                        FragmentCut cut;
                        cut.count = 1, cut.ou = ou, cut.ov = ov;
                        cut.base[0] = base, cut.du[0] = du, cut.dv[0] = dv;
                        partial += compareFootprint(cut, 3);
                    }
    CHECK(partial > 0);
}

TEST_CASE("the AVX2 cut masks keep a back side's exposure and the cuts that keep nothing", "[cutaway][avx2]") {
    if (skipWithoutAvx2()) return;
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> bits(0, 0xFFFF);
    std::vector<uint16_t> exposed(64);
    for (uint16_t& e : exposed) e = uint16_t(bits(rng));
    exposed[9] = 0, exposed[10] = 0xFFFF;
    for (int trial = 0; trial < 500; ++trial) {
        FragmentCut cut = randomCut(rng, trial % 3);  // with count 0: the exposure alone
        cut.exposed = exposed.data() + trial % 8;
        cut.exposed_stride = 8;
        compareFootprint(cut, 5);
        cut.none = true;
        compareFootprint(cut, 5);
    }
    FragmentCut nothing;
    nothing.count = 2;
    nothing.base[0] = -1, nothing.base[1] = std::numeric_limits<float>::quiet_NaN();
    for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col) CHECK(nothing.mask(row, col) == 0);
    compareFootprint(nothing, 3);
}

TEST_CASE("the AVX2 cut masks fail where one lane's test differs", "[cutaway][avx2]") {
    if (skipWithoutAvx2()) return;
    // A cut that keeps exactly the sub-samples left of su = 1: the masks must not be all-or-none.
    FragmentCut cut;
    cut.count = 1, cut.ou = 0, cut.ov = 0;
    cut.base[0] = -1, cut.du[0] = 1, cut.dv[0] = 0;
#if ISOPLANE_MASKS_AVX2
    CHECK(avx2Mask(cut, 0, 0) == 0xFFFFu);
    CHECK(avx2Mask(cut, 0, 1) == 0u);
    cut.base[0] = -0.5f;  // su <= 0.5: columns 0 and 1 of the first pixel's sub-samples
    CHECK(avx2Mask(cut, 2, 0) == 0x3333u);
    CHECK(cut.mask(2, 0) == 0x3333u);
#endif
}
