// SPDX-License-Identifier: BSD-3-Clause
// The volume scan, a cell source (render/cpu/cell_source.h): a block's surface cells found in the
// samples (render/cpu/block_above.h), each quantized to its table tuple (paper section 3, or per
// cell, section 5.1) and its intensity slot located. The surface-cell collection
// (render/cpu/surface_collection.h) and the scene tuples (render/scene) scan with the same
// functions, so the tuples they keep are those the bands would compute. Internal to the renderer.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

#include "render/cpu/block_above.h"
#include "render/cpu/cell_source.h"
#include "render/cutaway_rows.h"

namespace isoplane {

// The cell's real samples less its first one (CellWork::value), when its shading or its coverage
// shape needs them (s.keep_values).
template <class T>
inline void keepValues(const Traversal& t, const BlockScan<T>& s, const Rows<T>& rows, int i, CellWork& w) {
    if (s.keep_values && s.separate_values) {
        s.load_values(t.values, size_t(rows.p00 - s.data) + size_t(i), s.X, s.XY, t.iso, w.value, &w.iso);
    } else if (s.keep_values) {
#if ISOPLANE_SIMD_SSE41
        if constexpr (std::is_same<T, uint8_t>::value) {
            // relativeValues' operations in lanes, as for 16-bit samples below.
            const __m128i v = cellLanes8(rows, i);
            const __m128 base = _mm_set1_ps(float(rows.p00[i]));
            _mm_storeu_ps(w.value, _mm_sub_ps(_mm_cvtepi32_ps(_mm_cvtepu8_epi32(v)), base));
            _mm_storeu_ps(w.value + 4, _mm_sub_ps(_mm_cvtepi32_ps(_mm_cvtepu8_epi32(_mm_srli_si128(v, 4))), base));
            w.iso = float(t.iso - double(rows.p00[i]));
            return;
        }
        if constexpr (kSixteenBit<T>) {
            // relativeValues' operations in lanes: the samples are exact in float, then one subtraction each.
            __m128i x03, x47;
            cellLanes16(rows, i, x03, x47);
            const __m128 base = _mm_set1_ps(float(rows.p00[i]));
            _mm_storeu_ps(w.value, _mm_sub_ps(_mm_cvtepi32_ps(x03), base));
            _mm_storeu_ps(w.value + 4, _mm_sub_ps(_mm_cvtepi32_ps(x47), base));
            w.iso = float(t.iso - double(rows.p00[i]));
            return;
        }
#endif
        const T v[8] = {rows.p00[i],     rows.p01[i],     rows.p10[i],     rows.p11[i],
                        rows.p00[i + 1], rows.p01[i + 1], rows.p10[i + 1], rows.p11[i + 1]};
        relativeValues(v, t.iso, w.value, &w.iso);
    }
}

// quantizeCellInt of a surface cell (some sample above iso, some not), its result bit for bit
// (tests/render/cpu/volume_scan_test.cpp), with the cell's range found and its eight values mapped
// in vectors: two values a double vector, in the scalar form's operations and order (sub, mul,
// add; the clamps are max and min, which choose as the scalar comparisons do for numbers;
// truncation; the integer clamps and the guard). About 310 instructions a cell in scalar form on
// the stent CT, the scan's largest part there. The scalar form's NaN case has no lanes: integer
// samples are never NaN, and a surface cell's scale is finite (its largest sample lies above iso,
// so hi - iso > 0; the lower side only counts when iso - lo > 0), so t is finite.
// quantizeLanes' constants for one isovalue, made once per scan and read by the cell loop as
// memory operands: the loop's byte stores may alias anything, so constants derived from the
// traversal inside the loop would be rebuilt for every cell.
struct LaneQuant {
    double iso, level, up_numerator;
    bool lower_side;  // level > 0: the lower side can limit s (windowScale)
#if ISOPLANE_SIMD_SSE41
    __m128d iso2, level2, r2, minus1, half16;
    __m128i floor_iso, sixteen, zero, top, below, above_min;
#endif
    LaneQuant(double iso_, double level_, int r, int below_max)
        : iso(iso_), level(level_), up_numerator(double(r - 1) - level_), lower_side(level_ > 0) {
#if ISOPLANE_SIMD_SSE41
        iso2 = _mm_set1_pd(iso), level2 = _mm_set1_pd(level);
        r2 = _mm_set1_pd(double(r)), minus1 = _mm_set1_pd(-1.0), half16 = _mm_set1_pd(16.5);
        // x > iso for an integer x: x > floor(iso), iso clamped into a range beyond every 16-bit value.
        floor_iso = _mm_set1_epi32(int(std::floor(std::min(std::max(iso, -70000.0), 70000.0))));
        sixteen = _mm_set1_epi32(16), zero = _mm_setzero_si128(), top = _mm_set1_epi32(r - 1);
        below = _mm_set1_epi32(below_max), above_min = _mm_set1_epi32(below_max + 1);
#endif
    }
    // windowScale(iso, level, r, lo, hi), the same operations (its numerator made once).
    double scale(double lo, double hi) const {
        const double up = up_numerator / (hi - iso);
        if (!(iso > lo && lower_side)) return up;
        const double down = level / (iso - lo);
        return down < up ? down : up;
    }
};

#if ISOPLANE_SIMD_SSE41
// quantizeCellIntLanes of the cell whose eight values are the int32 lanes x03 (values 0-3) and x47.
[[gnu::always_inline]] inline void quantizeLanes(__m128i x03, __m128i x47, const LaneQuant& c, uint8_t q[8]) {
    __m128i lo = _mm_min_epi32(x03, x47), hi = _mm_max_epi32(x03, x47);
    lo = _mm_min_epi32(lo, _mm_shuffle_epi32(lo, 0x4E)), hi = _mm_max_epi32(hi, _mm_shuffle_epi32(hi, 0x4E));
    lo = _mm_min_epi32(lo, _mm_shuffle_epi32(lo, 0xB1)), hi = _mm_max_epi32(hi, _mm_shuffle_epi32(hi, 0xB1));
    const __m128d s2 = _mm_set1_pd(c.scale(double(_mm_cvtsi128_si32(lo)), double(_mm_cvtsi128_si32(hi))));
    auto truncated = [&](__m128d xi) {  // int(16.5 - t) in lanes 0 and 1
        __m128d t = _mm_add_pd(c.level2, _mm_mul_pd(_mm_sub_pd(xi, c.iso2), s2));
        t = _mm_min_pd(_mm_max_pd(t, c.minus1), c.r2);
        return _mm_cvttpd_epi32(_mm_sub_pd(c.half16, t));
    };
    auto guarded = [&](__m128i xs) {  // four values' q as int32
        const __m128i lanes01 = truncated(_mm_cvtepi32_pd(xs)), lanes23 = truncated(_mm_cvtepi32_pd(_mm_shuffle_epi32(xs, 0x4E)));
        __m128i qi = _mm_sub_epi32(c.sixteen, _mm_unpacklo_epi64(lanes01, lanes23));
        qi = _mm_min_epi32(_mm_max_epi32(qi, c.zero), c.top);
        return _mm_blendv_epi8(_mm_min_epi32(qi, c.below), _mm_max_epi32(qi, c.above_min), _mm_cmpgt_epi32(xs, c.floor_iso));
    };
    const __m128i words = _mm_packs_epi32(guarded(x03), guarded(x47));
    _mm_storel_epi64(reinterpret_cast<__m128i*>(q), _mm_packus_epi16(words, words));
}

// The eight 16-bit samples of cell i of rows in the cell's vertex order ({p00[i], p01[i], p10[i],
// p11[i], p00[i + 1], ...}) as int32 lanes: a row's two samples of the cell lie side by side, so
// four 4-byte loads and one shuffle replace eight loads and their lane inserts.
template <class T>
[[gnu::always_inline]] inline void cellLanes16(const Rows<T>& rows, int i, __m128i& x03, __m128i& x47) {
    static_assert(kSixteenBit<T>, "16-bit samples");
    auto pair = [](const T* p) {
        int32_t w;
        std::memcpy(&w, p, 4);
        return w;
    };
    const __m128i words = _mm_setr_epi32(pair(rows.p00 + i), pair(rows.p01 + i), pair(rows.p10 + i), pair(rows.p11 + i));
    const __m128i v = _mm_shuffle_epi8(words, _mm_setr_epi8(0, 1, 4, 5, 8, 9, 12, 13, 2, 3, 6, 7, 10, 11, 14, 15));
    if constexpr (std::is_signed<T>::value) {
        x03 = _mm_cvtepi16_epi32(v), x47 = _mm_cvtepi16_epi32(_mm_srli_si128(v, 8));
    } else {
        x03 = _mm_cvtepu16_epi32(v), x47 = _mm_cvtepu16_epi32(_mm_srli_si128(v, 8));
    }
}

// The eight uint8 samples of cell i of rows in the cell's vertex order, in bytes 0-7 (the rest 0):
// four 2-byte loads and one shuffle, as cellLanes16.
[[gnu::always_inline]] inline __m128i cellLanes8(const Rows<uint8_t>& rows, int i) {
    auto pair = [](const uint8_t* p) {
        uint16_t w;
        std::memcpy(&w, p, 2);
        return short(w);
    };
    const __m128i words = _mm_setr_epi16(pair(rows.p00 + i), pair(rows.p01 + i), pair(rows.p10 + i), pair(rows.p11 + i), 0, 0, 0, 0);
    return _mm_shuffle_epi8(words, _mm_setr_epi8(0, 2, 4, 6, 1, 3, 5, 7, -1, -1, -1, -1, -1, -1, -1, -1));
}

// quantizeCellU8 of the cell whose samples are bytes 0-7 of v (cellLanes8): the range by two
// horizontal minima of the samples as 16-bit lanes (the largest is 255 less the least of 255 - x).
[[gnu::always_inline]] inline void quantizeCellU8Lanes(const CellQuantLut& lut, __m128i v, uint8_t q[8]) {
    const __m128i wide = _mm_cvtepu8_epi16(v);
    const int lo = _mm_extract_epi16(_mm_minpos_epu16(wide), 0);
    const int hi = 255 - _mm_extract_epi16(_mm_minpos_epu16(_mm_sub_epi16(_mm_set1_epi16(255), wide)), 0);
    alignas(8) uint8_t x[8];
    _mm_storel_epi64(reinterpret_cast<__m128i*>(x), v);
    // Ties take up, as quantizeCellU8 (and windowScale) does.
    const uint8_t* row = lut.down[lo] < lut.up[hi] ? &lut.q_down[size_t(lo) << 8] : &lut.q_up[size_t(hi) << 8];
    for (int k = 0; k < 8; ++k) q[k] = row[x[k]];
}

// keepValues of an 8-bit cell whose samples are bytes 0-7 of v (cellLanes8), the load its tuple
// takes too: each sample less the first as integers, then converted, the same floats (both
// operands and the difference are integers below 2^8 in magnitude, so every step is exact, and an
// equal pair gives +0 either way); the isovalue less the first from iso_less, float(iso - x) for
// each x in double.
[[gnu::always_inline]] inline void relativeValuesU8(__m128i v, const float* iso_less, CellWork& w) {
    const __m128i x03 = _mm_cvtepu8_epi32(v), x47 = _mm_cvtepu8_epi32(_mm_srli_si128(v, 4));
    const __m128i first = _mm_shuffle_epi32(x03, 0);
    _mm_storeu_ps(w.value, _mm_cvtepi32_ps(_mm_sub_epi32(x03, first)));
    _mm_storeu_ps(w.value + 4, _mm_cvtepi32_ps(_mm_sub_epi32(x47, first)));
    w.iso = iso_less[_mm_cvtsi128_si32(x03)];
}
#endif

template <class I>
[[gnu::always_inline]] inline void quantizeCellIntLanes(const I x[8], double iso, double level, int r, int below_max,
                                                        uint8_t q[8]) {
#if ISOPLANE_SIMD_SSE41
    quantizeLanes(_mm_setr_epi32(x[0], x[1], x[2], x[3]), _mm_setr_epi32(x[4], x[5], x[6], x[7]),
                  LaneQuant(iso, level, r, below_max), q);
#else
    quantizeCellInt(x, iso, level, r, below_max, q);
#endif
}

// The table tuple q of cell i of the row: per cell (section 5.1) with kCellQuant, else each
// sample through the quantization table (section 3). lanes: t's LaneQuant.
template <bool kCellQuant, class T>
[[gnu::always_inline]] inline void quantizeTuple(const Traversal& t, const BlockScan<T>& s, const Rows<T>& rows, int i,
                                                 const LaneQuant& lanes, uint8_t* q) {
    if constexpr (kCellQuant && std::is_same<T, uint8_t>::value) {
#if ISOPLANE_SIMD_SSE41
        quantizeCellU8Lanes(*s.cell_lut, cellLanes8(rows, i), q);
        return;
#endif
        const uint8_t v[8] = {rows.p00[i],     rows.p01[i],     rows.p10[i],     rows.p11[i],
                              rows.p00[i + 1], rows.p01[i + 1], rows.p10[i + 1], rows.p11[i + 1]};
        quantizeCellU8(*s.cell_lut, v, q);
#if ISOPLANE_SIMD_SSE41
    } else if constexpr (kCellQuant && kSixteenBit<T>) {
        __m128i x03, x47;
        cellLanes16(rows, i, x03, x47);
        quantizeLanes(x03, x47, lanes, q);
#endif
    } else if constexpr (kCellQuant && std::is_integral<T>::value && sizeof(T) <= 2) {
        const T v[8] = {rows.p00[i],     rows.p01[i],     rows.p10[i],     rows.p11[i],
                        rows.p00[i + 1], rows.p01[i + 1], rows.p10[i + 1], rows.p11[i + 1]};
        quantizeCellIntLanes(v, t.iso, t.level, t.r, t.below_max, q);
    } else if constexpr (kCellQuant) {
        const double v[8] = {double(rows.p00[i]),     double(rows.p01[i]),     double(rows.p10[i]),
                             double(rows.p11[i]),     double(rows.p00[i + 1]), double(rows.p01[i + 1]),
                             double(rows.p10[i + 1]), double(rows.p11[i + 1])};
        quantizeCell(v, t.iso, t.level, t.r, t.below_max, q);
    } else {
        q[0] = t.lut[rows.p00[i]], q[1] = t.lut[rows.p01[i]];
        q[2] = t.lut[rows.p10[i]], q[3] = t.lut[rows.p11[i]];
        q[4] = t.lut[rows.p00[i + 1]], q[5] = t.lut[rows.p01[i + 1]];
        q[6] = t.lut[rows.p10[i + 1]], q[7] = t.lut[rows.p11[i + 1]];
    }
}

// quantizeTuple with t's LaneQuant made for this cell alone.
template <bool kCellQuant, class T>
[[gnu::always_inline]] inline void quantizeTuple(const Traversal& t, const BlockScan<T>& s, const Rows<T>& rows, int i, uint8_t* q) {
    quantizeTuple<kCellQuant>(t, s, rows, i, LaneQuant(t.iso, t.level, t.r, t.below_max), q);
}

// f(q) for the tuple q of every surface cell of t's grid (dims, cell_origin, cell_end) and
// quantization, without a view: the blocks in ascending (bz, by, bx), the cells of a block in
// rising z, y and x. The cells and tuples are those the bands draw.
template <class T, bool kCellQuant, class F>
void forEachSurfaceTuple(const Traversal& t, F&& f) {
    std::array<size_t, 3> blocks;
    for (int a = 0; a < 3; ++a) blocks[a] = (t.cell_end[a] - t.cell_origin[a] + kBlockCells - 1) / kBlockCells;
    const LaneQuant lanes(t.iso, t.level, t.r, t.below_max);
    BlockVisit b{};
    for (b.bz = 0; b.bz < blocks[2]; ++b.bz)
        for (b.by = 0; b.by < blocks[1]; ++b.by)
            for (b.bx = 0; b.bx < blocks[0]; ++b.bx) {
                const BlockScan<T> s = makeGridScan(t, static_cast<const T*>(t.data), b);
                BlockAbove above;
                blockAbove(t, s, above);
                for (int lz = 0; lz < s.nz; ++lz)
                    for (int ly = 0; ly < s.ny; ++ly) {
                        uint32_t mask = rowCells(above, ly, lz, s.nx);
                        const Rows<T> rows = rowsAt(s, s.y0 + size_t(ly), s.z0 + size_t(lz));
                        while (mask) {
                            uint8_t q[8];
                            quantizeTuple<kCellQuant>(t, s, rows, takeNextCell(mask, true), lanes, q);
                            f(static_cast<const uint8_t*>(q));
                        }
                    }
            }
}

template <class T, bool kCellQuant, class Op>
class VolumeScanSource {
public:
    explicit VolumeScanSource(const BandContext& ctx)
        : t_(ctx.t), P_(ctx.P), block_(ctx.block), data_(static_cast<const T*>(ctx.t.data)), band_lo_(ctx.band_lo),
          band_hi_(ctx.band_hi) {
        if constexpr (std::is_same<T, uint8_t>::value)
            for (int x = 0; x < 256; ++x) iso_less_[size_t(x)] = float(t_.iso - double(x));
    }

