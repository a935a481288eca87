// SPDX-License-Identifier: BSD-3-Clause
// The compositing operators (render/ops/): the registry's rows, each operator's replay against its
// own composite, the coverage operator's reopen and neighbour summary against its resolve, and a
// third operator (tests/render/ops/over_operator.h) through the registry's row alone.
#include <catch2/catch.hpp>

#include <cstring>
#include <random>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "render/ops/add.h"
#include "render/ops/coverage.h"
#include "render/ops/over.h"
#include "render/ops/operator.h"
#include "render/partial_image.h"
#include "tests/render/ops/over_operator.h"

using namespace isoplane;

namespace {

bool sameBytes(const std::vector<float>& a, const std::vector<float>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

uint32_t randomColor(std::mt19937& rng) { return uint32_t(rng()) & 0xffffffu; }

}  // namespace

TEST_CASE("the registry has one row per composite mode, named as the command lines name it") {
    const std::vector<CompositeOperator>& rows = compositeOperators();
    REQUIRE(rows.size() == 3);
    std::set<std::string> names;
    for (CompositeMode mode : {CompositeMode::Add, CompositeMode::Coverage, CompositeMode::Over}) {
        const CompositeOperator& op = compositeOperator(mode);
        CHECK(op.mode == mode);
        CHECK(std::string(op.name) == compositeModeName(mode));
        names.insert(op.name);
    }
    CHECK(names.size() == 3);
    CHECK(!compositeOperator(CompositeMode::Add).keeps_masks);
    CHECK(!compositeOperator(CompositeMode::Add).resolves);
    CHECK(compositeOperator(CompositeMode::Coverage).keeps_masks);
    CHECK(compositeOperator(CompositeMode::Coverage).resolves);
    CHECK_THROWS_AS(compositeOperator(CompositeMode(7)), Error);
}

TEST_CASE("each mode's operator type is the one its row describes") {
    static_assert(std::is_same<OperatorOf<CompositeMode::Add>::type, AddOperator>::value, "add");
    static_assert(std::is_same<OperatorOf<CompositeMode::Coverage>::type, CoverageOperator>::value, "coverage");
    static_assert(std::is_same<OperatorOf<CompositeMode::Over>::type, isoplane::OverOperator>::value, "over");
    CHECK(std::string(compositeOperator(CompositeMode::Add).name) == OperatorOf<CompositeMode::Add>::type::kName);
    CHECK(std::string(compositeOperator(CompositeMode::Coverage).name) ==
          OperatorOf<CompositeMode::Coverage>::type::kName);
}

TEST_CASE("'add' replays recorded fragments with the float operations of its composite") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> alpha(0.0f, 0.7f);
    const size_t pixels = 40;
    std::vector<float> direct(4 * pixels, 0.0f), replayed(4 * pixels, 0.0f);
    std::vector<PixelEvent> events;
    for (int k = 0; k < 400; ++k) {
        const uint32_t p = uint32_t(rng() % pixels), color = randomColor(rng);
        const float b = alpha(rng);
        float* px = &direct[4 * p];
        if (AddOperator::finished(px)) continue;  // what the renderer records: changes of open pixels
        events.push_back({p, color, floatBits(b)});
        AddOperator::composite(px, unpackColor(color), b);
    }
    replayEvents(compositeOperator(CompositeMode::Add), events.data(), events.size(), 0, pixels, replayed.data(),
                 nullptr);
    CHECK(sameBytes(direct, replayed));
    int finished = 0;
    for (size_t p = 0; p < pixels; ++p) finished += AddOperator::finished(&direct[4 * p]);
    CHECK(finished > 20);  // the case covers saturation
    for (size_t p = 0; p < pixels; ++p)
        if (AddOperator::finished(&direct[4 * p])) CHECK(direct[4 * p + 3] == 1.0f);
}

TEST_CASE("replay leaves the pixels outside its range alone and indexes from its first pixel") {
    const std::vector<PixelEvent> events = {{3, 0xffffff, floatBits(0.5f)}, {10, 0x0000ff, floatBits(0.25f)}};
    std::vector<float> part(4 * 4, 0.0f);  // pixels 8..11
    replayEvents(CompositeMode::Add, events.data(), events.size(), 8, 4, part.data(), nullptr);
    for (size_t i = 0; i < part.size(); ++i) CHECK(part[i] == (i == 8 ? 0.25f : i == 11 ? 0.25f : 0.0f));
}

TEST_CASE("coverage replay: the first fragment over a sub-sample keeps it; a full mask is opaque") {
    const CompositeOperator& op = compositeOperator(CompositeMode::Coverage);
    std::vector<float> px(4, 0.0f);
    std::vector<uint16_t> mask(1, 0);
    const std::vector<PixelEvent> events = {{0, 0x0000ff, 0x00ffu}, {0, 0x00ff00, 0x0ff0u}, {0, 0xff0000, 0xffffu}};
    op.replay(events.data(), 1, 0, 1, px.data(), mask.data());
    CHECK(mask[0] == 0x00ff);
    CHECK(px[0] == 0.5f);
    CHECK(px[3] == 0.5f);
    op.replay(events.data() + 1, 1, 0, 1, px.data(), mask.data());  // adds 0x0f00 only: 4 of 16
    CHECK(mask[0] == 0x0fff);
    CHECK(px[1] == 0.25f);
    CHECK(px[3] == 0.75f);
    op.replay(events.data() + 2, 1, 0, 1, px.data(), mask.data());  // the last 4
    CHECK(mask[0] == 0xffff);
    CHECK(px[2] == 0.25f);
    CHECK(px[3] == 1.0f);
    CHECK(CoverageOperator::finished(px.data()));
    const std::vector<float> before = px;
    op.replay(events.data(), 3, 0, 1, px.data(), mask.data());  // a full pixel takes nothing more
    CHECK(sameBytes(before, px));
}

