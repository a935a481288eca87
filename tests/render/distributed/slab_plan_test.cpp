// SPDX-License-Identifier: BSD-3-Clause
// The slab decomposition (render/distributed/slab_plan.h): slabs of whole blocks that tile the
// cells, the sample planes each reads, and the visibility order of the slabs.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "render/distributed/slab_plan.h"
#include "render/minmax_blocks.h"

using namespace isoplane;

TEST_CASE("slabs are runs of whole blocks that tile the cells, as equal as they can be") {
    for (size_t cells_z : {size_t(0), size_t(1), size_t(7), size_t(8), size_t(9), size_t(39), size_t(64), size_t(511)}) {
        const size_t blocks = (cells_z + kBlockCells - 1) / kBlockCells;
        for (int parts = 1; parts <= 9; ++parts) {
            size_t next = 0, fewest = SIZE_MAX, most = 0;
            for (int rank = 0; rank < parts; ++rank) {
                const std::array<size_t, 2> s = slabCells(cells_z, rank, parts);
                INFO("cells " << cells_z << ", part " << rank << " of " << parts);
                CHECK(s[0] == next);  // contiguous and in rank order
                CHECK(s[0] <= s[1]);
                CHECK(s[0] % kBlockCells == 0);
                CHECK((s[1] % kBlockCells == 0 || s[1] == cells_z));
                const size_t b = (s[1] - s[0] + kBlockCells - 1) / kBlockCells;
                fewest = std::min(fewest, b), most = std::max(most, b);
                next = s[1];
            }
            CHECK(next == cells_z);
            CHECK(most - fewest <= 1);
            if (size_t(parts) > blocks) CHECK(fewest == 0);
        }
    }
    CHECK(slabCells(39, 1, 2) == std::array<size_t, 2>{16, 39});  // 5 blocks: 2 and 3
}

TEST_CASE("a slab reads its cells' corners, and with central differences one plane more each side") {
    CHECK(slabSamples({8, 16}, 40, false) == std::array<size_t, 2>{8, 17});
    CHECK(slabSamples({8, 16}, 40, true) == std::array<size_t, 2>{7, 18});
    CHECK(slabSamples({0, 16}, 40, true) == std::array<size_t, 2>{0, 18});   // no plane below 0
    CHECK(slabSamples({32, 39}, 40, true) == std::array<size_t, 2>{31, 40});  // none past the last
    CHECK(slabSamples({32, 39}, 40, false) == std::array<size_t, 2>{32, 40});
    CHECK(slabSamples({16, 16}, 40, true) == std::array<size_t, 2>{0, 1});    // no cells: the header's plane
}

TEST_CASE("slabs are composited nearest the eye first") {
    for (double dz : {1.0, 0.3, 0.0, -0.2, -1.0}) {
        Camera cam;
        const double n = std::sqrt(0.25 + 0.09 + dz * dz);
        cam.d = {0.5 / n, -0.3 / n, dz / n};
        for (int parts = 1; parts <= 6; ++parts) {
            const std::vector<int> order = slabVisibilityOrder(cam, parts);
            REQUIRE(order.size() == size_t(parts));
            std::vector<int> sorted = order;
            std::sort(sorted.begin(), sorted.end());
            for (int k = 0; k < parts; ++k) CHECK(sorted[size_t(k)] == k);  // a permutation
            // Depth along d of slab k's cells grows with k times d_z: front first means
            // non-decreasing depth along the order.
            for (size_t k = 1; k < order.size(); ++k) CHECK(cam.d[2] * (order[k] - order[k - 1]) >= 0);
        }
    }
    Camera towards_z;
    towards_z.d = {0, 0, 1};
    CHECK(slabVisibilityOrder(towards_z, 3) == std::vector<int>{0, 1, 2});
    Camera away;
    away.d = {0, 0, -1};
    CHECK(slabVisibilityOrder(away, 3) == std::vector<int>{2, 1, 0});
}