    // Starts loading the sample rows of the block visited after `visit`, when it meets the band's
    // rows. A block's (ny + 1) (nz + 1) rows lie a volume row apart, each a cache miss the
    // hardware prefetchers do not foresee, which blockAbove would otherwise wait for one after
    // another (80 % of its time on the stent CT). Hints only: the images do not depend on them.
    // Only for a new isovalue of a kept view (Traversal::new_tuples): a frame of the kept scan
    // finds its samples' rows in cache more often, and the loop's instructions bought nothing there.
    void advance(size_t visit) {
        // A visible effect: GCC counts a prefetch as none, finds this function pure and drops
        // its calls (the loop below vanished from the band loop without it).
        asm volatile("");
        if (!new_tuples_ || visit + 1 >= t_.blocks.size()) return;
        const BlockVisit& b = t_.blocks[visit + 1];
        if (b.row0 > band_hi_ - 1 || b.row1 < band_lo_) return;
        if (t_.perspective) return prefetchBox(visit + 1, b);
        const BlockScan<T> s = makeGridScan(t_, data_, b);
        // A row's first sample only: a row of 8- or 16-bit samples crosses into a second cache
        // line in one block of eight or four.
        const T* plane = data_ + s.x0 + s.X * (s.y0 + s.Y * s.z0);
        for (int lz = 0; lz <= s.nz; ++lz, plane += s.XY) {
            const T* row = plane;
            for (int ly = 0; ly <= s.ny; ++ly, row += s.X) __builtin_prefetch(row);
        }
    }
    bool blockFacesAway() const { return false; }

