// SPDX-License-Identifier: BSD-3-Clause
// The difference picture isocompare --diff writes: amplified absolute colour error, with the
// silhouette disagreements painted in colours that cannot come from the error itself.
#include <algorithm>
#include <cmath>

#include "render/metrics/metrics.h"
#include "runtime/isoplane.h"

namespace isoplane {

Image differenceImage(const Image& reference, const Image& test, double gain) {
    if (reference.width != test.width || reference.height != test.height) {
        throw Error("Cannot build a difference image of images of different sizes.");
    }
    Image out(reference.width, reference.height);
    const size_t n = size_t(reference.width) * size_t(reference.height);
    for (size_t i = 0; i < n; ++i) {
        const float* a = &reference.rgba[i * 4];
        const float* b = &test.rgba[i * 4];
        float* o = &out.rgba[i * 4];
        bool in_a = a[3] >= kCoveredAlpha, in_b = b[3] >= kCoveredAlpha;
        if (in_a && !in_b) {
            o[0] = 1; o[1] = 0; o[2] = 1;
        } else if (in_b && !in_a) {
            o[0] = 0; o[1] = 1; o[2] = 1;
        } else {
            for (int c = 0; c < 3; ++c) o[c] = float(std::min(1.0, gain * std::fabs(double(a[c]) - b[c])));
        }
        o[3] = 1;
    }
    return out;
}

}  // namespace isoplane
