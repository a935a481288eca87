// SPDX-License-Identifier: BSD-3-Clause
// Sub-pixel coverage compositing: the alternative to the paper's 'add' (section 4.4) that closes.
//
// Why. The paper spreads a fragment's projected area evenly over its whole cell's projection
// (section 4.3) and lets 'add' clip a pixel's sum at 1. The sum a pixel receives from a closed
// surface then fluctuates around 1 with the lattice (the "screen door"): the excess is clipped,
// the deficit stays, and 43 % of a sphere's interior pixels end below alpha 1.
//
// What. Each pixel keeps a 4 x 4 mask of sub-samples at the centres of a regular grid (the points
// isoref shoots its 4 x 4 rays through). A fragment covers the sub-samples whose ray meets its
// plane inside the cell (dilated by kCoverageDilation of a cell on every side, so that the planes
// of neighbouring cells, fitted independently, overlap instead of leaving cracks). Masks combine by
// union in front-to-back order: a sub-sample takes the colour of the first fragment that covers
// it, like a 16-sample z-buffer, and a pixel's alpha is the fraction of its sub-samples covered.
// Alpha therefore reaches exactly 1 where the surface closes and stays fractional at silhouettes.
//
// The plane of a fragment is the table's normal n (cell index coordinates) at an offset the table
// does not store: first that of the centroid p of the edge crossings of the quantized tuple
// (linear interpolation along each edge whose ends straddle the level), which lies in the cell, so
// that every straddling cell with a normal has a polygon, including the table's holes (whose
// least-squares plane misses the cell); then, per cell, refined from the cell's real samples
// (planeOffset) so that neighbouring cells' planes meet.
//
// The ray test. With e = d / S (the view direction in index units per world unit) and a, b the
// index-space steps of one pixel along the image's columns and rows, the ray through screen offset
// s = (s_u, s_v) from the cell's vertex 0 is x(t) = s_u a + s_v b + t e, and it meets n.x = rho at
// x(s) with (n.e) x(s) = e rho + s_u G + s_v H, G = (n.e) a - (n.a) e, H = (n.e) b - (n.b) e.
// For a front-facing plane n.e > 0, so "x(s) in the dilated cell" is, per axis k,
//   -eps (n.e) <= e_k rho + s_u G_k + s_v H_k <= (1 + eps) (n.e),
// three slabs in the image plane whose coefficients stay bounded even for planes seen edge-on. They
// are evaluated in 16-bit fixed point, eight sub-samples per instruction.
#pragma once

#include <array>
#include <cstdint>

#include "render/camera/projection_table.h"
#include "render/camera/camera.h"