    // The block's surface cells in traversal order, minus those the finished-pixel map proves
    // occluded: quantized, their intensity slots located (and prefetched). Returns their number.
    // Flattened: every call of the plain rows' cell loop inlined into one function (the scan is
    // the frame's largest cost, and the compiler's own inlining of it shifts with unrelated code);
    // blockAbove and the cut and perspective rows stay out of line.
    [[gnu::flatten]] int gather(const BlockScan<T>& s, ScanCounts& counts) {
        planCutRows(s);
        BlockAbove above;
        blockAbove(t_, s, above);
        // Counted in a local: the tuples' byte stores may alias the caller's counters.
        ScanCounts block;
        const int count = new_tuples_ ? gatherBlock<true>(s, above, block) : gatherBlock<false>(s, above, block);
        counts.surface_cells += block.surface_cells;
        counts.cells_occluded += block.cells_occluded;
        return count;
    }

private:
    // gather's cells, their slots located in two passes (kTwoPass, locateSlots) or each in the
    // cell loop: two passes overlap the directory words' cache misses when most entries are stale
    // (a new isovalue), and cost about eight instructions a cell more when they are current.
    template <bool kTwoPass>
    int gatherBlock(const BlockScan<T>& s, const BlockAbove& above, ScanCounts& block) {
        int count = 0;
        if (s.split_y == 0 && s.split_z == 0) {
            BlockCells cells;
            blockCells(above, s.nx, s.ny, s.nz, cells);
            forHeldRowsInOrder(s, cells.rows, [&](int ly, int lz) __attribute__((always_inline)) {
                count = gatherRow<kTwoPass>(s, s.y0 + ly, s.z0 + lz, cells.row[lz][ly], count, block);
            });
        } else {
            forRowsInOrder(s, [&](int ly, int lz) {
                const uint32_t mask = rowCells(above, ly, lz, s.nx);
                if (mask != 0) count = gatherRow<kTwoPass>(s, s.y0 + ly, s.z0 + lz, mask, count, block);
            });
        }
        if (t_.perspective)
            for (int k = 0; k < count; ++k) s.work[k].slot = nullptr;
        else if (kTwoPass || cut_rows_.crossed()) locateSlots(s, count);
        return count;
    }

