// SPDX-License-Identifier: BSD-3-Clause
// The plane a cut cell is drawn with (render/cutaway.h): fitted to the cell's real samples rather
// than taken from its tuple's table normal. Internal to the renderer.
//
// Why. Where a cut face meets the surface at a shallow angle, the rim of the cut (the line where
// the cell's plane meets the face) moves by the plane's error divided by the sine of that angle,
// and a table normal's quantization is a few degrees: enough to move the rim of a crop by a
// sub-sample or more, one way or the other, along its whole length (with the tuples' planes, 71 %
// of the sphere crop's squared error against the reference is in the rims' partly covered
// pixels). A cut cell's plane through its real edge crossings, along the trilinear gradient
// there, follows the trilinear surface the reference casts rays against. Only cut cells pay for it: their shape is
// computed per cell instead of per tuple, and they are a thin shell of the cells drawn.
#pragma once

#include <cmath>

#include "render/cell_samples.h"
#include "render/coverage.h"

namespace isoplane {

// A cut cell's fragment: its shape for the view and its plane offset.
struct CutCellPlane {
    FragmentShape shape;
    float rho = 0;
};

// The centroid c of the edge crossings of the trilinear interpolant of real samples v (vertex
// i = 4x + 2y + z, CellWork::value's order) at iso, cell index coordinates. False without one.
inline bool realCrossingCentroid(const float v[8], float iso, float c[3]) {
    float sum[3] = {0, 0, 0};
    int crossings = 0;
    for (int i = 0; i < 8; ++i)
        for (int axis = 0; axis < 3; ++axis) {
            const int bit = 4 >> axis, j = i | bit;
            if ((i & bit) || (v[i] > iso) == (v[j] > iso)) continue;
            const float t = (iso - v[i]) / (v[j] - v[i]);
            for (int k = 0; k < 3; ++k) sum[k] += float((i >> (2 - k)) & 1);
            sum[axis] += t;
            ++crossings;
        }
    if (crossings == 0) return false;
    for (float& x : sum) x /= float(crossings);
    c[0] = sum[0], c[1] = sum[1], c[2] = sum[2];
    return true;
}

// The plane of the cut cell with real samples v at iso in view, drawn as its plane's back side
// when back (then the normal points to falling values): through the real edge crossings'
// centroid, normal to the trilinear gradient there, its offset refined by planeOffset's fit.
// False when that plane does not face the eye on the side drawn, or is not defined (no crossing,
// a vanishing or non-finite gradient): then the tuple's plane stands.
inline bool cutCellPlane(const CoverageView& view, const float v[8], float iso, bool back, CutCellPlane* out) {
    float c[3], g[3];
    if (!realCrossingCentroid(v, iso, c)) return false;
    trilinearGradient(v, c, g);
    const float len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    if (!(len > 0) || !std::isfinite(len)) return false;
    const float sign = back ? -1.0f : 1.0f;
    const float n[3] = {sign * g[0] / len, sign * g[1] / len, sign * g[2] / len};
    if (!(n[0] * view.e[0] + n[1] * view.e[1] + n[2] * view.e[2] > 0)) return false;
    const double p[3] = {c[0], c[1], c[2]};
    if (!fragmentShapeAt(view, n, offsetAlong(n, p), &out->shape)) return false;
    out->shape.back_side = back ? 1 : 0;
    out->rho = planeOffset(out->shape, v, iso);
    return true;
}

}  // namespace isoplane
