// SPDX-License-Identifier: BSD-3-Clause
// The 'over' resolve (render/ops/over_resolve.h) on hand-made layer masks: a crack in an opaque
// layer takes the layer's colour over what was left of the pixel and makes it opaque; a crack in a
// translucent layer in front of an opaque one swaps a share of the opaque colour for its own;
// silhouettes and the border are left alone, a gap a pixel wide closes on magnified views only; the recorded changes
// replay into the resolved image bit for bit.
#include "render/ops/over_resolve.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <vector>

#include "render/composite.h"
#include "render/ops/operator.h"
#include "render/ops/over.h"

using namespace isoplane;

namespace {

constexpr int kW = 5, kH = 5;
constexpr uint32_t kRed = 0x0000ffu, kGrey = 0x808080u;

// A 5 x 5 image of `layers` layers, every mask full and every pixel opaque grey, for a test to
// change.
struct Scene {
    int layers;
    std::vector<uint16_t> masks;
    std::vector<std::vector<uint32_t>> colors;
    std::vector<const uint32_t*> color_rows;
    std::vector<float> opacity;
    std::vector<float> rgba;

    Scene(int n, std::vector<float> a, std::vector<uint32_t> layer_colors)
        : layers(n), masks(size_t(kW * kH * n), 0xffffu), opacity(std::move(a)), rgba(size_t(kW * kH * 4), 0.0f) {
        for (int L = 0; L < n; ++L) colors.emplace_back(size_t(kW * kH), layer_colors[size_t(L)]);
        for (const auto& c : colors) color_rows.push_back(c.data());
    }
    uint16_t& mask(int x, int y, int L) { return masks[size_t((y * kW + x) * layers + L)]; }
    float* px(int x, int y) { return rgba.data() + 4 * (y * kW + x); }
    LayerCoverage coverage(bool gaps = false) const {
        LayerCoverage c;
        c.close_gaps = gaps;
        c.masks = masks.data(), c.colors = color_rows.data(), c.opacity = opacity.data();
        c.layers = layers, c.width = kW, c.height = kH;
        return c;
    }
};

float channel(uint32_t color, int c) { return float((color >> (8 * c)) & 0xffu) / 255.0f; }

}  // namespace

TEST_CASE("over resolve: an opaque layer's crack takes its colour and the pixel becomes opaque", "[ops][over]") {
    Scene s(1, {1.0f}, {kRed});
    s.mask(2, 2, 0) = 0x00ff;  // half covered, its neighbours full: a crack
    float* px = s.px(2, 2);
    px[0] = 0.5f, px[3] = 0.5f;  // red over half the sub-samples
    const uint64_t closed = closeLayerCracks(s.coverage(), s.rgba.data(), nullptr);
    CHECK(closed == 1);
    CHECK(px[0] == Approx(1.0f).margin(1e-6));
    CHECK(px[1] == 0.0f);
    CHECK(px[3] == 1.0f);
    CHECK(s.mask(2, 2, 0) == 0x00ff);  // the masks stay as they are
}

TEST_CASE("over resolve: a translucent layer's crack in front of an opaque layer", "[ops][over]") {
    // Layer 0 red at 0.5 in front of layer 1 grey, opaque everywhere; layer 0 misses 4 sub-samples.
    Scene s(2, {0.5f, 1.0f}, {kRed, kGrey});
    s.mask(2, 2, 0) = 0x0fff;
    float* px = s.px(2, 2);
    px[3] = 1.0f;
    REQUIRE(closeLayerCracks(s.coverage(), s.rgba.data(), nullptr) == 1);
    // Those 4 sub-samples gain 0.5 red and lose 0.5 of the grey behind: 4/16 of it.
    for (int c = 0; c < 3; ++c)
        CHECK(px[c] == Approx(0.125 * (channel(kRed, c) - channel(kGrey, c))).margin(1e-6));
    CHECK(px[3] == 1.0f);
    // Behind a crack of the opaque layer under the translucent one: the grey over the remaining
    // transmittance 0.5 of 4 sub-samples.
    Scene t(2, {0.5f, 1.0f}, {kRed, kGrey});
    t.mask(2, 2, 1) = 0xfff0;
    REQUIRE(closeLayerCracks(t.coverage(), t.rgba.data(), nullptr) == 1);
    for (int c = 0; c < 3; ++c) CHECK(t.px(2, 2)[c] == Approx(0.125 * channel(kGrey, c)).margin(1e-6));
    CHECK(t.px(2, 2)[3] == 1.0f);
}

