// SPDX-License-Identifier: BSD-3-Clause
// PendingPlaneOffsets (render/cpu/pending_plane_offsets.h): every cell added gets planeOffset's
// float bit for bit, written where add() was told, for any number of cells (full groups, a last
// group filled up by finish(), none), with four and with eight lanes; nothing else is written.
#include <catch2/catch.hpp>

#include <random>
#include <vector>

#include "render/cpu/pending_plane_offsets.h"
#include "tests/render/plane_offset_cases.h"

using namespace isoplane;
using namespace isoplane::plane_offset_cases;

TEST_CASE("pending plane offsets: planeOffset's for every cell added, whatever the count", "[coverage]") {
    std::vector<bool> lane_choices = {false};
    if (ISOPLANE_MASKS_AVX2 && maskKernelRuns(MaskKernel::Avx2)) lane_choices.push_back(true);
    std::mt19937 rng(29);
    for (bool eight : lane_choices) {
        for (int count : {0, 1, 3, 4, 5, 7, 8, 9, 16, 17, 31, 64}) {
            INFO((eight ? "eight" : "four") << " lanes, " << count << " cells");
            std::vector<Cell> cells(static_cast<size_t>(count));
            std::vector<CellWork> work(static_cast<size_t>(count));
            for (int k = 0; k < count; ++k) {
                cells[size_t(k)] = randomCell(rng, k);
                std::copy(cells[size_t(k)].value, cells[size_t(k)].value + 8, work[size_t(k)].value);
                work[size_t(k)].iso = cells[size_t(k)].iso;
            }
            // Each cell's offset goes to every other slot: the slots between must stay as they were.
            const float untouched = -12345.0f;
            std::vector<float> out(static_cast<size_t>(2 * count + 1), untouched);
            PendingPlaneOffsets pending(eight);
            for (int k = 0; k < count; ++k) pending.add(cells[size_t(k)].shape, work[size_t(k)], &out[size_t(2 * k + 1)]);
            pending.finish();
            for (int k = 0; k < count; ++k) {
                const Cell& c = cells[size_t(k)];
                CHECK(bitsOf(out[size_t(2 * k + 1)]) == bitsOf(planeOffset(c.shape, c.value, c.iso)));
                CHECK(bitsOf(out[size_t(2 * k)]) == bitsOf(untouched));
            }
            CHECK(bitsOf(out.back()) == bitsOf(untouched));
        }
    }
}