    // advance's prefetch for a perspective visit: only the sample rows of its box, a part of the
    // block (a block is visited as up to dozens of boxes, most of them found occluded).
    [[gnu::noinline]] void prefetchBox(size_t visit, const BlockVisit& b) const {
        const PerspectiveVisit& pv = t_.perspective->visits[visit];
        const BlockScan<T> s = makeGridScan(t_, data_, b);
        const int ny = std::min(s.ny, int(pv.oy) + int(pv.size)), nz = std::min(s.nz, int(pv.oz) + int(pv.size));
        const T* plane = data_ + s.x0 + pv.ox + s.X * (s.y0 + pv.oy + s.Y * (s.z0 + pv.oz));
        for (int lz = pv.oz; lz <= nz; ++lz, plane += s.XY) {
            const T* row = plane;
            for (int ly = pv.oy; ly <= ny; ++ly, row += s.X) __builtin_prefetch(row);
        }
    }

    // The surface cells of cell row (y, z) of the block, those of mask, appended to the work list
    // from position count in traversal order. Returns the new count.
    template <bool kTwoPass>
    int gatherRow(const BlockScan<T>& s, size_t y, size_t z, uint32_t mask, int count, ScanCounts& counts) {
        const Rows<T> rows = rowsAt(s, y, z);
        const simd::f64x2 m_uv = rowMarker(s, P_, t_.global_origin, y, z);
        // split_x > 0: a perspective box holding the eye's x.
        if (s.split_x > 0) return gatherBoxRow(s, rows, y, z, mask, count, counts);
        if (!cut_rows_.crossed() && !t_.perspective) return gatherPlainRow<kTwoPass>(s, rows, m_uv, y, z, mask, count, counts);
        return gatherCutRow(s, rows, m_uv, y, z, mask, count, counts);
    }

