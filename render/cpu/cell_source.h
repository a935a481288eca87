// SPDX-License-Identifier: BSD-3-Clause
// Cell sources: where the band loop (render/cpu/band_loop.h) gets a block's surface cells. Two
// sources give the same cells in the same order with the same tuples: the volume scan
// (render/cpu/volume_scan.h) reads the samples, the kept cells (render/cpu/kept_cells.h) read the
// surface cells collected for an isovalue (surface_cells.h). A source provides
//   void advance(size_t visit)     before the block of visit `visit` (kept: locate it, prefetch
//                                  the next one's cells);
//   bool blockFacesAway() const    every cell of that block faces away (then it is skipped);
//   int gather(const BlockScan<T>& s, ScanCounts& counts)
//                                  the block's surface cells in traversal order into s.work, those
//                                  whose footprint misses the band or is finished left out
//                                  (placeCell); returns their number.
// This file holds what both share: a block's scan constants, its cell rows in traversal order,
// and the placement of a cell's footprint. Internal to the renderer.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

#include "common/simd.h"
#include "render/cell_samples.h"
#include "render/cpu/band_context.h"
#include "render/cpu/occlusion.h"
#include "render/ops/operators.h"

namespace isoplane {

template <class T>
struct Rows {
    const T *p00, *p01, *p10, *p11;  // rows (y, z), (y, z+1), (y+1, z), (y+1, z+1)
};

// The constants of one block's cell scan, copied into a local: the byte stores of the tuples may
// alias any object, so values read through the traversal or a unit inside the cell loop would be
// reloaded after each of them.
ISOPLANE_SIMD_KERNELS_BEGIN  // its vector fields' layout is the backend's
template <class T>
struct BlockScan {
    size_t X, Y, XY;
    const T* data;
    const T* end;
    int K, n, W, H, band_lo, band_hi;
    bool fwd_x, fwd_y, fwd_z, occlusion, keep_values, keep_position, separate_values;
    // A perspective box holding the eye's coordinate on an axis: the local index of the eye's
    // cell there, cells from it rising first, then those below it falling; 0: fwd_* alone.
    int split_x, split_y, split_z;
    void (*load_values)(const void*, size_t, size_t, size_t, double, float*, float*);
    uint8_t* fin_map;
    size_t fs;
    simd::f64x2 step_uv, n_pd;
    simd::i32x4 n_max;
    const CellQuantLut* cell_lut;
    IntensityTable* intensity;
    CellWork* work;
    size_t x0, y0, z0;  // the block's first cell
    int nx, ny, nz;     // its cells along each axis
    // Every footprint of the block inside the image and the band, with a pixel to spare
    // against rounding between the rectangle and the markers: no per-cell tests needed.
    bool block_inside;
};
ISOPLANE_SIMD_KERNELS_END

// Block b's scan constants that do not depend on a view: its cells and samples in t's grid, and
// the quantization; data: the traversed samples (Traversal::data). The view's fields are unset.
template <class T>
BlockScan<T> makeGridScan(const Traversal& t, const T* data, const BlockVisit& b) {
    BlockScan<T> s;
    s.X = t.dims[0], s.Y = t.dims[1], s.XY = s.X * s.Y;
    s.data = data;
    s.end = data + s.XY * t.dims[2];
    s.keep_values = t.normals != NormalSource::Table || drawsPolygons(t.composite);
    // Central normals read the cell's neighbours; layers merge their cells by position
    // (render/cpu/layered_band_loop.h); a perspective frame shades real normals along the
    // direction to the cell.
    s.keep_position = t.normals == NormalSource::Central || t.composite == CompositeMode::Over ||
                      (t.perspective && t.normals != NormalSource::Table);
    s.separate_values = t.values != nullptr;
    s.cell_lut = t.cell_lut;
    const std::array<size_t, 3>& co = t.cell_origin;
    s.x0 = co[0] + size_t(b.bx) * kBlockCells, s.y0 = co[1] + size_t(b.by) * kBlockCells,
    s.z0 = co[2] + size_t(b.bz) * kBlockCells;
    s.nx = int(std::min<size_t>(kBlockCells, t.cell_end[0] - s.x0));
    s.ny = int(std::min<size_t>(kBlockCells, t.cell_end[1] - s.y0));
    s.nz = int(std::min<size_t>(kBlockCells, t.cell_end[2] - s.z0));
    return s;
}

// A perspective box's cells and their order (BlockCamera) in place of the whole block's.
template <class T>
void applyBlockCamera(const BlockCamera& bc, BlockScan<T>& s) {
    s.x0 = bc.x0, s.y0 = bc.y0, s.z0 = bc.z0;
    s.nx = bc.nx, s.ny = bc.ny, s.nz = bc.nz;
    const int n[3] = {bc.nx, bc.ny, bc.nz};
    bool* fwd[3] = {&s.fwd_x, &s.fwd_y, &s.fwd_z};
    int* split[3] = {&s.split_x, &s.split_y, &s.split_z};
    for (int a = 0; a < 3; ++a) {
        const int k = bc.split[size_t(a)];
        *fwd[a] = k < n[a];
        *split[a] = k > 0 && k < n[a] ? k : 0;
    }
}

// The local index visited k-th of n along an axis: rising when fwd, else falling; with a split,
// split .. n - 1 rising, then split - 1 .. 0 falling (SplitOrder, render/camera/perspective.h).
inline int orderedIndex(bool fwd, int split, int k, int n) {
    if (split > 0) return k < n - split ? split + k : split - 1 - (k - (n - split));
    return fwd ? k : n - 1 - k;
}

// Block b's scan constants in band ctx (makeGridScan and the view's, the band's and the work list's).
template <class T>
BlockScan<T> makeBlockScan(const BandContext& ctx, const T* data, const SeparateSamples& separate, CellWork* work,
                           const BlockVisit& b) {
    const Traversal& t = ctx.t;
    BlockScan<T> s = makeGridScan(t, data, b);
    const CellProjection& P = ctx.P;
    s.K = P.K, s.n = P.n, s.W = ctx.W, s.H = ctx.H, s.band_lo = ctx.band_lo, s.band_hi = ctx.band_hi;
    s.fwd_x = t.d[0] >= 0, s.fwd_y = t.d[1] >= 0, s.fwd_z = t.d[2] >= 0;
    s.split_x = s.split_y = s.split_z = 0;
    if (t.perspective) applyBlockCamera(ctx.block, s);
    s.occlusion = ctx.occlusion;
    s.load_values = separate.values;
    s.fin_map = ctx.fin_map;
    s.fs = t.finished_stride;
    s.step_uv = simd::f64x2(P.step[0][0], P.step[0][1]);
    s.n_pd = simd::f64x2::splat(double(s.n));
    s.n_max = simd::i32x4::splat(s.n - 1);
    s.intensity = t.intensity;
    s.work = work;
    s.block_inside = b.col0 >= 1 && b.col1 <= s.W - 2 && b.row0 >= s.band_lo + 1 && b.row1 <= s.band_hi - 2;
    return s;
}

// f(ly, lz) for the block's cell rows in traversal order: z outer, y inner, each rising when
// d's component is >= 0 (traversal.h), or split at the eye's cell (perspective); the cells of a
// row follow in x, likewise.
template <class T, class F>
[[gnu::always_inline]] inline void forRowsInOrder(const BlockScan<T>& s, F&& f) {
    if (s.split_y == 0 && s.split_z == 0) {  // every orthographic block: no index arithmetic per row
        for (int zi = 0; zi < s.nz; ++zi) {
            const int lz = s.fwd_z ? zi : s.nz - 1 - zi;
            for (int yi = 0; yi < s.ny; ++yi) f(s.fwd_y ? yi : s.ny - 1 - yi, lz);
        }
        return;
    }
    for (int zi = 0; zi < s.nz; ++zi) {
        const int lz = orderedIndex(s.fwd_z, s.split_z, zi, s.nz);
        for (int yi = 0; yi < s.ny; ++yi) f(orderedIndex(s.fwd_y, s.split_y, yi, s.ny), lz);
    }
}

// f(ly, lz) for the block's cell rows that hold a surface cell, bit ly of held[lz] (BlockCells::
// rows, SurfaceCells::Block::rows_held), in forRowsInOrder's order for a block without a split:
// z outer, y inner, each rising when d's component is >= 0. The rows without a cell are not
// visited: most of a block's 64 rows hold none, and a test of each is a branch no predictor
// learns.
template <class T, class F>
[[gnu::always_inline]] inline void forHeldRowsInOrder(const BlockScan<T>& s, const uint8_t held[kBlockCells], F&& f) {
    for (int zi = 0; zi < s.nz; ++zi) {
        const int lz = s.fwd_z ? zi : s.nz - 1 - zi;
        for (uint32_t rows = held[lz]; rows != 0;) f(takeNextCell(rows, s.fwd_y), lz);
    }
}

// The four sample rows of cell row (y, z) of the block.
template <class T>
Rows<T> rowsAt(const BlockScan<T>& s, size_t y, size_t z) {
    Rows<T> rows;
    rows.p00 = s.data + s.x0 + s.X * (y + s.Y * z);
    rows.p01 = rows.p00 + s.XY;
    rows.p10 = rows.p00 + s.X;
    rows.p11 = rows.p10 + s.XY;
    return rows;
}

// The marker of the block's first cell in cell row (y, z), u and v. From the cell's position in
// the whole volume (global_origin): a part renders its cells at the same pixels and sub-pixel
// positions, bit for bit, as the whole volume does.
template <class T>
simd::f64x2 rowMarker(const BlockScan<T>& s, const CellProjection& P, const std::array<size_t, 3>& g, size_t y, size_t z) {
    const double mu = P.marker0[0] + double(y + g[1]) * P.step[1][0] + double(z + g[2]) * P.step[2][0] +
                      double(s.x0 + g[0]) * P.step[0][0];
    const double mv = P.marker0[1] + double(y + g[1]) * P.step[1][1] + double(z + g[2]) * P.step[2][1] +
                      double(s.x0 + g[0]) * P.step[0][1];
    return simd::f64x2(mu, mv);
}

// The cell whose marker is c_uv: its footprint, sub-pixel position, band ownership and (an
// operator drawing polygons) exact sub-pixel position in w. False when the footprint misses the
// band, or when the cell is occluded (counted).
template <class Op, class T>
[[gnu::always_inline]] inline bool placeMarker(const BlockScan<T>& s, const CellProjection& P, simd::f64x2 c_uv, CellWork& w,
                                               ScanCounts& counts) {
    // The marker's pixel and sub-pixel position, for u and v at once; the same operations as in
    // scalar form.
    const simd::f64x2 f_uv = simd::floor(c_uv);
    const simd::i32x4 fi = simd::truncateToInt32(f_uv);
    const simd::f64x2 frac_uv = c_uv - f_uv;
    const simd::i32x4 si = simd::min(simd::truncateToInt32(frac_uv * s.n_pd), s.n_max);
    const int fu = fi.lane<0>(), fv = fi.lane<1>();
    bool own = true, inside = true;
    if (!s.block_inside) {
        if (fv + s.K <= s.band_lo || fv >= s.band_hi) return false;  // footprint outside the band
        const int own_row = std::clamp(fv, 0, s.H - 1);
        own = own_row >= s.band_lo && own_row < s.band_hi;
        // Whether the footprint lies within the image and the band: only then may pixels be read
        // and written without checks.
        inside = fu >= 0 && fu + s.K <= s.W && fv >= s.band_lo && fv + s.K <= s.band_hi;
    }
    counts.surface_cells += own;
    w.fu = fu, w.fv = fv, w.own = own;
    w.sx = uint8_t(si.lane<0>());
    w.sy = uint8_t(si.lane<1>());
    w.inside = inside;
    if (s.occlusion && w.inside && footprintFinished<Op>(s.fin_map, s.fs, P, w.fu, w.fv, w.sx, w.sy)) {
        counts.cells_occluded += own;
        return false;
    }
    if constexpr (Op::kDrawsPolygons) {
        w.frac_u = float(frac_uv.lane<0>());
        w.frac_v = float(frac_uv.lane<1>());
    }
    return true;
}

// placeMarker of cell i of a row whose first marker is m_uv: the marker (mu, mv) + i (step_u, step_v).
template <class Op, class T>
[[gnu::always_inline]] inline bool placeCell(const BlockScan<T>& s, const CellProjection& P, simd::f64x2 m_uv, int i, CellWork& w,
                                             ScanCounts& counts) {
    return placeMarker<Op>(s, P, m_uv + simd::f64x2::splat(double(i)) * s.step_uv, w, counts);
}

// placeMarker of cell i of a perspective box's row whose first cell's ray is row (ExactMarkers).
template <class Op, class T>
[[gnu::always_inline]] inline bool placeBoxCell(const BlockScan<T>& s, const CellProjection& P, const ExactMarkers& markers,
                                                const MarkerRow& row, int i, CellWork& w, ScanCounts& counts) {
    double mu, mv;
    rowMarkerAt(markers, row, i, mu, mv);
    return placeMarker<Op>(s, P, simd::f64x2(mu, mv), w, counts);
}

// The ray of the first cell of the box's row (y, z) (BlockScan::x0), from the cell's position in
// the whole volume (global_origin), as rowMarker places orthographic rows.
template <class T>
MarkerRow boxMarkerRow(const BlockScan<T>& s, const ExactMarkers& markers, const std::array<size_t, 3>& g, size_t y, size_t z) {
    return markerRow(markers, s.x0 + g[0], y + g[1], z + g[2]);
}

}  // namespace isoplane
