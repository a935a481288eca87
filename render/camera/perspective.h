// SPDX-License-Identifier: BSD-3-Clause
// The perspective camera: the second camera beside the orthographic one (camera.h), chosen once
// per frame. docs/design/camera.md explains how it answers the camera contract's four questions.
//
// Conventions (shared with the reference ray caster): world coordinates are camera.h's. The eye
// sits at ViewSpec::eye and looks along d = normalize(look_at - eye); world up is +z (+y when d is
// within 1e-6 of the z axis); u = normalize(d x up) is +column and v = d x u is +row. Pixel (i, j)
// covers [i, i+1) x [j, j+1); the ray through image point (x, y) (pixels) leaves the eye in
// direction d + s (x - W/2) u + s (y - H/2) v, s = 2 tan(fov / 2) / H. Only points at depth
// (p - eye).d >= near are drawn.
//
// The camera's answers:
//   1. Cell marker and 3. footprint: the perspective map is not affine, so each drawn box of
//      cells (a block, or a part of one near the eye) gets the affine map tangent to it at its
//      centre (blockAffine), with a bound on how far that map can place any point of the box
//      from its true image position. The box is drawn like an orthographic block whose
//      projection is that affine map: its CellProjection steps and footprint size K follow from
//      the map (affineCellProjection), so fragment shapes depend on the box's direction and scale.
//   2. Block order: from a point, a ray runs away from the eye's coordinate on every axis, so
//      nested loops (z outermost) that run each axis away from the eye's slab, first from it
//      upwards and then from below it downwards, visit any box before the boxes behind it on a
//      ray (SplitOrder). The same rule orders blocks, the cells of a block and the parts of a
//      subdivided block.
//   4. Per-block view direction: the direction from the eye to the box's centre (AffineView::dir),
//      the direction of the affine map's parallel rays.
#pragma once

#include <array>
#include <cstddef>

#include "render/camera/camera.h"
#include "render/camera/projection_table.h"

