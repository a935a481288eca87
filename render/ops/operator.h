// SPDX-License-Identifier: BSD-3-Clause
// Compositing operators: how fragments combine into a pixel, as one type per operator and one
// registry row per type (render/ops/registry.cpp). docs/design/compositing.md explains the
// contract; this header states it.
//
// An operator type Op is a struct of static members only, so that a caller templated on Op (the
// CPU band kernel, the replay loop below) inlines every call: Op::composite forwards to the
// inline function of render/composite.h the kernel would call directly, and the compiler removes
// the forwarding call (the instructions are the same). That is how the kernel's hot calls,
// compositeAdd4 and compositeCoverageShare, become AddOperator::composite and
// CoverageOperator::composite without a speed loss: a kernel templated on a CompositeMode takes
// Op = OperatorOf<kMode>::type (or Op itself as its parameter), and each
// `if constexpr (kMode == ...)` branch becomes a call of Op's member of the same name. No virtual call and no function pointer lies on the per-fragment path;
// the registry's function pointers are taken per list of events or per tile.
//
// What Op provides (every member static):
//   kMode, kName            the CompositeMode it implements and its name on command lines;
//   kKeepsMasks             whether each pixel carries a 16-bit mask beside its RGBA (coverage);
//   kResolves               whether its resolve can change pixels (needs kKeepsMasks): the tile
//                           compositor then reopens, exchanges summaries and resolves tiles;
//   kDrawsPolygons          the CPU band kernel's fragment: the polygon where the cell's plane
//                           crosses it (sub-sample masks, refinement, holes placed through the
//                           cell's edge crossings), else the cell's projected area spread over its
//                           footprint by the cell projection table (paper section 4.3);
//   finished(px)            the occlusion test: true when no later fragment can change pixel px,
//                           so that the traversal may skip whatever covers only finished pixels;
//   composite(px, ...)      the per-fragment update the renderer applies (signature per operator);
//   replay(e, px, mask)     applies one recorded change (render/partial_image.h) with exactly the
//                           float operations composite applied when it was recorded;
//   noteOwn(e, mask)        folds one of a part's own changes into its pixel's mask (the state a
//                           resolve of the part's own tiles needs); a no-op without masks;
//   reopens(px, mask)       true when a part's own image holds pixel px only after the resolve
//                           changed it: the tile compositor empties such a pixel and replays its
//                           changes instead, so that the resolve sees the unresolved pixel;
//   resolve(masks, width, height, row0, row1, rgba)
//                           the pass after the traversal over rows [row0, row1) (0 changes
//                           without one), returning the pixels it changed;
//   summary(mask), expand(bit)
//                           what the resolve reads of a neighbouring pixel, as one bit, and the
//                           mask that stands in for a neighbour known only by that bit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "render/partial_image.h"
#include "render/renderer.h"
#include "runtime/isoplane.h"

namespace isoplane {

// The operator type of a mode; each operator's own header specializes it.
template <CompositeMode kMode>
struct OperatorOf;

// One registry row: an operator type's members as functions, for the code that dispatches per list
// of changes or per tile (partial-image replay, tile compositing) rather than per fragment.
struct CompositeOperator {
    CompositeMode mode;
    const char* name;
    bool keeps_masks;
    bool resolves;  // its resolve can change pixels: the tile compositor then exchanges summaries
    // Applies events[0..count) in order to pixels [first_pixel, first_pixel + pixels) of rgba (and
    // masks, when kept), both indexed from first_pixel; events outside that range are ignored.
    void (*replay)(const PixelEvent* events, size_t count, size_t first_pixel, size_t pixels, float* rgba,
                   uint16_t* masks);
    void (*note_own)(const PixelEvent& e, uint16_t* mask);
    bool (*reopens)(const float* px, uint16_t mask);
    uint64_t (*resolve)(const uint16_t* masks, int width, int height, int row0, int row1, float* rgba);
    bool (*summary)(uint16_t mask);
    uint16_t (*expand)(bool bit);
};

template <class Op>
void replayWith(const PixelEvent* events, size_t count, size_t first_pixel, size_t pixels, float* rgba,
                uint16_t* masks) {
    for (size_t k = 0; k < count; ++k) {
        const PixelEvent& e = events[k];
        const size_t i = size_t(e.pixel) - first_pixel;
        if (e.pixel < first_pixel || i >= pixels) continue;
        Op::replay(e, rgba + 4 * i, Op::kKeepsMasks ? masks + i : nullptr);
    }
}

// The row of operator type Op: a new operator is its type and this call in the registry.
template <class Op>
constexpr CompositeOperator operatorRow() {
    static_assert(Op::kKeepsMasks || !Op::kResolves, "a resolve reads the masks");
    return {Op::kMode,    Op::kName,    Op::kKeepsMasks, Op::kResolves, &replayWith<Op>,
            &Op::noteOwn, &Op::reopens, &Op::resolve,    &Op::summary,  &Op::expand};
}

// Applies events[0..count) in order to the pixels [first_pixel, first_pixel + pixels) of an image,
// whose premultiplied RGBA is rgba and, for an operator that keeps masks (coverage), whose
// sub-sample masks are masks (both indexed from first_pixel), with op's replay. Events outside
// that range are ignored.
inline void replayEvents(const CompositeOperator& op, const PixelEvent* events, size_t count, size_t first_pixel,
                         size_t pixels, float* rgba, uint16_t* masks) {
    op.replay(events, count, first_pixel, pixels, rgba, masks);
}
// The same with the registry's operator of mode.
void replayEvents(CompositeMode mode, const PixelEvent* events, size_t count, size_t first_pixel, size_t pixels,
                  float* rgba, uint16_t* masks);

// Every operator, one row each, in CompositeMode order.
const std::vector<CompositeOperator>& compositeOperators();
// The row of mode; Error for a mode without one.
const CompositeOperator& compositeOperator(CompositeMode mode);

}  // namespace isoplane
