// SPDX-License-Identifier: BSD-3-Clause
// The reference's pixel loop for a scene beyond one opaque surface seen orthographically: layers
// composited with 'over' along each ray, cut-aways with optional caps, the perspective camera
// (render/scene_options.h and render/camera/camera.h define each; docs/design/reference.md says how
// the reference draws them). renderReference hands it every scene with layers, a cut or an eye.
#pragma once

#include <vector>

#include "formats/image/image.h"
#include "formats/volume/volume.h"
#include "render/reference/hit_shading.h"
#include "render/reference/layered_tracer.h"
#include "render/reference/reference.h"
#include "render/reference/scene_rays.h"

namespace isoplane {

// The layers a scene draws: options.surfaces, or the single opaque --iso surface in the
// lighting's colour when there are none.
std::vector<SurfaceLayer> referenceLayers(const ReferenceOptions& options);

class SceneTracer {
public:
    // volume and options must outlive the tracer. Throws isoplane::Error as SceneRays does.
    SceneTracer(const Volume& volume, const ReferenceOptions& options);

    int width() const { return rays_.width(); }
    int height() const { return rays_.height(); }

    // Row y of the image: each pixel the mean of its k x k rays' premultiplied RGBA. Thread-safe.
    void traceRow(int y, Image& image, ThreadTally* tally) const;

private:
    // The premultiplied colour and alpha of one ray through image point (x, y).
    void traceRay(double x, double y, double rgba[4], ThreadTally* tally) const;
    // The shade of crossing `x` seen along view; counts back hits.
    std::array<double, 3> shadeCrossing(const LayerCrossing& x, const std::array<double, 3>& view,
                                        ThreadTally* tally) const;

    const Volume& volume_;
    const ReferenceOptions& options_;
    std::vector<SurfaceLayer> layers_;
    std::vector<Lighting> lightings_;  // per layer: the options' lighting in the layer's colour
    std::vector<int> cap_order_;       // layer indices by rising isovalue: outer material first
    SceneRays rays_;
    LayeredTracer tracer_;
    bool central_;
};

}  // namespace isoplane
