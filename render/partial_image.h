// SPDX-License-Identifier: BSD-3-Clause
// Partial images for sort-last compositing (docs/design/distributed.md): the record of every change a
// render made to its pixels, so that the renders of the parts of a volume, each from an empty
// image, can be combined into exactly the image of the whole volume.
//
// Why a record and not the partial image itself. Neither operator combines partial images
// exactly. 'add' (composite.h) clips a pixel's alpha at 1 and keeps the colour of the fragments
// that came first: its alpha composes (min(1, min(1, a) + b) = min(1, a + b) for a, b >= 0), its
// colour does not, since a part behind receives only the room the parts in front leave and which
// of its fragments fill that room depends on their order. Coverage masks (coverage.h) give each
// sub-sample the colour of its first fragment, but a pixel keeps only the sum of its sub-samples'
// colours, so a part behind cannot take back the share of a sub-sample the part in front covered.
// Both operators do combine exactly when the changes of the part behind are applied, one by one in
// their order, to the pixels the part in front left: a change is a fragment's packed colour and
// its alpha_B ('add') or the sub-samples it newly covered (coverage), and applying it repeats the
// operator's own float operations (each operator's replay; replayEvents in render/ops/operator.h).
//
// Why that is exact. Parts whose cells are each a run of the traversal's visibility order, and
// that are taken in that order, see every pixel's fragments in the sequence the whole volume's
// render does. A part starts from an empty pixel where the whole render has the parts in front's
// result, so it covers or fills no more than the whole render does: what it culls as finished the
// whole render finds finished too (coverage only grows; alpha only grows and the float operations
// are monotone). Replaying its changes over the front's pixels therefore reproduces the whole
// render's float operations in order: coverage bits already taken drop out (m & ~had), and a
// pixel already finished takes t = 0.
//
// What a part's own image is. Its render's image (Renderer::render with events) is exactly the
// replay of its records onto empty pixels, followed in coverage mode by the crack resolve
// (coverage.h: closeCoverageCracks), which changes only pixels whose mask is not full, making them
// opaque, while every pixel it leaves has the alpha of its coverage (popcount / 16, 1 only when
// full). So a part that composites first at some pixels can start from its own image there and
// needs only to replay the records of the pixels its resolve closed (alpha 1, mask not full).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "render/renderer.h"

namespace isoplane {

// One fragment's change of one pixel.
struct PixelEvent {
    uint32_t pixel;   // y * width + x in the whole image
    uint32_t color;   // the fragment's packed colour (composite.h: unpackColor)
    uint32_t amount;  // coverage: the sub-sample bits it newly covered; 'add': alpha_B's float bits
};
static_assert(sizeof(PixelEvent) == 12, "sent as 12 bytes");

inline uint32_t floatBits(float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
}

}  // namespace isoplane
