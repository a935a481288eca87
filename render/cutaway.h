// SPDX-License-Identifier: BSD-3-Clause
// Cut-aways in the renderer's terms (render/scene_options.h Cutaway defines what is kept): the
// kept region as a list of half-spaces in cell index coordinates, the tests that let the
// traversal skip whole blocks and cells beyond it, the sub-sample masks that remove the cut part
// of a fragment drawn in a cell the region's boundary crosses, and the cap faces.
//
// Why half-spaces in index coordinates. The crop box is six half-spaces and a clip plane one, so
// one list serves both; world point p = S (x) for index point x, so the half-space n.p <= d is
// (n S).x <= d, and the tests on cells and blocks are one dot product and one bound per
// half-space. A half-space that keeps the whole volume box is dropped: it cuts nothing, and
// leaving it out keeps the image of a crop of the whole volume, or of a plane beyond it, the same
// bit for bit as the image without one (the cells' dilated polygons reach slightly outside the box).
//
// Why a fragment is cut by sub-sample. A fragment is the plane n.x = rho of its cell, drawn at the
// sub-samples whose rays meet it inside the (dilated) cell (render/coverage.h). Along the ray through
// screen offset s the meeting point is x(s) = (e rho + s_u G + s_v H) / (n.e): affine in s, and so
// is any half-space's value m.x(s) - d there. A sub-sample is kept when every half-space holds at
// its meeting point: the fragment with exactly its cut-away part removed.
//
// Why caps are drawn first. The kept region is convex, so a ray enters it once. Every fragment
// drawn lies in the region, hence behind the entry point; where the entry point is on a cut face
// and in material (the trilinear interpolant above the isovalue), the cut face is the first thing
// the sub-sample's ray meets, and covering that sub-sample before the cells are drawn is what the
// front-to-back order would give. A cut face seen from behind (where the ray leaves the region) is
// never in front of a drawn fragment for an opaque surface, and is not drawn, like back faces.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "formats/volume/scalar_type.h"
#include "render/camera/camera.h"
#include "render/coverage.h"
#include "render/partial_image.h"
#include "render/scene_options.h"
#include "render/shading.h"

