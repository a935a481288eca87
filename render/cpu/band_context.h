// SPDX-License-Identifier: BSD-3-Clause
// What the units of one band's traversal share (render/cpu/band_loop.h): the band's constants and
// counters, and the work list of a block's surface cells that the cell sources fill and the
// entries and composite steps read. The units copy the context's references into members of their
// own, so that a hot loop reads a field through one load, as a single class would.
// Internal to the renderer.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "render/traversal.h"

namespace isoplane {

// A surface cell found in a block, waiting to be composited.
struct CellWork {
    IntensityTable::Slot* slot;  // the tuple's intensity slot (prefetched)
    uint8_t q[8];
    int fu, fv;      // footprint's first pixel
    uint8_t sx, sy;  // marker's sub-pixel position
    bool own;        // counted by this band
    bool inside;     // footprint inside the image and the band
    bool cut;        // volume scan with a cut-away: the kept region's boundary crosses the cell
    float frac_u, frac_v;  // coverage mode: the marker's exact sub-pixel position
    // The cell's real samples less its first one, and the isovalue less it, subtracted in double:
    // plane offsets and gradients depend on differences only, which float keeps for data on any
    // scale and offset (samples of 1 + 1e-12 x, or of 1e6 + x).
    float value[8];
    float iso;
    uint32_t x, y, z;  // central normals: the cell's lowest corner
    // From the surface-cell cache (Traversal::surface_cells) instead of value and iso: the plane
    // offset (coverage) and the outward shading normal of real normals, (0, 0, 0) for the entry's.
    float offset;
    float shade[3];
};

// The composite step of operator Op (render/ops/operator.h) for samples T: a class with
//   Step(const BandContext& ctx, const T* data);
//   EntryResolver<Op>& entries();                      the entries its cells read;
//   void compositeBlock(const CellWork* work, int count);  draws a block's cells in order.
// Each step's header specializes it (render/cpu/composite_add.h, composite_coverage.h).
template <class Op, class T>
struct CompositeStep;

// The most cells a block holds: the length of a work list.
constexpr size_t kWorkCells = size_t(kBlockCells) * kBlockCells * kBlockCells;

// The surface cells a block scan met and those it found occluded, owned by this band.
struct ScanCounts {
    uint64_t surface_cells = 0, cells_occluded = 0;
};

// What a perspective visit's box is drawn with (Traversal::perspective): the affine map tangent to
// the camera at its centre as a cell projection and a coverage view, its view direction and
// scale, its cells (sample indices of the traversed data) and, per axis, the local index of the
// cell holding the eye's coordinate (render/camera/perspective.h's SplitOrder within the box).
struct BlockCamera {
    CellProjection P;
    ExactMarkers markers;  // the box's cell markers (P's marker0 and steps give its linear map's)
    CoverageView view;
    std::array<double, 3> d{};
    double area_factor = 1;
    size_t x0 = 0, y0 = 0, z0 = 0;
    int nx = 0, ny = 0, nz = 0;
    std::array<int, 3> split{0, 0, 0};
    bool magnified = false;  // magnifiedCells(view): decided once per box, not per fragment
    uint32_t serial = 0;  // changes with every box a band draws: what the box's entries are kept by
};

// The band rows [band_lo, band_hi) of the image, clipped to it; occlusion only with a
// finished-pixel map (traversal.h).
struct BandContext {
    Traversal& t;
    BandCounters& c;
    std::vector<PixelEvent>* log;  // every pixel change, when recorded (partial_image.h)
    // A perspective frame's current box (set by the band loop before its cells are gathered);
    // P refers to its projection then, else to the traversal's.
    BlockCamera block;
    const CellProjection& P;
    float* pixels;
    int W, H, band_lo, band_hi;
    bool occlusion;
    uint8_t* fin_map;

    BandContext(Traversal& traversal, int row0, int row1, Image& image, BandCounters& counters,
                std::vector<PixelEvent>* events)
        : t(traversal), c(counters), log(events), P(traversal.perspective ? block.P : *traversal.projection), pixels(image.rgba.data()),
          W(traversal.width), H(traversal.height), band_lo(std::max(row0, 0)), band_hi(std::min(row1, traversal.height)),
          occlusion(traversal.occlusion && traversal.finished != nullptr),
          fin_map(occlusion ? traversal.finished : nullptr) {}
};

}  // namespace isoplane
