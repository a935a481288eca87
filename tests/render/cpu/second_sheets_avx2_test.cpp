// SPDX-License-Identifier: BSD-3-Clause
// The second-sheet ray test on AVX2 (render/cpu/second_sheets_avx2.h) against
// keepSubSamplesEnteringCell, bit for bit: random cells, fragments' plane points and pixels'
// candidate sub-samples, from one pixel to a whole footprint (more rays than one chunk holds, and
// pixels with no candidate between others).
#include <catch2/catch.hpp>

#include <random>
#include <vector>

#include "render/cpu/second_sheets_avx2.h"
#include "render/mask_kernel.h"

using namespace isoplane;

#if ISOPLANE_MASKS_AVX2

TEST_CASE("keepSubSamplesEnteringCellAvx2: the sub-samples the four-lane test keeps", "[cpu][over][avx2]") {
    if (!maskKernelRuns(MaskKernel::Avx2)) {
        WARN("skipped: this CPU does not run AVX2");
        return;
    }
    std::mt19937 rng(41);
    std::uniform_real_distribution<float> value(-100.0f, 100.0f), dir(-1.0f, 1.0f), step(-0.6f, 0.6f);
    std::uniform_int_distribution<uint32_t> mask(0, 0xffffu);
    int kept = 0, dropped = 0;
    for (int trial = 0; trial < 1500; ++trial) {
        float v[8];
        for (float& x : v) x = value(rng);
        v[0] = 0;
        const float iso = value(rng) * 0.5f;
        FragmentPoints points;
        for (int k = 0; k < 3; ++k)
            points.origin[k] = step(rng), points.col[k] = step(rng), points.row[k] = step(rng), points.e[k] = dir(rng);
        if (trial % 7 == 0) points.e[trial % 3] = 0;
        const int n = trial % 5 == 0 ? 256 : 1 + trial % 23;
        const size_t count = static_cast<size_t>(n);
        std::vector<int> cc(count), rr(count);
        std::vector<uint32_t> bits(count);
        for (int i = 0; i < n; ++i) {
            cc[size_t(i)] = i % 16 - 2, rr[size_t(i)] = i / 16 - 1;
            bits[size_t(i)] = i % 4 == 3 ? 0u : mask(rng);
        }
        std::vector<uint32_t> want = bits, got = bits;
        keepSubSamplesEnteringCell(v, iso, points, cc.data(), rr.data(), want.data(), n);
        keepSubSamplesEnteringCellAvx2(v, iso, points, cc.data(), rr.data(), got.data(), n);
        INFO("trial " << trial << ", pixels " << n);
        REQUIRE(got == want);
        for (int i = 0; i < n; ++i)
            kept += __builtin_popcount(want[size_t(i)]),
                dropped += __builtin_popcount(bits[size_t(i)] & ~want[size_t(i)]);
    }
    // Both outcomes occur often, so the comparison covers the found and the missed lanes.
    CHECK(kept > 3000);
    CHECK(dropped > 10000);
}

#else

TEST_CASE("keepSubSamplesEnteringCellAvx2: not compiled in this build", "[cpu][over][avx2]") {
    SUCCEED("no AVX2 target attribute or no SSE4.1 backend");
}

#endif
