// SPDX-License-Identifier: BSD-3-Clause
// The 'over' operator's resolve after the traversal: the cracks between neighbouring cells'
// planes closed layer by layer (render/ops/over.h, docs/design/compositing.md "'over'").
//
// A layer's crack is a pixel whose mask of that layer is not full, at least half covered, with its
// eight neighbours at least half covered too: the test of the coverage resolve (render/coverage.h,
// closeCoverageCracks) for a crack narrower than a pixel between neighbouring cells' independently
// fitted planes. On a view whose cells are magnified (closesGaps) the planes also miss each other
// by gaps a pixel wide, narrower than a cell: there a pixel is a crack, whatever it holds, when
// both columns beside it or both rows above and below it are at least half covered (a silhouette
// has an empty side). Unmagnified, such a pixel may be a real slit between parts, as wide as a
// cell, and stays open. Its sub-samples the layer missed are taken as the layer's. Unlike the
// single surface, the pixel cannot just be scaled to full coverage: a crack in
// an opaque layer let whatever is behind it through, and a crack in a translucent layer left the
// layers behind it unattenuated. So the resolve recomputes the pixel's per-layer weights (the sum
// over sub-samples of the transmittance in front of a layer times its opacity, / 16) from the
// masks before and after closing and adds the difference, each layer's share in that layer's
// colour at the pixel. Both weights take the layers at a sub-sample in ascending isovalue, which
// is front to back for nested closed surfaces seen from outside (the only order the masks keep);
// where that is not the order, the two computations share the error and their difference stays
// small. Decided from the masks alone, which it leaves unchanged, so the result does not depend
// on the order pixels are visited or on the threads. Border pixels are left as they are.
#pragma once

#include <cstdint>
#include <vector>

#include "render/coverage.h"
#include "render/partial_image.h"

namespace isoplane {

// What the resolve reads of a layered render of width x height pixels.
struct LayerCoverage {
    const uint16_t* masks = nullptr;  // layers masks a pixel: layer L's at p * layers + L
    // Per layer, per pixel: the packed colour (composite.h) of the layer's last fragment there;
    // read only where the layer's mask is not empty.
    const uint32_t* const* colors = nullptr;
    const float* opacity = nullptr;  // per layer, in (0, 1]; 1 is an opaque layer
    int layers = 0;
    int width = 0, height = 0;
    bool close_gaps = false;  // closesGaps of the view
    uint32_t closable = ~0u;  // the layers (bit L) whose cracks are closed
};

// The longest projected cell edge (pixels) beyond which gaps a pixel wide are cracks.
constexpr double kGapCellPixels = 2.0;
// closeLayerCracks of a render whose layers keep two sheets each (Traversal::layer_depths): layer
// L's masks at p * 2 layers + 2 L (first sheet) and + 1 (second), colors[L] its two colour planes
// of width x height one after the other, opacity[L] its opacity. Only first sheets' cracks close.
uint64_t closeSheetCracks(const uint16_t* masks, const std::vector<const uint32_t*>& colors,
                          const std::vector<float>& opacity, int width, int height, bool close_gaps, float* rgba,
                          std::vector<PixelEvent>* log);

// Whether view's longest projected cell edge exceeds kGapCellPixels.
bool closesGaps(const CoverageView& view);

// Closes every layer's cracks in rgba (premultiplied RGBA, width x height), pixels whose opaque
// layers then cover all 16 sub-samples with alpha exactly 1. Each change is one 'over' composite
// per layer, appended to *log (when given) as the traversal records its own, so that replaying the
// traversal's changes and then these repeats the image. Returns the number of pixels changed.
uint64_t closeLayerCracks(const LayerCoverage& in, float* rgba, std::vector<PixelEvent>* log);

}  // namespace isoplane
