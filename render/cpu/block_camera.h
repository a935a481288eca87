// SPDX-License-Identifier: BSD-3-Clause
// A perspective visit's box camera (band_context.h's BlockCamera): the perspective camera's
// tangent affine map at the box (render/camera/perspective.h) made into what the orthographic
// camera gives the whole image, a cell projection, a coverage view, a view direction and an area
// scale, so that the cell sources, the entries and the composite step draw the box unchanged, and
// the box's exact cell markers (ExactMarkers), which the cell sources place its cells by. The
// plan (render/plan/perspective_blocks.cpp) computes the same box maps with the same function for
// the visit's pixel rectangle, so a band's cells stay inside the rectangle it was scheduled by; a
// band computes the map of a box it draws only, not of the boxes it finds occluded.
// Internal to the renderer.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "render/cpu/band_context.h"
#include "render/cpu/magnified_shading.h"

namespace isoplane {

// The box of visit `visit` (block b) of t's perspective frame into out. False when its cells are
// too large to draw (then out is not to be used).
inline bool setBlockCamera(const Traversal& t, const BlockVisit& b, size_t visit, BlockCamera& out) {
    const PerspectiveFrame& f = *t.perspective;
    const PerspectiveVisit& pv = f.visits[visit];
    const size_t block[3] = {b.bx, b.by, b.bz}, offset[3] = {pv.ox, pv.oy, pv.oz};
    std::array<size_t, 3> first, count;
    size_t data_first[3];
    int n[3];
    for (int a = 0; a < 3; ++a) {
        data_first[a] = t.cell_origin[size_t(a)] + block[a] * kBlockCells + offset[a];
        n[a] = int(std::min<size_t>(pv.size, t.cell_end[size_t(a)] - data_first[a]));
        first[size_t(a)] = data_first[a] + t.global_origin[size_t(a)];
        count[size_t(a)] = size_t(n[a]);
    }
    const BoxMap m = boxMap(f.camera, f.spacing, first, count, kCoverageDilation);
    if (m.projection.K == 0) return false;
    ++out.serial;
    out.P.n = m.projection.n, out.P.K = m.projection.K;
    out.P.marker0 = m.projection.marker0, out.P.step = m.projection.step, out.P.vertex0 = m.projection.vertex0;
    out.markers = m.markers;
    out.view = makeAffineCoverageView(affinePixelAxes(m.affine), m.affine.dir, f.spacing, out.P, m.dilation);
    out.magnified = magnifiedCells(out.view);
    out.d = m.affine.dir;
    const std::array<double, 3>& jx = m.affine.J[0], &jy = m.affine.J[1];
    const double cx = jx[1] * jy[2] - jx[2] * jy[1], cy = jx[2] * jy[0] - jx[0] * jy[2], cz = jx[0] * jy[1] - jx[1] * jy[0];
    out.area_factor = f.spacing[0] * f.spacing[1] * f.spacing[2] * std::sqrt(cx * cx + cy * cy + cz * cz);
    out.x0 = data_first[0], out.y0 = data_first[1], out.z0 = data_first[2];
    out.nx = n[0], out.ny = n[1], out.nz = n[2];
    // The eye's cell within the box: rows before it run down, from it up (SplitOrder).
    const SplitOrder order = splitOrder(f.camera, f.spacing, first, 1);
    for (int a = 0; a < 3; ++a) out.split[size_t(a)] = int(std::min<size_t>(order.split[size_t(a)], size_t(n[a])));
    return true;
}

}  // namespace isoplane
