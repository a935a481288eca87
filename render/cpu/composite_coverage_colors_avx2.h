// SPDX-License-Identifier: BSD-3-Clause
// The coverage composite's plain blocks with the AVX2 masks where real normals' colours are made
// eight cells at a time (render/cpu/fragment_colors_avx2.h): CoverageAvx2's drawing
// (render/cpu/composite_coverage_avx2.h) with the colours ready before the masks; it reads
// CoverageComposite's members (render/cpu/composite_coverage.h). Internal to the renderer.
#pragma once

#include <algorithm>

#include "render/cpu/composite_coverage.h"
#include "render/cpu/fragment_colors_avx2.h"

namespace isoplane {

#if ISOPLANE_MASKS_AVX2
template <class C>
struct CoverageColorsAvx2 {
    // CoverageAvx2::drawCells of a plain block (writes with a finished-pixel map) whose colours
    // are CentralShading's: eight cells' colours made together (interiorColors8) before their
    // fragments are drawn, whether or not they add a sub-sample (two in three do): that costs
    // less than the one-fragment form for those that do.
    [[gnu::target("avx2"), gnu::noinline]] static void drawCells(C& c, const CellWork* work, int drawn,
                                                                 const FragmentViewConstants& constants,
                                                                 const BlockWrites& writes,
                                                                 const CentralShading& shading) {
        NormalLanes8 lanes(shading.data, shading.dims);
        const InteriorCells interiorCell(shading.dims);
        drawGroups(c, work, drawn, constants, writes, [&](int k0, int m, uint32_t color[8]) __attribute__((always_inline, target("avx2"))) {
            int interior = 0;  // bit i: lanes holds cell k0 + i
            for (int i = 0; i < m; ++i) {
                const DrawnCell& d = c.drawn_[size_t(k0 + i)];
                const CellWork& w = work[d.cell];
                if (d.shape->refine || !interiorCell(w)) continue;
                lanes.set(i, w, d.shape->normal, d.rho);
                interior |= 1 << i;
            }
            return interior ? interiorColors8(lanes, shading.inv_spacing, *shading.shading, m, color) & interior : 0;
        });
    }

    // drawCells of a plain orthographic block of kept cells (Traversal::surface_cells) with real
    // normals shaded by headlights: eight kept normals' colours made together (keptColors8),
    // each keptColor's, for about three in four cells that add a sub-sample.
    [[gnu::target("avx2"), gnu::noinline]] static void drawKeptCells(C& c, const CellWork* work, int drawn,
                                                                     const FragmentViewConstants& constants,
                                                                     const BlockWrites& writes, NormalShading& shading) {
        drawGroups(c, work, drawn, constants, writes, [&](int k0, int m, uint32_t color[8]) __attribute__((always_inline, target("avx2"))) {
            static_assert(sizeof(DrawnCell) % sizeof(int) == 0 && offsetof(DrawnCell, cell) == 0, "cells as int indices");
            constexpr int kStride = int(sizeof(DrawnCell) / sizeof(int));
            // drawn_ holds kWorkCells cells, so the eight read from k0 <= kWorkCells - 8 lie in it;
            // those from k0 + m on are not used.
            const __m256i cells = _mm256_i32gather_epi32(reinterpret_cast<const int*>(&c.drawn_[size_t(k0)]),
                                                         _mm256_mullo_epi32(_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7),
                                                                            _mm256_set1_epi32(kStride)),
                                                         4);
            return keptColors8(work, cells, m, shading, color);
        });
    }

private:
    // The drawn cells eight at a time: make(k0, m, color) makes the colours of cells k0 .. k0 +
    // m - 1 that it can into color[i], returning bit i for each; then each cell's masks, and its
    // listed pixels written in that colour, or in the one-fragment colour (fragmentColor) where
    // make left it.
    template <class Make>
    [[gnu::target("avx2"), gnu::always_inline]] static void drawGroups(C& c, const CellWork* work, int drawn,
                                                                       const FragmentViewConstants& constants,
                                                                       const BlockWrites& writes, Make&& make) {
        // In locals: the pixel stores may alias the composite's members, which would be loaded
        // again for every cell.
        const uint16_t* const coverage = c.t_.coverage;
        const int W = c.W_, K = c.P_.K, band_lo = c.band_lo_, band_hi = c.band_hi_;
        for (int k0 = 0; k0 < drawn; k0 += 8) {
            const int m = std::min(8, drawn - k0);
            uint32_t color[8];
            const int made = make(k0, m, color);
            for (int i = 0; i < m; ++i) {
                const DrawnCell& d = c.drawn_[size_t(k0 + i)];
                const CellWork& w = work[d.cell];
                if (d.shape->refine) {
                    c.c_.cells_refined += w.own;
                    c.c_.cells_changing += c.compositeSubcells(w);
                    continue;
                }
                int clip[4];
                footprintClip(w, W, band_lo, band_hi, clip);
                uint32_t listed[kMaxFootprint * kMaxFootprint];
                const int n = listAddingPixelsAvx2<AddingPixelWords>(constants, *d.shape, d.rho, K, w.frac_u, w.frac_v,
                                                                     w.inside ? nullptr : clip, coverage,
                                                                     int64_t(w.fv) * W + w.fu, W, listed);
                if (n == 0) continue;
                // Outside the lanes (a cell on the volume's border, a zero normal): the
                // one-fragment form.
                writes.write<AddingPixelWords>(
                    w, listed, n,
                    made >> i & 1 ? color[i] : c.normals_.fragmentColor(w, d.entry, d.shape, d.rho, nullptr, false));
                c.c_.cells_changing += 1;
            }
        }
    }
};
#endif

}  // namespace isoplane
