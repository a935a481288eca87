// SPDX-License-Identifier: BSD-3-Clause
// The coverage resolve's crack closing (render/coverage.h, closeCoverageCracks): exactly the
// pixels that are at least half covered, not full, not on the border, and whose eight neighbours
// are all at least half covered become opaque, with their colour scaled to full coverage; every
// other pixel and every mask stays as it was; the result does not depend on how the rows are cut
// into bands. Checked against a direct transcription of that rule.
#include <catch2/catch.hpp>

#include <cstring>
#include <random>
#include <vector>

#include "render/coverage.h"

using namespace isoplane;

namespace {

struct Frame {
    int width = 0, height = 0;
    std::vector<uint16_t> masks;
    std::vector<float> rgba;
};

// Masks drawn so that every case is common: full, exactly half, just below half, in between.
Frame randomFrame(int width, int height, std::mt19937& rng) {
    Frame f;
    f.width = width, f.height = height;
    f.masks.resize(size_t(width) * size_t(height));
    f.rgba.resize(4 * f.masks.size());
    std::uniform_int_distribution<int> kind(0, 9), bit(0, 15);
    std::uniform_real_distribution<float> colour(0.0f, 1.0f);
    for (size_t p = 0; p < f.masks.size(); ++p) {
        const int k = kind(rng);
        int bits = k < 4 ? 16 : k < 6 ? 8 : k < 7 ? 7 : k < 9 ? 9 + bit(rng) % 7 : bit(rng) % 8;
        uint32_t m = 0;
        while (__builtin_popcount(m) < bits) m |= 1u << bit(rng);
        f.masks[p] = uint16_t(m);
        const float alpha = float(bits) / 16.0f;
        for (int c = 0; c < 3; ++c) f.rgba[4 * p + size_t(c)] = colour(rng) * alpha;
        f.rgba[4 * p + 3] = alpha;
    }
    return f;
}

// The rule, pixel by pixel, from the masks as they were before any pixel closed.
std::vector<float> expectedClosing(const Frame& f, uint64_t* closed) {
    std::vector<float> out = f.rgba;
    *closed = 0;
    auto half = [&](int x, int y) { return __builtin_popcount(f.masks[size_t(y) * size_t(f.width) + size_t(x)]) >= 8; };
    for (int y = 1; y + 1 < f.height; ++y)
        for (int x = 1; x + 1 < f.width; ++x) {
            const size_t p = size_t(y) * size_t(f.width) + size_t(x);
            if (f.masks[p] == 0xffff) continue;
            bool inside = true;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) inside = inside && half(x + dx, y + dy);
            if (!inside) continue;
            const float scale = 16.0f / float(__builtin_popcount(f.masks[p]));
            for (int c = 0; c < 3; ++c) out[4 * p + size_t(c)] *= scale;
            out[4 * p + 3] = 1.0f;
            ++*closed;
        }
    return out;
}

void requireSamePixels(const std::vector<float>& got, const std::vector<float>& want, int width) {
    for (size_t i = 0; i < want.size(); ++i) {
        INFO("pixel " << (i / 4) % size_t(width) << ", " << (i / 4) / size_t(width) << " channel " << i % 4);
        REQUIRE(std::memcmp(&got[i], &want[i], sizeof(float)) == 0);
    }
}

}  // namespace

TEST_CASE("crack closing closes exactly the pixels the rule names, and leaves the masks", "[coverage]") {
    std::mt19937 rng(11);
    for (const auto& size : std::vector<std::array<int, 2>>{{3, 3}, {17, 9}, {40, 31}, {64, 64}}) {
        Frame f = randomFrame(size[0], size[1], rng);
        uint64_t want_closed = 0;
        const std::vector<float> want = expectedClosing(f, &want_closed);
        const std::vector<uint16_t> masks_before = f.masks;
        std::vector<float> got = f.rgba;
        const uint64_t closed = closeCoverageCracks(f.masks.data(), f.width, f.height, 0, f.height, got.data());
        INFO("image " << f.width << " x " << f.height);
        CHECK(closed == want_closed);
        requireSamePixels(got, want, f.width);
        CHECK(f.masks == masks_before);
        if (f.width * f.height >= 600) CHECK(want_closed > 5);  // the rule was exercised
    }
}

TEST_CASE("crack closing: bands of rows give the whole image's result", "[coverage]") {
    std::mt19937 rng(29);
    Frame f = randomFrame(48, 37, rng);
    uint64_t want_closed = 0;
    const std::vector<float> want = expectedClosing(f, &want_closed);
    for (const std::vector<int>& cuts : std::vector<std::vector<int>>{{0, 37}, {0, 1, 2, 36, 37}, {0, 5, 6, 20, 37}}) {
        std::vector<float> got = f.rgba;
        uint64_t closed = 0;
        for (size_t b = 0; b + 1 < cuts.size(); ++b)
            closed += closeCoverageCracks(f.masks.data(), f.width, f.height, cuts[b], cuts[b + 1], got.data());
        CHECK(closed == want_closed);
        requireSamePixels(got, want, f.width);
    }
}

