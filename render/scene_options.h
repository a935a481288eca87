// SPDX-License-Identifier: BSD-3-Clause
// What a scene holds beyond one opaque isosurface: translucent layers and cut-aways. Shared by the
// renderer (render/renderer.h RenderOptions) and the reference ray caster (render/reference/
// reference.h ReferenceOptions) so that both are told the same scene in the same words; the
// meaning of each field is defined once here and both must follow it exactly, because the
// reference is what the renderer's accuracy is measured against.
// World coordinates are render/camera/camera.h's: voxel (x, y, z) sits at (x*Sx, y*Sy, z*Sz).
#pragma once

#include <array>
#include <vector>

namespace isoplane {

// One isosurface of a layered scene. A ray (a sub-sample) composites the layers it crosses front
// to back with 'over' in premultiplied RGBA (C += (1 - A) a c, A += (1 - A) a), each crossing
// shaded with its layer's colour. The surface is where the interpolant crosses iso, on the same
// material side as a single --iso surface.
struct SurfaceLayer {
    double iso = 0;                       // physical units (Volume::value_scale/value_offset applied)
    double opacity = 1;                   // in (0, 1]
    std::array<double, 3> color{0.90, 0.86, 0.78};  // surface colour, each in 0..1
};

// The kept region: the world points p with n.p <= d for every plane (n, d) = (p[0..2], p[3]) (a
// plane cuts away the side its normal points to), inside the crop box when has_crop. crop[a] is
// [lo, hi] in sample indices along axis a (fractional allowed, 0 <= lo < hi <= dims[a] - 1).
// With cap, where a cut face passes through material (the interpolant on the material side of
// the isovalue) that face is drawn, shaded with the cutting plane's normal pointing out of the
// kept region.
struct Cutaway {
    static constexpr int kMaxPlanes = 6;
    std::vector<std::array<double, 4>> planes;
    bool has_crop = false;
    std::array<std::array<double, 2>, 3> crop{{{0, 0}, {0, 0}, {0, 0}}};
    bool cap = false;

    bool empty() const { return planes.empty() && !has_crop; }
};

}  // namespace isoplane
