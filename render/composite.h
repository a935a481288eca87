// SPDX-License-Identifier: BSD-3-Clause
// The 'add' compositing operator of paper section 4.4. The pixel A holds premultiplied colour and
// coverage alpha_A; an incoming fragment B (premultiplied colour C_B = colour * alpha_B) is added
// with F_A = 1 and F_B = min((1 - alpha_A) / alpha_B, 1): adjoining fragments of one surface fill
// a pixel instead of darkening it as 'over' would. Written without the division: with straight
// colour c, F_B alpha_B = min(1 - alpha_A, alpha_B) = t, and the update is C_A += c t,
// alpha_A += t. The saturating case sets alpha to exactly 1.
// A pixel whose alpha has reached kFinishedAlpha takes no more light; the occlusion culling of the
// traversal relies on exactly this test (a block or cell whose pixels are all finished cannot
// change the image), so skipping never changes a pixel.
#pragma once

#include <cstdint>
#include "common/simd.h"

namespace isoplane {

constexpr float kFinishedAlpha = 1.0f;

// px: premultiplied RGBA of pixel A. rgb: the fragment's straight colour; alpha_b in (0, 1].
inline void compositeAdd(float* px, const float rgb[3], float alpha_b) {
    const float alpha_a = px[3];
    if (alpha_a >= kFinishedAlpha) return;
    const float room = 1.0f - alpha_a;
    if (alpha_b >= room) {
        px[0] += room * rgb[0];
        px[1] += room * rgb[1];
        px[2] += room * rgb[2];
        px[3] = 1.0f;
    } else {
        px[0] += alpha_b * rgb[0];
        px[1] += alpha_b * rgb[1];
        px[2] += alpha_b * rgb[2];
        px[3] = alpha_a + alpha_b;
    }
}

ISOPLANE_SIMD_KERNELS_BEGIN

// The same operator on the four channels at once and without branches (whether a fragment fills
// its pixel is unpredictable); rgb1 = (r, g, b, 1). Bit for bit the result of compositeAdd: with
// t = min(1 - alpha_A, alpha_B) each lane is one multiply and one add (-ffp-contract=off forbids
// fusing), and the alpha lane is set to exactly 1 when the fragment fills the pixel. A finished
// pixel (alpha_A = 1, the only value >= kFinishedAlpha) gets t = 0, and so does alpha_b = 0: both
// leave the pixel unchanged, so callers need not test either case. Returns 1 when the pixel is
// finished afterwards (it was, or this fragment filled it), else 0: for a finished pixel room = 0
// <= alpha_b, so the fill test holds exactly when the pixel ends at alpha 1.
// b4: alpha_b in all four lanes.
inline int compositeAdd4(float* px, simd::f32x4 rgb1, simd::f32x4 b4) {
    using simd::f32x4;
    static_assert(kFinishedAlpha == 1.0f, "the branchless form relies on 'finished' meaning alpha = 1");
    const f32x4 p = f32x4::load(px);
    const f32x4 room = f32x4::splat(1.0f) - simd::broadcast<3>(p);
    const f32x4 fill = simd::greaterEqual(b4, room);
    const f32x4 t = simd::select(fill, room, b4);
    const f32x4 v = p + rgb1 * t;
    const f32x4 lane3 = simd::bitsToFloat(simd::i32x4(0, 0, 0, -1));
    simd::select(fill & lane3, f32x4::splat(1.0f), v).store(px);
    return simd::signMask(fill) & 1;
}

inline int compositeAdd4(float* px, simd::f32x4 rgb1, float alpha_b) {
    return compositeAdd4(px, rgb1, simd::f32x4::splat(alpha_b));
}

// (R, G, B) / 255 and 1 of a colour packed as the intensity and shading tables store it (byte 0
// red): the bytes widened, converted and scaled at once. Every fragment colour passes through
// here, so a fragment is fully described by its packed colour (render/partial_image.h relies on it).
inline simd::f32x4 unpackColor(uint32_t e) {
    using simd::f32x4;
    return simd::blend<0x8>(simd::toFloat(simd::i32x4::fromBytes(e)) * f32x4::splat(1.0f / 255.0f), f32x4::splat(1.0f));
}

// The coverage operator's pixel update (render/coverage.h): `added` sub-samples, newly covered,
// take the colour rgb1 = (r, g, b, 1); their share is a multiple of 1/16, exact in float, and a
// pixel whose mask became full gets alpha exactly 1.
// k / 16 for k = 0 ..= 16, as float(k) * (1.0f / 16.0f) gives it: one load a pixel, where the
// conversion and the product are three instructions more.
struct CoverageShares {
    float of[17];
    constexpr CoverageShares() : of() {
        for (int k = 0; k <= 16; ++k) of[k] = float(k) * (1.0f / 16.0f);
    }
};
inline constexpr CoverageShares kCoverageShares{};

inline void compositeCoverageShare(float* px, simd::f32x4 rgb1, uint32_t added, bool full) {
    using simd::f32x4;
    const f32x4 share = f32x4::splat(kCoverageShares.of[simd::popcount(added)]);
    (f32x4::load(px) + rgb1 * share).store(px);
    if (full) px[3] = 1.0f;
}

ISOPLANE_SIMD_KERNELS_END

}  // namespace isoplane
