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
#include "render/simd.h"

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

// The same operator on the four channels at once and without branches (whether a fragment fills
// its pixel is unpredictable); rgb1 = (r, g, b, 1). Bit for bit the result of compositeAdd: with
// t = min(1 - alpha_A, alpha_B) each lane is one multiply and one add (-ffp-contract=off forbids
// fusing), and the alpha lane is set to exactly 1 when the fragment fills the pixel. A finished
// pixel (alpha_A = 1, the only value >= kFinishedAlpha) gets t = 0, and so does alpha_b = 0: both
// leave the pixel unchanged, so callers need not test either case. Returns 1 when the pixel is
// finished afterwards (it was, or this fragment filled it), else 0: for a finished pixel room = 0
// <= alpha_b, so the fill test holds exactly when the pixel ends at alpha 1.
// b4: alpha_b in all four lanes.
inline int compositeAdd4(float* px, __m128 rgb1, __m128 b4) {
    static_assert(kFinishedAlpha == 1.0f, "the branchless form relies on 'finished' meaning alpha = 1");
    const __m128 p = _mm_loadu_ps(px);
    const __m128 room = _mm_sub_ps(_mm_set1_ps(1.0f), _mm_shuffle_ps(p, p, _MM_SHUFFLE(3, 3, 3, 3)));
    const __m128 b = b4;
    const __m128 fill = _mm_cmpge_ps(b, room);
    const __m128 t = _mm_blendv_ps(b, room, fill);
    const __m128 v = _mm_add_ps(p, _mm_mul_ps(rgb1, t));
    const __m128 lane3 = _mm_castsi128_ps(_mm_setr_epi32(0, 0, 0, -1));
    _mm_storeu_ps(px, _mm_blendv_ps(v, _mm_set1_ps(1.0f), _mm_and_ps(fill, lane3)));
    return _mm_movemask_ps(fill) & 1;
}

inline int compositeAdd4(float* px, __m128 rgb1, float alpha_b) { return compositeAdd4(px, rgb1, _mm_set1_ps(alpha_b)); }

// (R, G, B) / 255 and 1 of a colour packed as the intensity and shading tables store it (byte 0
// red): the bytes widened, converted and scaled at once. Every fragment colour passes through
// here, so a fragment is fully described by its packed colour (render/partial_image.h relies on it).
inline __m128 unpackColor(uint32_t e) {
    return _mm_blend_ps(
        _mm_mul_ps(_mm_cvtepi32_ps(_mm_cvtepu8_epi32(_mm_cvtsi32_si128(int(e)))), _mm_set1_ps(1.0f / 255.0f)),
        _mm_set1_ps(1.0f), 0x8);
}

// The coverage operator's pixel update (render/coverage.h): `added` sub-samples, newly covered,
// take the colour rgb1 = (r, g, b, 1); their share is a multiple of 1/16, exact in float, and a
// pixel whose mask became full gets alpha exactly 1.
inline void compositeCoverageShare(float* px, __m128 rgb1, uint32_t added, bool full) {
    const __m128 share = _mm_set1_ps(float(__builtin_popcount(added)) * (1.0f / 16.0f));
    _mm_storeu_ps(px, _mm_add_ps(_mm_loadu_ps(px), _mm_mul_ps(rgb1, share)));
    if (full) px[3] = 1.0f;
}

}  // namespace isoplane
