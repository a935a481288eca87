// SPDX-License-Identifier: BSD-3-Clause
// Telling a translucent layer's second sheet from the overlap of one sheet's dilated polygons
// (render/cpu/composite_over.h): a sub-sample that a fragment lying well behind the layer's first
// sheet covers again counts as a second crossing only where the ray through it rises through the
// isovalue inside the fragment's own cell. A ray that enters the layer twice has left it in
// between, and its second entry lies in a cell of the second sheet; at a grazing angle the
// dilated polygons of one sheet's cells far apart along the view cover sub-samples whose rays
// meet no rising crossing in those cells, or none at all. Internal to the renderer.
#pragma once

#include <cstdint>

#include "render/cpu/magnified_shading.h"

namespace isoplane {

// The samples of a candidate ray's path through the cell (surfacePoints4's kSteps): half the
// shading's, since the test asks only whether the ray rises through the isovalue in the cell,
// not where; on the layered scenes measured the images' figures against the reference moved by
// at most 0.001 dB (docs/results/2026-12-25-layer-speed-3.md).
constexpr int kSecondSheetSteps = 4;

// Of the sub-samples bits[i] of footprint pixels (cc[i], rr[i]), i < n (bit 4 j + i at
// ((2 i + 1) / 8, (2 j + 1) / 8) of its pixel, of a fragment whose plane points are points), keeps in
// place those whose rays rise through the isovalue inside the cell of values v and isovalue iso
// (vertex 4 x + 2 y + z, both relative to the same sample; surfacePoint with kSecondSheetSteps
// finds a crossing). The rays of all the pixels go four at a time (surfacePoints4: each lane
// surfacePoint's operations alone).
inline void keepSubSamplesEnteringCell(const float v[8], float iso, const FragmentPoints& points, const int* cc,
                                       const int* rr, uint32_t* bits, int n) {
    alignas(16) float x[4], y[4], z[4];
    int owner[4], bit[4], lanes = 0;
    const auto flush = [&](uint32_t* out) {
        for (int l = lanes; l < 4; ++l) x[l] = x[lanes - 1], y[l] = y[lanes - 1], z[l] = z[lanes - 1];
        simd::f32x4 px, py, pz;
        const int found = surfacePoints4<kSecondSheetSteps>(v, iso, simd::f32x4::load(x), simd::f32x4::load(y),
                                                            simd::f32x4::load(z), points.e, &px, &py, &pz);
        for (int l = 0; l < lanes; ++l) out[owner[l]] |= uint32_t(found >> l & 1) << bit[l];
        lanes = 0;
    };
    uint32_t found_bits[256] = {};  // the most pixels of a footprint (planView's limit)
    for (int i = 0; i < n; ++i) {
        for (uint32_t left = bits[i]; left; left &= left - 1) {
            const int b = __builtin_ctz(left);
            float p[3];
            points.at(cc[i], rr[i], float(2 * (b & 3) + 1) * 0.125f, float(2 * (b >> 2) + 1) * 0.125f, p);
            owner[lanes] = i, bit[lanes] = b, x[lanes] = p[0], y[lanes] = p[1], z[lanes] = p[2];
            if (++lanes == 4) flush(found_bits);
        }
    }
    if (lanes) flush(found_bits);
    for (int i = 0; i < n; ++i) bits[i] = found_bits[i];
}

}  // namespace isoplane
