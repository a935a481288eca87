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
// The plane of a fragment is the table's normal n (cell index coordinates) through the centroid p
// of the cell's edge crossings of its quantized tuple (linear interpolation along each edge whose
// ends straddle the level): the table gives the orientation, the crossings the position, which the
// table does not store. The centroid lies in the cell, so every straddling cell with a normal has a
// polygon, including the table's holes (whose least-squares plane misses the cell).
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

#include "render/projection_table.h"
#include "render/view.h"

namespace isoplane {

constexpr int kCoverageGrid = 4;  // sub-samples per pixel side
constexpr uint32_t kCoverageFull = 0xffffu;
// Half-width of the overlap between neighbouring cells' polygons, in cells. Measured on the
// built-in sphere and engine 80 (docs/accuracy.md): 0 leaves cracks between independently fitted
// planes; larger values thicken silhouettes.
constexpr double kCoverageDilation = 0.125;

// What a tuple's fragment needs for a view, computed once per distinct tuple (intensity_table.h
// keeps it beside the colour). Screen offsets are in pixels from the cell's vertex 0.
struct FragmentShape {
    float slab_base[3];     // e_k rho + eps (n.e): the slab test's lower bound moved to 0
    float slab_g[3];        // G_k
    float slab_h[3];        // H_k
    float slab_width;       // (1 + 2 eps) (n.e)
    float centroid[3];      // p: the edge crossings' centroid, cell index coordinates
    // The polygon's screen offsets u_min, u_max, v_min, v_max in 1/256 pixel, rounded outwards.
    int16_t bbox[4];
    float pad;
};
static_assert(sizeof(FragmentShape) == 64, "one shape per cache line");

// The view's constants for the ray test.
struct CoverageView {
    std::array<double, 3> a{}, b{}, e{};  // index-space steps per pixel column, per pixel row, per unit depth
    std::array<double, 2> vertex0{0, 0};  // vertex 0's screen offset from the footprint marker
    std::array<std::array<double, 2>, 3> step{};  // screen offset per unit of each index axis
    double fixed_scale = 1024;           // fixed-point units per slab unit
    double dilation = kCoverageDilation;
};

// footprint: the renderer's cell projection table, built with
// coverageFootprintMargin(camera, spacing) so that the dilated polygons fit in its footprint.
CoverageView makeCoverageView(const Camera& camera, const std::array<double, 3>& spacing,
                              const CellProjection& footprint);

// How far (pixels) a dilated polygon can reach beyond the cell's undilated projection.
double coverageFootprintMargin(const Camera& camera, const std::array<double, 3>& spacing);

// The shape of the fragment with unit normal n (cell index coordinates, towards increasing values,
// facing the eye: n.e > 0) of the quantized tuple q at level. Returns false when the tuple has no
// edge crossing (then nothing is drawn).
bool makeFragmentShape(const CoverageView& view, const float n[3], const uint8_t q[8], double level,
                       FragmentShape* out);

// The 4 x 4 sub-sample masks (bit 4 j + i: column i, row j of the pixel's sub-samples) that the
// fragment covers in each pixel of a K x K footprint whose first pixel is at screen offset
// -(vertex0 + f) from the cell's vertex 0, f = the marker's sub-pixel position in [0, 1)^2.
// masks[row * K + col]; pixels outside the polygon's bounding box get 0.
void fragmentMasks(const CoverageView& view, const FragmentShape& shape, int K, float fu, float fv,
                   uint16_t* masks);

}  // namespace isoplane
