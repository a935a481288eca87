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

#include <smmintrin.h>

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

// The same operator on the four channels at once; rgb1 = (r, g, b, 1). Bit for bit the result of
// compositeAdd (each lane is one multiply and one add, and -ffp-contract=off forbids fusing).
inline void compositeAdd4(float* px, __m128 rgb1, float alpha_b) {
    const float alpha_a = px[3];
    if (alpha_a >= kFinishedAlpha) return;
    const float room = 1.0f - alpha_a;
    const bool fill = alpha_b >= room;
    __m128 v = _mm_add_ps(_mm_loadu_ps(px), _mm_mul_ps(rgb1, _mm_set1_ps(fill ? room : alpha_b)));
    if (fill) v = _mm_blend_ps(v, _mm_set1_ps(1.0f), 8);
    _mm_storeu_ps(px, v);
}

}  // namespace isoplane
