// SPDX-License-Identifier: BSD-3-Clause
// A block's surface cells from its samples (paper section 3: a cell holds surface when its
// vertices lie on both sides of the level): the above-bits of each of the block's sample rows,
// computed once per block because a cell row's four sample rows are shared with its neighbours',
// and from them each cell row's surface cells. The volume scan (render/cpu/volume_scan.h), the
// surface-cell collection (render/cpu/surface_collection.h) and the scene tuples find their cells
// with these functions. Internal to the renderer.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "render/cpu/cell_source.h"

namespace isoplane {
template <class T>
constexpr bool kSixteenBit = std::is_integral<T>::value && sizeof(T) == 2;

// The level of 16-bit samples as a lane value: an integer x lies above iso exactly when x >
// floor(iso), and uint16 samples are compared as int16 less 2^15 (unsigned order kept as signed
// order). `all` or `none` when iso lies beyond the type's range (none too for a NaN iso, which
// no sample is above).
struct SixteenBitLevel {
    int16_t lane = 0;
    bool all = false, none = false;
};
template <class T>
SixteenBitLevel sixteenBitLevel(double iso) {
    static_assert(kSixteenBit<T>, "16-bit samples");
    constexpr double lo = double(std::numeric_limits<T>::min()), hi = double(std::numeric_limits<T>::max());
    SixteenBitLevel l;
    if (std::isnan(iso) || iso >= hi) {
        l.none = true;
    } else if (iso < lo) {
        l.all = true;
    } else {
        const int floor_iso = int(std::floor(iso));  // lo ..= hi - 1
        l.lane = int16_t(std::is_signed<T>::value ? floor_iso : floor_iso - 32768);
    }
    return l;
}

// aboveBits of 16-bit samples (count <= 9): the first eight in one compare when they lie before
// end, the ninth alone. The same bits as aboveBits(p, count, iso) for the iso of `level`.
template <class T>
inline uint32_t aboveBits16(const T* p, int count, const SixteenBitLevel& level, const T* end) {
    const uint32_t keep = (1u << count) - 1;
    if (level.none) return 0;
    if (level.all) return keep;
    if (end - p < 8) {
        uint32_t bits = 0;
        for (int i = 0; i < count; ++i) {
            const int lane = std::is_signed<T>::value ? int(p[i]) : int(p[i]) - 32768;
            bits |= uint32_t(lane > level.lane) << i;
        }
        return bits;
    }
    simd::i16x8 v = simd::i16x8::load(reinterpret_cast<const int16_t*>(p));
    if constexpr (!std::is_signed<T>::value) v = v + simd::i16x8::splat(int16_t(-32768));
    uint32_t bits = simd::signMask(simd::greaterSigned(v, simd::i16x8::splat(level.lane)), simd::i16x8::splat(0));
    if (count > 8) {
        const int lane = std::is_signed<T>::value ? int(p[8]) : int(p[8]) - 32768;
        bits |= uint32_t(lane > level.lane) << 8;
    }
    return bits & keep;
}

// aboveBits16 of a row of nine samples that lie before end (end - p >= 9), with level neither
// `all` nor `none`, its lane `lane` splatted: samples 0-7 and 1-8 in one compare each and one
// pack, so that the ninth sample needs no scalar compare of its own.
template <class T>
[[gnu::always_inline]] inline uint32_t aboveBits16Nine(const T* p, simd::i16x8 lane, uint32_t keep) {
    simd::i16x8 first = simd::i16x8::load(reinterpret_cast<const int16_t*>(p));
    simd::i16x8 next = simd::i16x8::load(reinterpret_cast<const int16_t*>(p + 1));
    if constexpr (!std::is_signed<T>::value) {
        first = first + simd::i16x8::splat(int16_t(-32768));
        next = next + simd::i16x8::splat(int16_t(-32768));
    }
    // Bits 0-7: samples 0-7; bits 8-15: samples 1-8, so bit 7 + k is sample k.
    const uint32_t m = simd::signMask(simd::greaterSigned(first, lane), simd::greaterSigned(next, lane));
    return ((m & 0xffu) | ((m >> 7) & 0x1feu)) & keep;
}

// Bit i set when sample i of the row p[0..samples) is above the level (uint8 data: above
// t.threshold_u8, else above t.iso).
template <class T>
inline uint32_t rowAbove(const Traversal& t, const T* p, int samples, const T* end) {
    if constexpr (std::is_same<T, uint8_t>::value) return aboveBits(p, samples, t.threshold_u8, end);
    else if constexpr (kSixteenBit<T>) return aboveBits16(p, samples, sixteenBitLevel<T>(t.iso), end);
    else return aboveBits(p, samples, t.iso);
}

// The above-bits of the block's (ny + 1) x (nz + 1) sample rows, [z - z0][y - y0].
using BlockAbove = uint32_t[kBlockCells + 1][kBlockCells + 1];

// Whether every sample row of the block has `samples` samples before the volume's end (the
// rows rise in memory, so the last one decides).
template <class T>
bool blockRowsReach(const BlockScan<T>& s, ptrdiff_t samples) {
    const T* last = s.data + s.x0 + s.X * (s.y0 + size_t(s.ny) + s.Y * (s.z0 + size_t(s.nz)));
    return s.end - last >= samples;
}

// above[lz][ly] = bits(first sample of row (ly, lz)) for the block's sample rows, the block's
// constants in locals: the stores into above may alias s, which would be reloaded each row.
template <class T, class F>
[[gnu::always_inline]] inline void fillBlockRows(const BlockScan<T>& s, BlockAbove& above, F&& bits) {
    const T* plane = s.data + s.x0 + s.X * (s.y0 + s.Y * s.z0);
    const size_t X = s.X, XY = s.XY;
    const int ny = s.ny, nz = s.nz;
    for (int lz = 0; lz <= nz; ++lz, plane += XY) {
        const T* p = plane;
        for (int ly = 0; ly <= ny; ++ly, p += X) above[lz][ly] = bits(p);
    }
}

template <class T>
[[gnu::noinline]] void blockAbove(const Traversal& t, const BlockScan<T>& s, BlockAbove& above) {
    const uint32_t keep = (1u << (s.nx + 1)) - 1;
    if constexpr (kSixteenBit<T>) {
        // The level once per block, not per row.
        const SixteenBitLevel level = sixteenBitLevel<T>(t.iso);
        if (!level.all && !level.none && blockRowsReach(s, 9)) {
            const simd::i16x8 lane = simd::i16x8::splat(level.lane);
            return fillBlockRows(s, above, [&](const T* p) { return aboveBits16Nine(p, lane, keep); });
        }
        return fillBlockRows(s, above, [&](const T* p) { return aboveBits16(p, s.nx + 1, level, s.end); });
    }
    if constexpr (std::is_same<T, uint8_t>::value) {
        if (t.threshold_u8 >= 0 && blockRowsReach(s, 16)) {
            // aboveBits' sixteen-lane compare without its per-row tests (threshold is 0 ..= 255).
            const simd::u8x16 level = simd::u8x16::splat(uint8_t(t.threshold_u8));
            return fillBlockRows(s, above, [&](const T* p) {
                return simd::signMask(simd::greater(simd::u8x16::load(p), level)) & keep;
            });
        }
    }
    for (int lz = 0; lz <= s.nz; ++lz)
        for (int ly = 0; ly <= s.ny; ++ly)
            above[lz][ly] = rowAbove(t, s.data + s.x0 + s.X * ((s.y0 + ly) + s.Y * (s.z0 + lz)), s.nx + 1, s.end);
}

// The surface cells of cell row (ly, lz) of the block, one bit per cell (bit i: cell x0 + i).
inline uint32_t rowCells(const BlockAbove& above, int ly, int lz, int nx) {
    return cellMask(above[lz][ly], above[lz + 1][ly], above[lz][ly + 1], above[lz + 1][ly + 1], nx);
}

// The surface cells of every cell row of a block (row[lz][ly], bit i: cell x0 + i, as rowCells)
// and per layer the rows holding one (rows[lz], bit ly), so that a scan visits only those rows.
struct BlockCells {
    uint8_t row[kBlockCells][kBlockCells];
    uint8_t rows[kBlockCells];
};

// BlockCells of the block whose above-bits are `above` (nx, ny, nz cells): rowCells of eight
// rows at once, in two vectors of four, then packed to bytes.
inline void blockCells(const BlockAbove& above, int nx, int ny, int nz, BlockCells& cells) {
    static_assert(kBlockCells == 8, "a row's cells in one byte, a layer's rows in eight");
    const uint32_t row_keep = (1u << ny) - 1;
#if ISOPLANE_SIMD_SSE41
    const __m128i cell_keep = _mm_set1_epi32((1 << nx) - 1), zero = _mm_setzero_si128();
    auto load = [](const uint32_t* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); };
    // Rows first .. first + 3 of layer lz (their sample rows ly, ly + 1 of layers lz, lz + 1).
    auto four = [&](int lz, int first) {
        const __m128i a = load(&above[lz][first]), b = load(&above[lz][first + 1]);
        const __m128i c = load(&above[lz + 1][first]), d = load(&above[lz + 1][first + 1]);
        const __m128i any = _mm_or_si128(_mm_or_si128(a, b), _mm_or_si128(c, d));
        const __m128i all = _mm_and_si128(_mm_and_si128(a, b), _mm_and_si128(c, d));
        const __m128i mixed = _mm_andnot_si128(_mm_and_si128(all, _mm_srli_epi32(all, 1)), _mm_or_si128(any, _mm_srli_epi32(any, 1)));
        return _mm_and_si128(mixed, cell_keep);
    };
    for (int lz = 0; lz < nz; ++lz) {
        const __m128i words = _mm_packus_epi32(four(lz, 0), four(lz, 4));
        const __m128i bytes = _mm_packus_epi16(words, words);
        _mm_storel_epi64(reinterpret_cast<__m128i*>(cells.row[lz]), bytes);
        cells.rows[lz] = uint8_t(~uint32_t(_mm_movemask_epi8(_mm_cmpeq_epi8(bytes, zero))) & row_keep);
    }
#else
    for (int lz = 0; lz < nz; ++lz) {
        uint32_t rows = 0;
        for (int ly = 0; ly < kBlockCells; ++ly) {
            // The rows beyond ny read above-bits left unset; their bits are dropped below.
            const uint32_t mask = ly < ny ? rowCells(above, ly, lz, nx) : 0;
            cells.row[lz][ly] = uint8_t(mask);
            rows |= uint32_t(mask != 0) << ly;
        }
        cells.rows[lz] = uint8_t(rows & row_keep);
    }
#endif
}

}  // namespace isoplane