    // gatherRow of the common case: no cut, no perspective box.
    template <bool kTwoPass>
    int gatherPlainRow(const BlockScan<T>& s, const Rows<T>& rows, simd::f64x2 m_uv, size_t y,
                                        size_t z, uint32_t mask, int count, ScanCounts& counts) {
        return gatherCells<true, kTwoPass>(s, rows, m_uv, nullptr, y, z, mask, s.fwd_x, count, counts);
    }

    // gatherRow of a perspective box, each cell's marker its exact one (ExactMarkers); in a box
    // holding the eye's x, from the eye's cell rising, then the cells below it falling. This and
    // gatherCutRow are out of line so that the plain scan keeps one inlined copy of the cell loop,
    // without their tests.
    [[gnu::noinline]] int gatherBoxRow(const BlockScan<T>& s, const Rows<T>& rows, size_t y, size_t z, uint32_t mask,
                                       int count, ScanCounts& counts) {
        if (!cutRow(s, y, z, mask)) return count;
        const MarkerRow box_row = boxMarkerRow(s, block_.markers, t_.global_origin, y, z);
        const simd::f64x2 unused{0, 0};
        if (s.split_x == 0) return gatherCells<false, true>(s, rows, unused, &box_row, y, z, mask, s.fwd_x, count, counts);
        const uint32_t below = mask & ((1u << s.split_x) - 1);
        count = gatherCells<false, true>(s, rows, unused, &box_row, y, z, mask & ~below, true, count, counts);
        return gatherCells<false, true>(s, rows, unused, &box_row, y, z, below, false, count, counts);
    }