namespace isoplane {

constexpr int kCoverageGrid = 4;  // sub-samples per pixel side
constexpr uint32_t kCoverageFull = 0xffffu;
// Half-width of the overlap between neighbouring cells' polygons, in cells. Measured on the ten
// scenes of docs/results/2026-12-12-speed-vs-error.md: 0 leaves cracks between independently fitted planes, larger values
// thicken silhouettes and occluding edges (engine 80: 45.1 dB at 1/32, 43.9 at 1/16, 41.0 at 1/8
// against the trilinear reference); 1/16 with the resolve's crack closing keeps fewer than 1 % of
// the sphere's interior pixels below opaque.
constexpr double kCoverageDilation = 0.0625;

// What a tuple's fragment needs for a view, computed once per distinct tuple (intensity_table.h
// keeps it beside the colour). Screen offsets are in pixels from the cell's vertex 0.
struct FragmentShape {
    float normal[3];        // n, cell index coordinates
    float slab_eps;         // eps (n.e): the slab test's lower bound moved to 0
    float rho;              // the tuple's plane offset n.p (p: its edge crossings' centroid)
    float alpha;            // the projected area in pixels (statistics), set by the intensity table
    // The screen offsets u_min, u_max, v_min, v_max (1/256 pixel, rounded outwards) of every
    // polygon n.x = rho' with |rho' - rho| <= kPlaneShift, in the dilated cell.
    int16_t bbox[4];
    // The slab coefficients in the view's fixed point (CoverageView::fixed_scale): G_k and H_k
    // per pixel and per eighth of a pixel, and the slab width (1 + 2 eps) (n.e).
    int16_t slab_g[3], slab_h[3], slab_g8[3], slab_h8[3];
    int16_t slab_width;
    int16_t refine;         // 1: draw the cell as 8 sub-cells (RenderOptions::refine), else 0
    int16_t back_side;      // 1: the back side of its plane, drawn only where a cut-away exposes it
    int16_t reserved;
};
static_assert(sizeof(FragmentShape) == 64, "one shape per cache line");

// How far a cell's own plane offset (planeOffset) may move from its tuple's, in cells along n.
constexpr double kPlaneShift = 0.25;

// The view's constants for the ray test.
struct CoverageView {
    std::array<double, 3> a{}, b{}, e{};  // index-space steps per pixel column, per pixel row, per unit depth
    std::array<double, 2> vertex0{0, 0};  // vertex 0's screen offset from the footprint marker
    std::array<std::array<double, 2>, 3> step{};  // screen offset per unit of each index axis
    double fixed_scale = 1024;           // fixed-point units per slab unit
    double dilation = kCoverageDilation;
    // The dilated cell's corners (vertex numbering) and their screen offsets from vertex 0.
    std::array<std::array<double, 3>, 8> corner{};
    std::array<std::array<double, 2>, 8> corner_screen{};
};

// footprint: the renderer's cell projection table, built with
// coverageFootprintMargin(camera, spacing) so that the dilated polygons fit in its footprint.
CoverageView makeCoverageView(const Camera& camera, const std::array<double, 3>& spacing,
                              const CellProjection& footprint);

// The coverage view of an affine (oblique parallel) projection: pixel_axes[0] and [1] the world
// steps of one pixel along the image's columns and rows, dir the unit direction of its parallel
// rays (the perspective camera's per-block map, render/camera/perspective.h); footprint as above.
// dilation: the polygons' (CoverageView::dilation), at least kCoverageDilation.
CoverageView makeAffineCoverageView(const std::array<std::array<double, 3>, 2>& pixel_axes,
                                    const std::array<double, 3>& dir, const std::array<double, 3>& spacing,
                                    const CellProjection& footprint, double dilation);

// The view of the cells' half-size sub-cells (refinement, paper section 7): the same pixels, with
// index steps doubled and screen steps halved, for K x K footprints of the parent cell. A sub-cell
// (ox, oy, oz) in {0, 1}^3 uses its parent's footprint with the marker position shifted by
// subcellShift.
CoverageView makeSubcellView(const CoverageView& cell_view, int K);
std::array<float, 2> subcellShift(const CoverageView& cell_view, int ox, int oy, int oz);

// How far (pixels) a dilated polygon can reach beyond the cell's undilated projection.
double coverageFootprintMargin(const Camera& camera, const std::array<double, 3>& spacing);

// The shape of the fragment with unit normal n (cell index coordinates, towards increasing values,
// facing the eye: n.e > 0) of the quantized tuple q at level. Returns false when the tuple has no
// edge crossing (then nothing is drawn).
bool makeFragmentShape(const CoverageView& view, const float n[3], const uint8_t q[8], double level,
                       FragmentShape* out);

// The tuple's plane offset n.p, p the centroid of the edge crossings of the quantized tuple q at
// level (FragmentShape::rho, before its rounding to float). Returns false when q has no crossing.
bool crossingOffset(const float n[3], const uint8_t q[8], double level, double* rho);

// The parts of makeFragmentShape that do not depend on the view, for a caller that draws one tuple
// under many views (the perspective camera's boxes): the centroid p of q's edge crossings at level
// (false when q has none), and n.p as crossingOffset computes it; and the shape for a view from
// that offset, the same shape as makeFragmentShape(view, n, q, level) when rho = offsetAlong(n, p).
bool crossingCentroid(const uint8_t q[8], double level, double p[3]);
double offsetAlong(const float n[3], const double p[3]);
bool fragmentShapeAt(const CoverageView& view, const float n[3], double rho, FragmentShape* out);

// The plane offset rho of the cell with real samples v[0..7] (data units) at isovalue iso, for the
// shape's normal n: the least-squares fit v_i ~ alpha (n.p_i) + beta over the vertices that end a
// crossing edge (the edge-crossings marking of paper section 4.1, on the real values), solved for
// alpha (n.x) + beta = iso. Neighbouring cells share their face's samples, so their planes meet
// far more closely than those of their independently quantized tuples. Falls back to the tuple's
// offset when the fit is degenerate, and stays within kPlaneShift of it.
float planeOffset(const FragmentShape& shape, const float v[8], float iso);

// The resolve after the traversal. A sub-sample crack between two neighbouring cells' planes is
// far narrower than a pixel, while a silhouette has empty pixels beside it; so a pixel at least
// half covered (kCloseMinSamples of 16) whose eight neighbours all are too lies inside the
// surface's projection, and is made opaque with its colour scaled to full coverage (its
// sub-samples' mean colour). Decided from the masks alone, which it leaves unchanged, so the result
// does not depend on the order pixels are visited. Border pixels are left as they are. Returns the
// number of pixels closed. Rows [row0, row1) of an image of width x height.
constexpr int kCloseMinSamples = 8;
uint64_t closeCoverageCracks(const uint16_t* masks, int width, int height, int row0, int row1, float* rgba);

// Which of a pixel's empty sub-samples (bit 4 j + i, as forFragmentMasks) are no crack: their
// ray is known to meet no surface (a cut-away's slit, render/cutaway_see_through.h).
struct OpenSamples {
    virtual ~OpenSamples() = default;
    virtual uint32_t open(int col, int row, uint32_t empty) const = 0;
};

// closeCoverageCracks, leaving empty the sub-samples open names: a pixel it closes is covered
// at every other sub-sample, its colour scaled to that coverage; nothing to close is a pixel left
// as it is. With open nullptr, closeCoverageCracks bit for bit.
uint64_t closeCoverageCracks(const uint16_t* masks, int width, int height, int row0, int row1, float* rgba,
                             const OpenSamples* open);

}  // namespace isoplane