namespace {

// A mask of `bits` random sub-samples.
uint32_t randomBits(std::mt19937& rng, int bits) {
    uint32_t m = 0;
    while (__builtin_popcount(m) < bits) m |= 1u << (rng() % 16);
    return m;
}

// A width x height image of masks with colours from their own coverage (as a replay leaves it).
struct MaskImage {
    int width, height;
    std::vector<uint16_t> masks;
    std::vector<float> rgba;
    MaskImage(int w, int h, uint32_t seed) : width(w), height(h), masks(size_t(w) * size_t(h)), rgba(4 * masks.size()) {
        std::mt19937 rng(seed);
        for (size_t p = 0; p < masks.size(); ++p) {
            // Mostly full, some partly covered (around the resolve's threshold of half), a few
            // empty: cracks inside, silhouettes beside.
            const uint32_t kind = rng() % 10;
            masks[p] = uint16_t(kind == 0 ? 0 : kind <= 3 ? randomBits(rng, kCloseMinSamples - 1 + int(rng() % 3)) : kCoverageFull);
            const float share = float(__builtin_popcount(masks[p])) / 16.0f;
            for (int c = 0; c < 3; ++c) rgba[4 * p + size_t(c)] = share * 0.5f;
            rgba[4 * p + 3] = share;
        }
    }
};

}  // namespace

TEST_CASE("coverage reopens exactly the pixels its resolve changed") {
    for (uint32_t seed = 1; seed <= 4; ++seed) {
        MaskImage image(23, 17, seed);
        const std::vector<float> unresolved = image.rgba;
        const uint64_t closed = CoverageOperator::resolve(image.masks.data(), image.width, image.height, 0,
                                                          image.height, image.rgba.data());
        REQUIRE(closed > 0);
        uint64_t reopened = 0;
        for (size_t p = 0; p < image.masks.size(); ++p) {
            const bool changed = std::memcmp(&unresolved[4 * p], &image.rgba[4 * p], 16) != 0;
            const bool reopens = CoverageOperator::reopens(&image.rgba[4 * p], image.masks[p]);
            CHECK(changed == reopens);
            reopened += reopens;
        }
        CHECK(reopened == closed);
    }
}

TEST_CASE("the coverage resolve reads of its neighbours only their one-bit summary") {
    // The tile compositor stands in for the pixels of other parts' tiles by expand(summary(mask)):
    // the resolve of the pixels it owns must not change.
    for (uint32_t seed = 11; seed <= 14; ++seed) {
        MaskImage real(29, 21, seed), summarized = real;
        for (int y = 0; y < real.height; ++y)
            for (int x = 0; x < real.width; ++x) {
                const size_t p = size_t(y) * size_t(real.width) + size_t(x);
                if ((x / 8 + y / 8) % 2 == 0) continue;  // the pixels "owned" keep their masks
                summarized.masks[p] = CoverageOperator::expand(CoverageOperator::summary(real.masks[p]));
            }
        CoverageOperator::resolve(real.masks.data(), real.width, real.height, 0, real.height, real.rgba.data());
        CoverageOperator::resolve(summarized.masks.data(), real.width, real.height, 0, real.height,
                                  summarized.rgba.data());
        for (int y = 0; y < real.height; ++y)
            for (int x = 0; x < real.width; ++x) {
                const size_t p = size_t(y) * size_t(real.width) + size_t(x);
                if ((x / 8 + y / 8) % 2 == 0) CHECK(std::memcmp(&real.rgba[4 * p], &summarized.rgba[4 * p], 16) == 0);
            }
    }
    CHECK(CoverageOperator::summary(0x00ff));
    CHECK(!CoverageOperator::summary(0x007f));
    CHECK(CoverageOperator::expand(true) == kCoverageFull);
    CHECK(CoverageOperator::expand(false) == 0);
}

TEST_CASE("coverage: a part's own masks are the union of its changes' sub-samples") {
    uint16_t mask = 0;
    CoverageOperator::noteOwn({0, 0, 0x0003u}, &mask);
    CoverageOperator::noteOwn({0, 0, 0x0300u}, &mask);
    CHECK(mask == 0x0303);
    uint16_t untouched = 5;
    AddOperator::noteOwn({0, 0, floatBits(0.5f)}, &untouched);
    CHECK(untouched == 5);
}

TEST_CASE("a third operator replays through its registry row alone") {
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> alpha(0.05f, 0.6f);
    const size_t pixels = 16;
    std::vector<float> direct(4 * pixels, 0.0f), replayed(4 * pixels, 0.0f), reversed(4 * pixels, 0.0f);
    std::vector<PixelEvent> events;
    for (int k = 0; k < 120; ++k) {
        const uint32_t p = uint32_t(rng() % pixels), color = randomColor(rng);
        const float b = alpha(rng);
        float rgb[3];
        isoplane_test::OverOperator::unpack(color, rgb);
        isoplane_test::OverOperator::composite(&direct[4 * p], rgb, b);
        events.push_back({p, color, floatBits(b)});
    }
    const CompositeOperator& over = isoplane_test::overOperatorRow();
    CHECK(std::string(over.name) == "over");
    replayEvents(over, events.data(), events.size(), 0, pixels, replayed.data(), nullptr);
    CHECK(sameBytes(direct, replayed));
    // 'over' depends on the order: the same changes in reverse give another image.
    std::vector<PixelEvent> backwards(events.rbegin(), events.rend());
    replayEvents(over, backwards.data(), backwards.size(), 0, pixels, reversed.data(), nullptr);
    CHECK(!sameBytes(direct, reversed));
}
