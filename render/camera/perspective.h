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
//      centre (blockAffine). Each cell's marker is its centre's exact projection (ExactMarkers);
//      only the fragment's shape is the box's linear map, with a bound on how far that places
//      any point of a cell from its true image position. The box is drawn like an orthographic
//      block whose projection is that affine map: its CellProjection steps and footprint size K
//      follow from the map (affineCellProjection), so fragment shapes depend on the box's
//      direction and scale.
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

// The perspective map's tangent at the centre c of a world box of cells (spacing: a cell's
// edges): image position ~ at_origin + J p (pixels, p a world point). Its null direction is
// dir = normalize(c - eye): the map is a parallel projection along dir, the box's view direction.
// Per image axis, over every point of the box, marker_px bounds the distance in pixels between
// the tangent map's position and the true one. A cell drawn with its centre q projected exactly
// and its shape from the map (p drawn at P(q) + J (p - q)) lands within error_px of the true
// position for every point p of the cell (docs/design/camera.md derives both). Both are infinite
// when the box reaches within its half diagonal of the eye's depth. min_depth is the least depth
// of the box's corners: below near, part of the box is not to be drawn.
struct AffineView {
    std::array<std::array<double, 3>, 2> J{};  // d(column)/dp, d(row)/dp: pixels per world unit
    std::array<double, 2> at_origin{0, 0};     // the map's image position of the world origin
    std::array<double, 3> dir{0, 0, 1};
    double error_px = 0;   // of a cell's shape about its exact marker
    double marker_px = 0;  // of the tangent map itself: how far an exact marker moves from the map's
    double min_depth = 0;
    double max_depth = 0;  // the greatest depth of the box's corners
};
AffineView blockAffine(const PerspectiveCamera& cam, const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                       const std::array<double, 3>& spacing);

// What decides whether a box is drawn as it is or split (planPerspectiveBlocks): blockAffine's
// error_px, min_depth and max_depth, the same numbers, without the map. A box that is split
// needs no map of its own, and most boxes of a frame are.
struct BoxReach {
    double error_px = 0, min_depth = 0, max_depth = 0;
};
BoxReach boxReach(const PerspectiveCamera& cam, const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                  const std::array<double, 3>& spacing);
// blockAffine with the box's bounds and depths known: reach is boxReach(cam, lo, hi, spacing).
AffineView blockAffine(const PerspectiveCamera& cam, const std::array<double, 3>& lo, const std::array<double, 3>& hi,
                       const BoxReach& reach);

// The exact cell markers of a box (camera point 1): the marker of cell (x, y, z) (camera cell
// indices) is offset + (X, Y) / Z with (X, Y, Z) = origin + x step[0] + y step[1] + z step[2],
// the ray from the eye to the cell's centre in the coordinates (u, v, s d). offset places the
// cell's linear shape (the box's CellProjection) about that point as the linear marker places
// it about the map's image of the centre. Every cell source computes a marker with
// markerRow and rowMarkerAt, so cells read from the samples and from kept cells land on the same
// bits.
struct ExactMarkers {
    std::array<double, 3> origin{};
    std::array<std::array<double, 3>, 3> step{};
    std::array<double, 2> offset{};
};
ExactMarkers exactMarkers(const PerspectiveCamera& cam, const std::array<double, 3>& spacing, const AffineView& view,
                          const CellProjection& projection);
// The ray of cell (x, y, z), the first of a row whose cells follow along x.
struct MarkerRow {
    double X = 0, Y = 0, Z = 0;
};
inline MarkerRow markerRow(const ExactMarkers& m, size_t x, size_t y, size_t z) {
    MarkerRow r;
    const double i[3] = {double(x), double(y), double(z)};
    double* out[3] = {&r.X, &r.Y, &r.Z};
    for (int c = 0; c < 3; ++c)
        *out[c] = m.origin[size_t(c)] + i[0] * m.step[0][size_t(c)] + i[1] * m.step[1][size_t(c)] + i[2] * m.step[2][size_t(c)];
    return r;
}
// The marker (u, v) of cell i of the row: one division per cell.
inline void rowMarkerAt(const ExactMarkers& m, const MarkerRow& r, int i, double& mu, double& mv) {
    const double k = double(i);
    const double inv = 1.0 / (r.Z + k * m.step[0][2]);
    mu = m.offset[0] + (r.X + k * m.step[0][0]) * inv;
    mv = m.offset[1] + (r.Y + k * m.step[0][1]) * inv;
}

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
// cell indices), its tangent affine map, the cell projection of that map, with room for
// coverage polygons dilated by `dilation` of a cell (projection.K = 0: cells too large to draw),
// and its cells' exact markers. Two neighbouring cells (of one box or of two) may place their
// shared face up to the sum of their error bounds apart, so the polygons are dilated by that
// much more (in cells, at most a quarter of a cell): cells overlap rather than leave a crack.
struct BoxMap {
    AffineView affine;
    CellProjection projection;
    ExactMarkers markers;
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