    // gatherRow of a block a cut-away crosses, or of a perspective box.
    [[gnu::noinline]] int gatherCutRow(const BlockScan<T>& s, const Rows<T>& rows, simd::f64x2 m_uv, size_t y,
                                       size_t z, uint32_t mask, int count, ScanCounts& counts) {
        if (t_.perspective) return gatherBoxRow(s, rows, y, z, mask, count, counts);
        if (!cutRow(s, y, z, mask)) return count;
        return gatherCells<false, true>(s, rows, m_uv, nullptr, y, z, mask, s.fwd_x, count, counts);
    }

    // The row's cells beyond the kept region dropped from mask by the block's cut rows
    // (render/cutaway_rows.h), before any cell is placed, and its verdicts kept in row_ for its
    // cells. False when the whole row lies beyond the region.
    bool cutRow(const BlockScan<T>& s, size_t y, size_t z, uint32_t& mask) {
        if (!cut_rows_.row(int(y - s.y0), int(z - s.z0), row_)) return false;
        mask &= row_.kept;
        return true;
    }

    // The cells of mask in row (y, z), rising in x when forward, appended from position count,
    // their markers from m_uv (the row's first, orthographic) or from box_row (a perspective box).
    // kPlain: no cut-away crosses the block and the camera is orthographic. kTwoPass: the slots
    // are left to locateSlots (always so outside the plain rows), else located here.
    template <bool kPlain, bool kTwoPass>
    [[gnu::always_inline]] int gatherCells(const BlockScan<T>& s, const Rows<T>& rows, simd::f64x2 m_uv,
                                           const MarkerRow* box_row, size_t y, size_t z, uint32_t mask, bool forward,
                                           int count, ScanCounts& counts) {
        while (mask) {
            const int i = takeNextCell(mask, forward);
            CellWork& w = s.work[count];
            BoxSide side = BoxSide::Inside;
            if constexpr (!kPlain) {
                side = cut_rows_.cell(row_, i, int(y - s.y0), int(z - s.z0));
                if (side == BoxSide::Outside) continue;
            }
            if (box_row ? !placeBoxCell<Op>(s, P_, block_.markers, *box_row, i, w, counts)
                        : !placeCell<Op>(s, P_, m_uv, i, w, counts))
                continue;
            ++count;
            w.cut = side == BoxSide::Cut;
            if (s.keep_position || w.cut) w.x = uint32_t(s.x0 + size_t(i)), w.y = uint32_t(y), w.z = uint32_t(z);
            keepAndQuantize(s, rows, i, w);
            if constexpr (!kTwoPass) w.slot = s.intensity->locate(w.q);
            else if (kPlain || !t_.perspective) words_[size_t(count - 1)] = s.intensity->directoryOf(w.q);  // locateSlots
        }
        return count;
    }