namespace isoplane {

// The index-space half-space m.x <= d; normal: the world normal pointing out of the kept region
// (unit), which shades its cap.
struct IndexHalfSpace {
    std::array<double, 3> m{};
    double d = 0;
    std::array<double, 3> normal{};
};

// g(x, y) = c + gx x + gy y of the image point (x, y), pixels.
struct ImageAffine {
    double c = 0, x = 0, y = 0;
    double at(double px, double py) const { return c + x * px + y * py; }
};

// Where the rays enter the kept region through one cut's face: the image points where every
// bound is >= 0 (> 0 where strict), a convex polygon; entry: the index point where such a ray
// enters, affine in the image point for the orthographic camera.
struct EntryFace {
    int cut = 0;  // index into KeptRegion::cuts
    std::vector<ImageAffine> bounds;
    std::vector<uint8_t> strict;
    std::array<ImageAffine, 3> entry;
};

// The kept region of a frame. cuts: the half-spaces that cut the volume box, crop faces first.
struct KeptRegion {
    std::vector<IndexHalfSpace> cuts;
    std::array<size_t, 3> dims{};     // of the whole volume
    std::array<double, 3> spacing{};  // world units per index step
    // The index box holding the kept region: the crop box, else the volume's [0, dims - 1].
    std::array<double, 3> box_lo{}, box_hi{};
    bool cap = false;
    std::vector<uint32_t> cap_colors;  // with cap: the packed colour of each cut's face
    // For the view (planEntryFaces): the cut faces rays enter the region through, and the pixel
    // rectangle (inclusive) the kept box projects to.
    std::vector<EntryFace> faces;
    int col0 = 0, col1 = -1, row0 = 0, row1 = -1;
    // Without cap: per pixel (rows of the image), the sub-samples whose ray enters the region
    // through a cut face (exposeRows); the back sides of the planes are drawn there only.
    std::vector<uint16_t> exposed;
    bool empty() const { return cuts.empty(); }
};

// The image points whose rays enter the kept region through the face of cut `cut`, for one
// orthographic view.
void planEntryFaces(KeptRegion& region, const Camera& cam);

// The sub-samples of pixel (col, row) (bit 4 j + i, as forFragmentMasks) in face f.
uint32_t faceMask(const EntryFace& f, int col, int row);

// Rows [row0, row1) of exposed (width pixels each, as KeptRegion::exposed): per pixel the
// sub-samples in any of region's entry faces.
void exposeRows(const KeptRegion& region, int row0, int row1, int width, uint16_t* exposed);

// The kept region of cut for a volume of dims samples spaced by spacing. Throws isoplane::Error
// for more than Cutaway::kMaxPlanes planes, a plane whose numbers are not finite or whose normal
// is zero, and a crop range outside 0 <= lo < hi <= dims - 1.
KeptRegion makeKeptRegion(const Cutaway& cut, const std::array<size_t, 3>& dims,
                          const std::array<double, 3>& spacing);

// With region.cap: each cut face's colour, lit by lighting (its surface colour) and seen along d.
void shadeCaps(KeptRegion& region, const Lighting& lighting, const std::array<double, 3>& d);

enum class BoxSide : uint8_t { Inside, Cut, Outside };

// Where the index box [lo, hi] lies: inside every half-space, outside one, or crossed.
// Outside when it lies wholly beyond one half-space (a box beyond the region's corner only is
// reported as Cut: the cut masks then remove all of it).
inline BoxSide boxSide(const KeptRegion& region, const double lo[3], const double hi[3]) {
    bool inside = true;
    for (const IndexHalfSpace& h : region.cuts) {
        double centre = 0, reach = 0;
        for (int k = 0; k < 3; ++k) {
            centre += h.m[k] * 0.5 * (lo[k] + hi[k]);
            reach += std::fabs(h.m[k]) * 0.5 * (hi[k] - lo[k]);
        }
        if (centre - reach > h.d) return BoxSide::Outside;
        inside &= centre + reach <= h.d;
    }
    return inside ? BoxSide::Inside : BoxSide::Cut;
}

// The cells [first, first + count) of the whole volume (global indices), their polygons'
// dilation included.
inline BoxSide cellRangeSide(const KeptRegion& region, const size_t first[3], const int count[3]) {
    double lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
        lo[k] = double(first[k]) - kCoverageDilation;
        hi[k] = double(first[k]) + double(count[k]) + kCoverageDilation;
    }
    return boxSide(region, lo, hi);
}

// Whether the cell at global index cell itself (not its dilated polygons) lies beyond one of
// region's half-spaces or on its boundary. Such a cell of the cut boundary reaches into the
// region by its polygons' dilation only, over the cells on the kept side, which draw that part
// themselves; where that sliver is the back side of its plane it shows where the trilinear
// surface has none (the rims where a cut face meets the surface at a shallow angle), so a back
// side is not drawn there.
inline bool cellBeyondCut(const KeptRegion& region, const std::array<size_t, 3>& cell) {
    for (const IndexHalfSpace& h : region.cuts) {
        double low = 0;  // the least value of m.x over the cell's box
        for (int k = 0; k < 3; ++k) low += h.m[k] * (double(cell[size_t(k)]) + (h.m[k] < 0 ? 1.0 : 0.0));
        if (low >= h.d) return true;
    }
    return false;
}