TEST_CASE("over resolve: silhouettes and the border stay as drawn, a pixel-wide gap closes", "[ops][over]") {
    Scene s(1, {1.0f}, {kRed});
    // An edge: columns 0 and 1 empty, column 2 half covered: an empty side, not a crack.
    for (int y = 0; y < kH; ++y) s.mask(0, y, 0) = s.mask(1, y, 0) = 0, s.mask(2, y, 0) = 0x00ff;
    for (bool gaps : {false, true}) CHECK(closeLayerCracks(s.coverage(gaps), s.rgba.data(), nullptr) == 0);
    for (float v : s.rgba) CHECK(v == 0.0f);
    // A gap a pixel wide, column 2 empty between full columns: closed in its neighbours' mean colour.
    Scene g(1, {1.0f}, {kRed});
    for (int y = 0; y < kH; ++y) g.mask(2, y, 0) = 0, g.colors[0][size_t(y * kW + 2)] = 0x123456u;
    g.colors[0][size_t(2 * kW + 1)] = 0x000010u, g.colors[0][size_t(2 * kW + 3)] = 0x000031u;
    // Unmagnified cells: a slit a pixel wide may be real, and stays open.
    CHECK(closeLayerCracks(g.coverage(false), g.rgba.data(), nullptr) == 0);
    CHECK(closeLayerCracks(g.coverage(true), g.rgba.data(), nullptr) == 3);  // rows 1 to 3; 0 and 4 border
    CHECK(g.px(2, 2)[0] == Approx(33.0 / 255).margin(1e-6));  // (0x10 + 0x31 + 1) / 2
    CHECK(g.px(2, 2)[3] == 1.0f);
    CHECK(g.px(2, 0)[3] == 0.0f);
}

TEST_CASE("over resolve: its recorded changes, negative weights too, replay bit for bit", "[ops][over]") {
    Scene s(2, {0.3f, 1.0f}, {kRed, kGrey});
    s.mask(2, 2, 0) = 0x3fff;  // a translucent crack over the opaque layer: a negative weight
    s.mask(1, 1, 1) = 0xff0f;  // an opaque crack behind the translucent layer
    s.mask(3, 2, 0) = 0x0ff0, s.mask(3, 2, 1) = 0xf0ff;
    for (size_t i = 0; i < s.rgba.size(); ++i) s.rgba[i] = float(i % 7) * 0.01f;
    const std::vector<float> drawn = s.rgba;
    std::vector<PixelEvent> log;
    const uint64_t closed = closeLayerCracks(s.coverage(), s.rgba.data(), &log);
    CHECK(closed == 3);
    bool negative = false;
    for (const PixelEvent& e : log) negative |= (e.amount & OverOperator::kNegativeBit) != 0;
    CHECK(negative);
    std::vector<float> replayed = drawn;
    replayEvents(CompositeMode::Over, log.data(), log.size(), 0, kW * kH, replayed.data(), nullptr);
    CHECK(std::memcmp(replayed.data(), s.rgba.data(), replayed.size() * sizeof(float)) == 0);
}

TEST_CASE("over resolve: gaps close where the view's cells span more than two pixels", "[ops][over]") {
    CoverageView view;
    view.step = {{{1.0, 0.0}, {0.0, 1.0}, {0.7, 0.7}}};
    CHECK_FALSE(closesGaps(view));
    view.step[2] = {{1.5, 1.5}};  // an edge of 2.1 pixels
    CHECK(closesGaps(view));
}

TEST_CASE("over resolve: a crack next to the border closes where the drawn pixels end there", "[ops][over]") {
    // Only a 3 x 3 patch is drawn, against the left or the right border: the columns searched for
    // cracks end at the drawn pixels, and the patch's centre next to the border is still found.
    for (int left : {0, kW - 3}) {
        INFO("patch from column " << left);
        Scene s(1, {1.0f}, {kRed});
        std::fill(s.masks.begin(), s.masks.end(), uint16_t(0));
        for (int y = 1; y <= 3; ++y)
            for (int x = left; x < left + 3; ++x) s.mask(x, y, 0) = 0xffffu;
        const int cx = left + 1;
        s.mask(cx, 2, 0) = 0x00ff;  // half covered, its neighbours full: a crack
        float* px = s.px(cx, 2);
        px[0] = 0.5f, px[3] = 0.5f;
        CHECK(closeLayerCracks(s.coverage(), s.rgba.data(), nullptr) == 1);
        CHECK(px[3] == 1.0f);
        CHECK(px[0] == Approx(1.0f));
    }
}

TEST_CASE("over resolve: the three rows a crack reads, at the image's first and last inner rows", "[ops][over]") {
    // The smallest image with an inner pixel: the window over rows 0 to 2 never moves.
    Scene s(1, {1.0f}, {kRed});
    LayerCoverage c = s.coverage();
    c.width = 3, c.height = 3;
    std::vector<uint16_t> masks(9, 0xffffu);
    masks[4] = 0x00ff;  // the centre half covered, its neighbours full
    c.masks = masks.data();
    CHECK(closeLayerCracks(c, s.rgba.data(), nullptr) == 1);
    // Rows 1 and 3 of the 5 x 5 image, each a crack only by what lies in the rows beside it:
    // emptying the row below the last inner row's crack makes it a silhouette.
    Scene t(1, {1.0f}, {kRed});
    t.mask(2, 1, 0) = 0x00ff, t.mask(2, 3, 0) = 0x00ff;
    CHECK(closeLayerCracks(t.coverage(), t.rgba.data(), nullptr) == 2);
    Scene u(1, {1.0f}, {kRed});
    u.mask(2, 1, 0) = 0x00ff, u.mask(2, 3, 0) = 0x00ff;
    for (int x = 0; x < kW; ++x) u.mask(x, 4, 0) = 0;
    CHECK(closeLayerCracks(u.coverage(), u.rgba.data(), nullptr) == 1);
}