TEST_CASE("crack closing: a crack inside the surface closes, a silhouette and the border do not", "[coverage]") {
    // A 9 x 7 image, every pixel full but a vertical crack at x = 4 (half covered), and a pixel of
    // the crack next to an empty one at (1, 5).
    Frame f;
    f.width = 9, f.height = 7;
    f.masks.assign(63, 0xffff);
    f.rgba.assign(4 * 63, 1.0f);
    for (int y = 0; y < 7; ++y) {
        const size_t p = size_t(y) * 9 + 4;
        f.masks[p] = 0x00ff;  // 8 of 16: exactly half
        f.rgba[4 * p + 0] = 0.25f, f.rgba[4 * p + 1] = 0.125f, f.rgba[4 * p + 2] = 0.375f, f.rgba[4 * p + 3] = 0.5f;
    }
    f.masks[5 * 9 + 1] = 0, f.rgba[4 * (5 * 9 + 1) + 3] = 0;
    f.masks[4 * 9 + 2] = 0x0fff;  // 12 of 16 beside the empty pixel
    f.rgba[4 * (4 * 9 + 2) + 3] = 0.75f;
    std::vector<float> got = f.rgba;
    const uint64_t closed = closeCoverageCracks(f.masks.data(), 9, 7, 0, 7, got.data());
    CHECK(closed == 5);  // the crack's rows 1..5
    for (int y = 0; y < 7; ++y) {
        const float* px = &got[4 * (size_t(y) * 9 + 4)];
        INFO("crack row " << y);
        if (y == 0 || y == 6) {
            CHECK(px[3] == 0.5f);  // border rows are left as they are
            continue;
        }
        CHECK(px[0] == 0.5f);
        CHECK(px[1] == 0.25f);
        CHECK(px[2] == 0.75f);
        CHECK(px[3] == 1.0f);
    }
    CHECK(got[4 * (4 * 9 + 2) + 3] == 0.75f);  // its neighbour (1, 5) is empty: a silhouette
}

TEST_CASE("crack closing: runs of empty and full pixels around lone partial ones", "[coverage]") {
    // The resolve passes over empty and full pixels four at a time; a partial pixel at any
    // position after or inside such a run, and runs that end at the row's last inner pixel, must
    // still be decided by the rule.
    std::mt19937 rng(3);
    for (int width : {5, 6, 7, 8, 9, 37}) {
        Frame f;
        f.width = width, f.height = 12;
        f.masks.assign(size_t(width) * 12, 0xffff);
        f.rgba.assign(4 * f.masks.size(), 1.0f);
        for (int x = 0; x < width; ++x) f.masks[size_t(x)] = 0;  // an empty first row
        for (int y = 1; y < 12; ++y) {
            const int x = 1 + (y * 5) % (width - 2);  // one partial inner pixel per row, at every offset
            const size_t p = size_t(y) * size_t(width) + size_t(x);
            f.masks[p] = uint16_t(y % 2 ? 0x0fff : 0x00ff);
            for (int c = 0; c < 4; ++c) f.rgba[4 * p + size_t(c)] = 0.5f + 0.01f * float(rng() % 10);
        }
        uint64_t want_closed = 0;
        const std::vector<float> want = expectedClosing(f, &want_closed);
        std::vector<float> got = f.rgba;
        const uint64_t closed = closeCoverageCracks(f.masks.data(), f.width, f.height, 0, f.height, got.data());
        INFO("width " << width);
        CHECK(closed == want_closed);
        requireSamePixels(got, want, f.width);
        CHECK(want_closed >= 4);
    }
}

namespace {

// Names a fixed set of sub-samples open at one pixel, none elsewhere.
struct OpenAt : OpenSamples {
    int col = 0, row = 0;
    uint32_t bits = 0;
    uint32_t open(int c, int r, uint32_t empty) const override { return c == col && r == row ? bits & empty : 0; }
};

}  // namespace

TEST_CASE("coverage cracks: sub-samples named open stay empty, the rest of the pixel closes") {
    Frame f;
    f.width = 3, f.height = 3;
    f.masks.assign(9, uint16_t(0xffff));
    f.rgba.assign(36, 1.0f);
    f.masks[4] = uint16_t(0xfec8);  // 10 of 16 covered
    for (int c = 0; c < 3; ++c) f.rgba[16 + size_t(c)] = 0.5f;
    f.rgba[19] = 0.625f;
    OpenAt open;
    open.col = 1, open.row = 1;
    SECTION("two of its six empty sub-samples open: closed to 14 of 16") {
        open.bits = 0x0003;
        std::vector<float> got = f.rgba;
        CHECK(closeCoverageCracks(f.masks.data(), 3, 3, 0, 3, got.data(), &open) == 1);
        CHECK(got[19] == Approx(14.0 / 16));
        CHECK(got[16] == Approx(0.5 * 14 / 10));
    }
    SECTION("every empty sub-sample open: the pixel stays as it was") {
        open.bits = 0xffff;
        std::vector<float> got = f.rgba;
        CHECK(closeCoverageCracks(f.masks.data(), 3, 3, 0, 3, got.data(), &open) == 0);
        CHECK(got == f.rgba);
    }
    SECTION("none open: closed as without them, bit for bit") {
        open.bits = 0;
        std::vector<float> with = f.rgba, without = f.rgba;
        CHECK(closeCoverageCracks(f.masks.data(), 3, 3, 0, 3, with.data(), &open) == 1);
        CHECK(closeCoverageCracks(f.masks.data(), 3, 3, 0, 3, without.data()) == 1);
        CHECK(std::memcmp(with.data(), without.data(), with.size() * sizeof(float)) == 0);
        CHECK(with[19] == 1.0f);
    }
}