namespace isoplane {

struct PerspectiveCamera {
    std::array<double, 3> eye{}, d{}, u{}, v{};  // the eye, the unit view direction and image axes
    int width = 0, height = 0;
    double s = 1;     // 2 tan(fov / 2) / height: ray slope per pixel at unit depth
    double near = 0;  // the least depth drawn, world units
};

// Throws isoplane::Error for an eye equal to look_at, a non-finite eye or look_at, a field of view
// outside (0, 170) degrees, a near distance that is not finite and > 0 (NaN: the default, 1/1000
// of the volume box's diagonal), an image size under 1 or over 32768 pixels a side (0 x 0: 512 x 512).
PerspectiveCamera makePerspectiveCamera(const ViewSpec& spec, const std::array<size_t, 3>& dims,
                                        const std::array<double, 3>& spacing);

// The image-plane axes and view direction as an orthographic Camera (d, u, v, width, height), for
// code that reads only those; its origin and pixel size are not a projection.
Camera imageAxes(const PerspectiveCamera& cam);

// The image position (pixels) and depth of a world point; x and y are meaningful for depth > 0.
struct ImagePoint {
    double x = 0, y = 0, depth = 0;
};
ImagePoint projectPoint(const PerspectiveCamera& cam, const std::array<double, 3>& p);

// The unit direction of the ray through image point (x, y) (pixels).
std::array<double, 3> rayDirection(const PerspectiveCamera& cam, double x, double y);

// The perspective map's tangent at the centre c of a world box: image position ~ at_origin + J p
// (pixels, p a world point). Its null direction is dir = normalize(c - eye): the map is a parallel
// projection along dir, the box's view direction. error_px bounds, over every point of the box,
// the distance in pixels (per image axis) between the tangent map's position and the true one;
// infinite when the box reaches within its half diagonal of the eye's depth. min_depth is the
// least depth of the box's corners: below near, part of the box is not to be drawn.
struct AffineView {
    std::array<std::array<double, 3>, 2> J{};  // d(column)/dp, d(row)/dp: pixels per world unit
    std::array<double, 2> at_origin{0, 0};     // the map's image position of the world origin
    std::array<double, 3> dir{0, 0, 1};
    double error_px = 0;
    double min_depth = 0;
    double max_depth = 0;  // the greatest depth of the box's corners
};
AffineView blockAffine(const PerspectiveCamera& cam, const std::array<double, 3>& lo, const std::array<double, 3>& hi);

// What decides whether a box is drawn as it is or split (planPerspectiveBlocks): blockAffine's
// error_px, min_depth and max_depth, the same numbers, without the map. A box that is split needs
// no map of its own, and most boxes of a frame are.
struct BoxReach {
    double error_px = 0, min_depth = 0, max_depth = 0;
};
BoxReach boxReach(const PerspectiveCamera& cam, const std::array<double, 3>& lo, const std::array<double, 3>& hi);
// blockAffine with the box's depths known: reach is boxReach(cam, lo, hi).
AffineView blockAffine(const PerspectiveCamera& cam, const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                       const BoxReach& reach);

// The cell marker and footprint size of cells drawn with an affine map (camera point 1 and 3): the
// steps, marker0 and vertex0 of a CellProjection as buildCellProjection computes them for an
// orthographic camera, margin pixels of room around the cell's projection (coverage). Neither the
// fraction table nor the cover masks are built (the occlusion test then reads every footprint
// pixel). K = 0 when a cell would cover more than 16 x 16 pixels.
CellProjection affineCellProjection(const AffineView& view, const std::array<double, 3>& spacing, double margin);

// How far (pixels) a coverage polygon, dilated by kCoverageDilation of a cell, reaches beyond the
// cell's projection under the affine map (coverageFootprintMargin's rule).
double affineFootprintMargin(const AffineView& view, const std::array<double, 3>& spacing, double dilation);

// The world directions of one pixel step along the image's columns and rows within the plane
// orthogonal to view.dir: J applied to pixel_axes[0] is (1, 0), to pixel_axes[1] (0, 1).
std::array<std::array<double, 3>, 2> affinePixelAxes(const AffineView& view);

// The map a box of cells is drawn with: count[a] cells from cell first[a] on each axis (camera
// cell indices), its tangent affine map and the cell projection of that map, with room for
// coverage polygons dilated by `dilation` of a cell (projection.K = 0: cells too large to draw).
// Two neighbouring boxes' maps may place their shared face up to the sum of their error bounds
// apart, so their polygons are dilated by that much more (in cells, at most a quarter of a cell):
// the boxes overlap rather than leave a crack between them.
struct BoxMap {
    AffineView affine;
    CellProjection projection;
    double dilation = 0;  // of the box's polygons, in cells
};
// reach: the box's boxReach when known, else nullptr.
BoxMap boxMap(const PerspectiveCamera& cam, const std::array<double, 3>& spacing, const std::array<size_t, 3>& first,
              const std::array<size_t, 3>& count, double dilation, const BoxReach* reach = nullptr);


// A visibility order of a grid of n boxes per axis from a point eye: along axis a the boxes
// split[a], split[a] + 1, ..., n - 1, then split[a] - 1, ..., 0, axes nested with z outermost.
// split[a] is the index of the box holding the eye's coordinate, clamped to 0 .. n (0: the eye
// lies below the grid, every box ascending; n: above it, every box descending).
struct SplitOrder {
    std::array<size_t, 3> split{0, 0, 0};
    // The index visited k-th of n along axis a (split clamped to n).
    size_t at(int a, size_t k, size_t n) const {
        const size_t s = split[size_t(a)] < n ? split[size_t(a)] : n;
        return k < n - s ? s + k : s - 1 - (k - (n - s));
    }
};
// The order of boxes of size box_cells cells per axis whose grid starts at cell first_cell, for
// the eye of cam (cell i spans world [i S, (i + 1) S] on each axis).
SplitOrder splitOrder(const PerspectiveCamera& cam, const std::array<double, 3>& spacing,
                      const std::array<size_t, 3>& first_cell, size_t box_cells);

}  // namespace isoplane