    // keepValues and quantizeTuple of cell i of rows, an 8-bit cell quantized per cell from one
    // load of its samples (the values' float stores may alias the samples, so the two would each
    // load them).
    [[gnu::always_inline]] void keepAndQuantize(const BlockScan<T>& s, const Rows<T>& rows, int i, CellWork& w) {
#if ISOPLANE_SIMD_SSE41
        if constexpr (kCellQuant && std::is_same<T, uint8_t>::value) {
            if (s.keep_values && !s.separate_values) {
                const __m128i v = cellLanes8(rows, i);
                relativeValuesU8(v, iso_less_.data(), w);
                quantizeCellU8Lanes(*s.cell_lut, v, w.q);
                return;
            }
        }
#endif
        keepValues(t_, s, rows, i, w);
        quantizeTuple<kCellQuant>(t_, s, rows, i, lanes_, w.q);
    }

    // The intensity slots of the block's count cells of work, located in two passes (the cell
    // loop asked for each directory word, this one reads them) so that the words' cache misses
    // overlap instead of each cell waiting for its own (a noisy 16-bit CT meets another page
    // directory in most cells). A perspective frame's entries are each box's own, with no slot.
    void locateSlots(const BlockScan<T>& s, int count) {
        IntensityTable& intensity = *s.intensity;
        IntensityTable::DirectoryWord* const* const words = words_.data();
        for (int k = 0; k < count; ++k) s.work[k].slot = intensity.slotAt(words[k], s.work[k].q);
    }

    // The block's cells against the kept region (t_.cut; none without a cut-away).
    void planCutRows(const BlockScan<T>& s) {
        if (!t_.cut) return cut_rows_.plan(nullptr, nullptr, nullptr);
        const size_t first[3] = {s.x0 + t_.global_origin[0], s.y0 + t_.global_origin[1], s.z0 + t_.global_origin[2]};
        const int count[3] = {s.nx, s.ny, s.nz};
        cut_rows_.plan(t_.cut, first, count);
    }

    const Traversal& t_;
    const CellProjection& P_;
    const BlockCamera& block_;  // a perspective frame's current box
    const T* const data_;
    const int band_lo_, band_hi_;
    const bool new_tuples_ = t_.new_tuples;
    const LaneQuant lanes_{t_.iso, t_.level, t_.r, t_.below_max};
    std::array<float, 256> iso_less_{};  // 8-bit samples: float(iso - x) for each sample x (relativeValuesU8)
    std::vector<IntensityTable::DirectoryWord*> words_ = std::vector<IntensityTable::DirectoryWord*>(kWorkCells);
    CutRows cut_rows_;  // the verdicts of the block being gathered
    CutRow row_;        // and of its row being gathered
};

}  // namespace isoplane
