// The 'add' compositing operator of paper section 4.4. The pixel A holds premultiplied colour and
// coverage alpha_A; an incoming fragment B (premultiplied colour C_B = colour * alpha_B) is added
// with F_A = 1 and F_B = min((1 - alpha_A) / alpha_B, 1): adjoining fragments of one surface fill
// a pixel instead of darkening it as 'over' would. A pixel whose alpha reaches 1 takes no more
// light. The saturating case sets alpha to exactly 1, so "finished" (alpha >= 1) is an exact test
// that the occlusion culling of the traversal can rely on.
#pragma once

namespace isoplane {

// px: premultiplied RGBA of pixel A. rgb: the fragment's straight colour; alpha_b in (0, 1].
inline void compositeAdd(float* px, const float rgb[3], float alpha_b) {
    const float alpha_a = px[3];
    if (alpha_a >= 1.0f) return;
    const float room = 1.0f - alpha_a;
    if (alpha_b >= room) {
        // F_B = room / alpha_B, so F_B * C_B = room * colour.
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

}  // namespace isoplane
