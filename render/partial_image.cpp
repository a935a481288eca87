// SPDX-License-Identifier: BSD-3-Clause
// Replays recorded pixel changes with the operators' own float operations (partial_image.h).
#include "render/partial_image.h"

#include "render/composite.h"
#include "render/coverage.h"

namespace isoplane {

void replayEvents(CompositeMode mode, const PixelEvent* events, size_t count, size_t first_pixel, size_t pixels,
                  float* rgba, uint16_t* masks) {
    for (size_t k = 0; k < count; ++k) {
        const PixelEvent& e = events[k];
        const size_t i = size_t(e.pixel) - first_pixel;
        if (e.pixel < first_pixel || i >= pixels) continue;
        float* px = rgba + 4 * i;
        if (mode == CompositeMode::Add) {
            float b;
            std::memcpy(&b, &e.amount, 4);
            compositeAdd4(px, unpackColor(e.color), b);
            continue;
        }
        const uint32_t had = masks[i], added = e.amount & ~had & kCoverageFull;
        if (added == 0) continue;
        const uint32_t now = had | added;
        masks[i] = uint16_t(now);
        compositeCoverageShare(px, unpackColor(e.color), added, now == kCoverageFull);
    }
}

}  // namespace isoplane
