// SPDX-License-Identifier: BSD-3-Clause
// The 'over' operator (render/ops/over.h): its pixel update on hand-computed values, the opaque
// flag its changes carry, and its registry row's replay repeating the updates bit for bit.
#include "render/ops/over.h"

#include <catch2/catch.hpp>

#include <cstring>
#include <vector>

#include "render/ops/operators.h"

using namespace isoplane;

TEST_CASE("'over' adds the weighted colour and sets alpha 1 only when opaque", "[ops][over]") {
    float px[4] = {0, 0, 0, 0};
    // Red at weight 0.25 (a quarter of the sub-samples of a layer of opacity 1, or all of them at 0.25).
    const uint32_t red = 0xffu;  // byte 0 red
    OverOperator::composite(px, unpackColor(red), 0.25f, false);
    CHECK(px[0] == 0.25f);
    CHECK(px[1] == 0.0f);
    CHECK(px[3] == 0.25f);
    CHECK_FALSE(OverOperator::finished(px));
    // Then green over the rest, 0.75 of transmittance left at opacity 1: opaque.
    OverOperator::composite(px, unpackColor(0xff00u), 0.75f, true);
    CHECK(px[0] == 0.25f);
    CHECK(px[1] == 0.75f);
    CHECK(px[3] == 1.0f);
    CHECK(OverOperator::finished(px));
}

TEST_CASE("'over' changes replay through the registry row bit for bit, in order", "[ops][over]") {
    const CompositeOperator& row = compositeOperator(CompositeMode::Over);
    CHECK(std::string(row.name) == "over");
    CHECK_FALSE(row.keeps_masks);
    CHECK_FALSE(row.resolves);
    // Two pixels; the second ends opaque.
    const float weights[] = {0.1875f, 0.3f, 0.0625f, 0.5f};
    const uint32_t colors[] = {0x204080u, 0xffffffu, 0x00ff00u, 0x808080u};
    const uint32_t pixels[] = {0, 1, 0, 1};
    const bool opaque[] = {false, false, false, true};
    std::vector<float> direct(8, 0.0f), replayed(8, 0.0f);
    std::vector<PixelEvent> events;
    for (int k = 0; k < 4; ++k) {
        OverOperator::composite(&direct[4 * pixels[k]], unpackColor(colors[k]), weights[k], opaque[k]);
        events.push_back({pixels[k], colors[k], OverOperator::amount(weights[k], opaque[k])});
    }
    replayEvents(row, events.data(), events.size(), 0, 2, replayed.data(), nullptr);
    CHECK(std::memcmp(direct.data(), replayed.data(), direct.size() * sizeof(float)) == 0);
    CHECK(replayed[7] == 1.0f);
    CHECK(replayed[3] == 0.25f);
    // Events outside the pixel range are ignored.
    std::vector<float> second(4, 0.0f);
    replayEvents(row, events.data(), events.size(), 1, 1, second.data(), nullptr);
    CHECK(std::memcmp(second.data(), &direct[4], 4 * sizeof(float)) == 0);
}

TEST_CASE("mask lanes: four mask slots tested at once, as one slot at a time", "[over]") {
    const uint16_t edges[] = {0, 1, 0x00ff, 0x7fff, 0x8000, 0x8001, 0xffff, 0x0f0f, 0xfffe, 0x5555};
    size_t checked = 0;
    for (uint16_t a : edges)
        for (uint16_t b : edges)
            for (uint16_t c : edges)
                for (uint16_t d : edges) {
                    const uint16_t slots[4] = {a, b, c, d};
                    const uint64_t lanes = mask_lanes::load(slots);
                    INFO(a << " " << b << " " << c << " " << d);
                    uint32_t nonzero = 0;
                    for (int L = 0; L < 4; ++L) nonzero |= uint32_t(slots[L] != 0) << L;
                    REQUIRE(mask_lanes::nonzero(lanes) == nonzero);
                    for (int k = 1; k <= 16; ++k) {
                        uint32_t at_least = 0;
                        for (int L = 0; L < 4; ++L) at_least |= uint32_t(__builtin_popcount(slots[L]) >= k) << L;
                        REQUIRE(mask_lanes::atLeast(lanes, k) == at_least);
                    }
                    ++checked;
                }
    CHECK(checked == 10000);
    CHECK(mask_lanes::spread(0x5) == 0x0000ffff0000ffffull);
    CHECK(mask_lanes::spread(0xa) == 0xffff0000ffff0000ull);
}
