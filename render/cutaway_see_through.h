// SPDX-License-Identifier: BSD-3-Clause
// The slits of a cut-away: sub-samples whose ray meets no surface inside the kept region
// (render/cutaway.h), which the coverage resolve must not close as cracks.
//
// Why. The resolve closes a partly covered pixel whose neighbours are all at least half covered
// (closeCoverageCracks, render/coverage.h): a crack between two neighbouring cells' planes is far
// narrower than a pixel. A cut opens gaps that narrow too: where a ray enters the region through
// one cut face in material and leaves it through another still in material, it crosses no
// surface, and the reference sees the background through that slit. Near the corner where the
// slit closes it is a fraction of a pixel wide between covered pixels, and the resolve filled it.
// Only the pixels the resolve would close are asked, one ray per empty sub-sample, so the cost
// does not depend on the image's size.
#pragma once

#include <cstdint>

#include "render/camera/camera.h"
#include "render/coverage.h"
#include "render/cutaway.h"

namespace isoplane {

// Of the sub-samples candidates of pixel (col, row) (bit 4 j + i, as forFragmentMasks, the ray
// through the sub-pixel's centre), those whose orthographic ray of cam meets no surface of the
// trilinear interpolant of samples inside region: it misses the region, or the interpolant stays
// above the isovalue (in material) from where it enters the region to where it leaves. A ray
// through empty space only is not named (the uncut resolve's rule stands there), and two
// crossings closer together than 1/16 of a cell along the ray within one cell may be missed.
uint32_t seeThroughSamples(const KeptRegion& region, const CapSamples& samples, const Camera& cam, int col, int row,
                           uint32_t candidates);

// seeThroughSamples as the coverage resolve asks it.
class CutSlits : public OpenSamples {
public:
    CutSlits(const KeptRegion& region, const CapSamples& samples, const Camera& cam)
        : region_(region), samples_(samples), cam_(cam) {}
    uint32_t open(int col, int row, uint32_t empty) const override {
        return seeThroughSamples(region_, samples_, cam_, col, row, empty);
    }

private:
    const KeptRegion& region_;
    const CapSamples& samples_;
    const Camera& cam_;
};

}  // namespace isoplane
