// SPDX-License-Identifier: BSD-3-Clause
// The camera: where the volume's cells land in the image and in which order they must be drawn.
// This is the orthographic camera, shared by isorender and the reference ray caster so that both
// use exactly the same pixel grid (paper section 3: inter-pixel spacing equals inter-voxel
// spacing); the perspective camera is render/camera/perspective.h. docs/design/camera.md explains
// the contract.
//
// What the renderer asks of a camera; the perspective camera answers each in perspective.h:
//   1. Cell marker: where a cell projects, as the image position (pixels) of its footprint's
//      marker. Orthographic: affine in the cell index (cellMarker, render/camera/projection_table.h);
//      the band kernel's volume scan (BlockScan) steps it by CellProjection::step along x, which
//      relies on that affinity.
//   2. Block order: a visibility order of the grid's boxes (blocks, the cells of a block, the
//      sub-cells of a refined cell) for this camera: of two boxes on one ray, the nearer comes
//      first. Orthographic: nested loops, z outermost, each axis running the way of the sign of
//      d's component (visibilityOrder). The kernel's cell order within a block (BlockScan's fwd_x,
//      fwd_y, fwd_z) and refinement's sub-cell order read those signs from Traversal::d.
//   3. Footprint: the pixel rectangle a cell or a block of cells can touch. Orthographic: every
//      cell projects to the same polygon, translated, so one table of K x K pixel fractions per
//      sub-pixel marker position serves every cell (CellProjection), and a block's rectangle is
//      spanned by its corner cells (cellRangeFootprint). A perspective footprint varies with depth.
//   4. Per-block view direction: the direction the shading and the back-face test use for a
//      block's cells. Orthographic: d everywhere (viewDirection). Hence the intensity table
//      (render/intensity_table.h) keys its colours and projected areas by d alone and keeps one
//      entry per tuple for the whole image, the kept surface cells drop a block all of whose cells
//      face away from d (SurfaceCells::facesAway), the kernel's projected area and back-face test
//      of a tuple (its intensity entry's geometry) read Traversal::d, and the coverage view
//      (render/coverage.h) has one set of ray constants. With a direction per block those caches
//      are keyed by the block's direction and the area is computed per cell.
//   The distributed render's order of z slabs is point 2 applied to slabs (the sign of d[2]).
//
// The orthographic camera.
// World coordinates: voxel (x, y, z) sits at (x*Sx, y*Sy, z*Sz). The view direction d points from
// the eye into the scene. For azimuth a and elevation e (degrees) the eye lies in direction
// (cos e cos a, cos e sin a, sin e) from the volume, so d = -(that). World up is +z (+y when d is
// within 1e-6 of the z axis). Image axes: u = normalize(d x up) is +column and v = d x u, which
// points down the screen, is +row.
// Pixel (i, j) covers image-plane coordinates [i, i+1) x [j, j+1), where a world point p maps to
// ((p.u - origin_u) / pixel_size, (p.v - origin_v) / pixel_size). The default image just covers the
// projection of the volume's bounding box (the 8 corner samples), with pixel_size = min spacing /
// scale; width = ceil(extent_u / pixel_size), likewise height, and the box is centred in it.
// Framing::Sphere frames the box's bounding sphere instead (centre the box's centre, radius half
// its diagonal), whose projection is the same disc from every direction: every view of a volume
// gets the same image size, for turntables and other sequences. A requested size (width, height
// > 0) replaces the scale: the pixel size is the least that fits the framed extent into
// width x height pixels, and the extent is centred in them.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

namespace isoplane {

struct ViewSpec {
    double azimuth_deg = 30.0;
    double elevation_deg = 20.0;
    bool use_direction = false;   // take direction instead of azimuth / elevation
    std::array<double, 3> direction{0, 0, -1};  // eye -> scene, need not be unit
    double scale = 1.0;           // pixels per min-spacing; ignored with a requested size
    enum class Framing { Box, Sphere };
    Framing framing = Framing::Box;
    int width = 0, height = 0;    // both > 0: the image size in pixels, fitted to the framing
    // A perspective camera instead (scale and framing do not apply; the size defaults to 512 x 512):
    // d = normalize(look_at - eye), u and v as above; the ray through image point (x, y) (pixels)
    // leaves the eye in direction d + s (x - W/2) u + s (y - H/2) v, s = 2 tan(fov_deg / 2) / H;
    // only points at depth (p - eye).d >= near are drawn (NaN: 1e-3 of the volume box's diagonal).
    bool perspective = false;
    std::array<double, 3> eye{0, 0, 0}, look_at{0, 0, 0};
    double fov_deg = 40.0;  // full vertical angle, in (0, 170)
    double near = NAN;
};

struct Camera {
    std::array<double, 3> d{}, u{}, v{};  // unit view direction, image column and row axes
    double origin_u = 0, origin_v = 0;    // image-plane coordinates of pixel (0, 0)'s corner
    double pixel_size = 1;                // world units per pixel
    int width = 0, height = 0;

    // Image-plane position (in pixels) of a world point.
    double px(const std::array<double, 3>& p) const {
        return (p[0] * u[0] + p[1] * u[1] + p[2] * u[2] - origin_u) / pixel_size;
    }
    double py(const std::array<double, 3>& p) const {
        return (p[0] * v[0] + p[1] * v[1] + p[2] * v[2] - origin_v) / pixel_size;
    }
};

// Throws isoplane::Error for a zero direction, a non-finite angle or scale <= 0, a requested size
// with one side 0 or negative, or an image larger than 32768 pixels a side.
Camera makeCamera(const ViewSpec& spec, const std::array<size_t, 3>& dims,
                  const std::array<double, 3>& spacing);

// The way each volume axis runs in a visibility order of the grid's boxes: nested loops with z
// outermost and x innermost, axis a ascending when ascending[a]. Any box grid aligned with the
// volume's axes (cells, blocks of cells, sub-cells, slabs) is visited front to back this way.
struct GridOrder {
    std::array<bool, 3> ascending{true, true, true};
    // The index visited k-th of n along axis a.
    size_t at(int a, size_t k, size_t n) const { return ascending[size_t(a)] ? k : n - 1 - k; }
};

// Orthographic: if box p is in front of box q along d, then on the outermost axis on which they
// differ p is nearer the eye, so running each axis along the sign of d's component (a zero
// component: either way, taken ascending) visits p first.
inline GridOrder visibilityOrder(const Camera& cam) {
    return GridOrder{{cam.d[0] >= 0, cam.d[1] >= 0, cam.d[2] >= 0}};
}

// The unit view direction (eye -> scene) for the cells of the world box [lo, hi]: what shading
// and the back-face test use there. Orthographic: d, whatever the box.
inline std::array<double, 3> viewDirection(const Camera& cam, const std::array<double, 3>& /*lo*/,
                                           const std::array<double, 3>& /*hi*/) {
    return cam.d;
}

}  // namespace isoplane
