// SPDX-License-Identifier: BSD-3-Clause
// A perspective box's prepared entries (render/cpu/box_entries.h): one record per distinct tuple
// of the box, found again by its key and only for the box begun, however the keys collide in
// the table; and the shapes made together are those makeFragmentShape makes one at a time.
#include <catch2/catch.hpp>

#include <cstring>
#include <random>
#include <set>
#include <vector>

#include "render/camera/camera.h"
#include "render/camera/projection_table.h"
#include "render/cpu/box_entries.h"
#include "tests/render/random_shapes.h"

using namespace isoplane;

TEST_CASE("box entry records: one per distinct key, found again for the box begun only") {
    BoxEntryRecords records;
    std::mt19937_64 rng(7);
    uint32_t serial = 1;
    for (int count : {1, 2, 3, 17, 64, 500, int(kWorkCells)}) {
        records.begin(serial, count);
        // Keys from a small set, so that most recur; a record's memo remembers its key.
        std::vector<uint64_t> keys(static_cast<size_t>(count));
        for (uint64_t& k : keys) k = rng() % uint64_t(count / 2 + 1) * 0x0101010101010101ull;
        std::set<uint64_t> distinct;
        for (uint64_t k : keys) {
            BoxEntryRecord* r = records.add(k);
            CHECK((r != nullptr) == distinct.insert(k).second);
            if (r) r->memo.key = k, r->verdict = uint8_t(k & 3);
        }
        for (uint64_t k : distinct) {
            const BoxEntryRecord* r = records.find(serial, k);
            REQUIRE(r != nullptr);
            CHECK(r->memo.key == k);
            CHECK(r->verdict == uint8_t(k & 3));
            CHECK(records.find(serial + 1, k) == nullptr);  // not the box begun
        }
        CHECK(records.find(serial, 0x8000000000000001ull) == nullptr);  // no cell of the box
        ++serial;
    }
    // A new box forgets the last one's keys, whatever its serial.
    records.begin(serial, 4);
    CHECK(records.add(0) != nullptr);
    CHECK(records.find(serial - 1, 0) == nullptr);
}

TEST_CASE("box entry records: the shapes made together are makeFragmentShape's, bit for bit") {
    const std::array<double, 3> spacing = {1.0, 1.0, 1.5};
    const Camera cam = makeCamera(ViewSpec{-70, 55, false, {0, 0, -1}, 1.3}, {64, 64, 48}, spacing);
    const CellProjection footprint = buildCellProjection(cam, spacing, kMarkerSteps, coverageFootprintMargin(cam, spacing));
    const CoverageView view = makeCoverageView(cam, spacing, footprint);
    std::mt19937 rng(3);
    for (MaskKernel kernel : {MaskKernel::Baseline, MaskKernel::Avx2}) {
        if (!maskKernelRuns(kernel)) continue;
        BoxEntryRecords records;
        records.begin(1, 40);
        std::vector<FragmentShape> expected;
        std::vector<std::array<uint8_t, 8>> tuples(40);
        std::vector<std::array<float, 3>> facing(40);
        std::vector<BoxEntryRecord*> order;
        for (size_t k = 0; k < tuples.size(); ++k) {
            FragmentShape shape;
            // A random tuple and its normal, as randomFacingShape draws them; kept when its shape is.
            std::mt19937 again = rng;
            if (!randomFacingShape(view, rng, 0.0, &shape)) continue;
            std::uniform_int_distribution<int> sample(0, 7);
            for (uint8_t& v : tuples[k]) v = uint8_t(sample(again));
            for (int c = 0; c < 3; ++c) facing[k][size_t(c)] = shape.normal[c];
            uint64_t key;
            std::memcpy(&key, tuples[k].data(), 8);
            BoxEntryRecord* r = records.add(key);
            if (!r) continue;
            EntryBatch::Pending& p = records.defer(*r);
            p.tuple = tuples[k].data();
            std::copy(facing[k].begin(), facing[k].end(), p.facing);
            p.back_side = false;
            p.g = FragmentGeometry{};
            expected.push_back(shape);
            order.push_back(r);
            if (records.full()) break;
        }
        REQUIRE(order.size() > 4);
        size_t seen = 0;
        records.makeShapes(kernel, view, 3.5, [&](BoxEntryRecord& r, const FragmentGeometry& g) {
            REQUIRE(seen < order.size());
            CHECK(&r == order[seen]);
            CHECK(g.has_shape);
            CHECK(std::memcmp(&g.shape, &expected[seen], sizeof(FragmentShape)) == 0);
            ++seen;
        });
        CHECK(seen == order.size());
    }
}