// Where each cell of a block lies against the kept region, decided once per block. A half-space
// whose normal runs along one index axis (a crop face, a clip plane along an axis) classifies a
// cell by that one coordinate, so its verdicts over the block are a bit per cell layer; bit i of
// outside[a] / cut[a] is for the block's cells at first[a] + i along axis a. The other
// half-spaces (oblique) are tested cell by cell (obliqueCellSide). Per cell the verdict is the
// one cellRangeSide gives: each half-space's test is the same arithmetic (the zero terms of an
// axis-aligned normal add exact zeros), and the region's verdict combines them alike.
struct BlockCellSides {
    uint32_t outside[3] = {0, 0, 0}, cut[3] = {0, 0, 0};
    bool oblique = false;  // some half-space is not along an axis
};
BlockCellSides blockCellSides(const KeptRegion& region, const size_t first[3], const int count[3]);

// cellRangeSide of the one cell at global index cell, over the oblique half-spaces only.
BoxSide obliqueCellSide(const KeptRegion& region, const size_t cell[3]);

// Whether the cells [first, first + count) along axis a (global indices) lie wholly beyond one of
// region's half-spaces along that axis: cellRangeSide's Outside from those half-spaces, for any
// range of cells along the other axes.
bool axisRangeOutside(const KeptRegion& region, int a, size_t first, int count);

// cellRangeSide of the cells [first, first + count) over the oblique half-spaces only (Inside
// when there are none).
BoxSide obliqueRangeSide(const KeptRegion& region, const size_t first[3], const int count[3]);

// The cut of one fragment: half-space k holds at the meeting point of the ray through screen
// offset s (pixels from the cell's vertex 0) when base[k] + du[k] s_u + dv[k] s_v <= 0.
struct FragmentCut {
    int count = 0;
    float base[Cutaway::kMaxPlanes + 6], du[Cutaway::kMaxPlanes + 6], dv[Cutaway::kMaxPlanes + 6];
    float ou = 0, ov = 0;  // the footprint's first pixel's corner is at screen offset (-ou, -ov)
    bool none = false;     // the fragment is edge-on: nothing kept
    // The back side of a plane: only the sub-samples of exposed (KeptRegion::exposed from the
    // footprint's first pixel, rows exposed_stride apart) are kept.
    const uint16_t* exposed = nullptr;
    int64_t exposed_stride = 0;

    // The 4 x 4 sub-sample mask (bit 4 j + i, as forFragmentMasks) of footprint pixel (col, row)
    // where every half-space holds (and, for a back side, exposed). Out of line: the composite
    // step's pixel loop, shared with the uncut fragments, stays small.
    uint32_t mask(int row, int col) const;
};

// The cut of the fragment n.x = rho (cell index coordinates, n.e > 0 to be drawn) of the cell
// whose vertex 0 is at global index cell, in view, with the marker's sub-pixel position (fu, fv),
// drawn in a footprint of K x K pixels. A half-space that holds at every sub-sample of the
// footprint is left out, and one that holds at none makes the cut none: the masks are those the
// per-sub-sample test gives (the bounds allow for its float rounding).
FragmentCut fragmentCut(const KeptRegion& region, const CoverageView& view, const float n[3], float rho,
                        const std::array<size_t, 3>& cell, float fu, float fv, int K);

// The samples a cap reads: the real samples (stored units) and the isovalue.
struct CapSamples {
    const void* data = nullptr;
    ScalarType type = ScalarType::UInt8;
    std::array<size_t, 3> dims{};  // of data (the whole volume)
    double iso = 0;
};

// The per-pixel buffers of a coverage render that caps are drawn into.
struct CapTarget {
    int width = 0;
    float* rgba = nullptr;
    uint16_t* coverage = nullptr;
    uint8_t* finished = nullptr;  // nullptr without occlusion
    size_t finished_stride = 0;
};

// Covers the sub-samples of rows [row0, row1) whose ray enters the kept region through a cut face
// in material, with that face's colour; the rows' masks must be empty and planEntryFaces done.
// Returns the pixels changed; each change (pixel, colour, mask) is appended to events when given.
uint64_t drawCaps(const KeptRegion& region, const CapSamples& samples, int row0, int row1, const CapTarget& target,
                  std::vector<PixelEvent>* events);

}  // namespace isoplane
