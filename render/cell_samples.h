// SPDX-License-Identifier: BSD-3-Clause
// How the traversal reads a cell's samples: the inside/outside bits of sample rows and the
// surface cells of a cell row (paper section 3: a cell holds surface when its vertices lie on both
// sides of the level), the cell's real samples relative to its first one, and its gradients. Shared
// by the per-view traversal and the surface-cell cache built for a sequence of views
// (render/surface_cells.h). Internal to the renderer.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "formats/volume/volume.h"
#include "render/central_gradient.h"
#include "common/simd.h"

namespace isoplane {
ISOPLANE_SIMD_KERNELS_BEGIN

// Bit i set when sample i of p[0..count) is inside (above the level); count <= 16.
inline uint32_t aboveBits(const uint8_t* p, int count, int threshold, const uint8_t* end) {
    const uint32_t keep = (1u << count) - 1;
    if (threshold < 0) return keep;
    if (end - p >= 16) {
        // threshold is 0 ..= 255 here: the level of uint8 samples.
        const simd::u8x16 above = simd::greater(simd::u8x16::load(p), simd::u8x16::splat(uint8_t(threshold)));
        return simd::signMask(above) & keep;
    }
    uint32_t bits = 0;
    for (int i = 0; i < count; ++i) bits |= uint32_t(p[i] > threshold) << i;
    return bits;
}

template <class T>
inline uint32_t aboveBits(const T* p, int count, double iso) {
    uint32_t bits = 0;
    for (int i = 0; i < count; ++i) bits |= uint32_t(std::isgreater(double(p[i]), iso)) << i;  // NaN: outside
    return bits;
}

// Bit i set when cell i of a row has vertices on both sides, from the above-bits of its four
// sample rows.
inline uint32_t cellMask(uint32_t a00, uint32_t a01, uint32_t a10, uint32_t a11, int cells) {
    const uint32_t any = a00 | a01 | a10 | a11, all = a00 & a01 & a10 & a11;
    return ((any | (any >> 1)) & ~(all & (all >> 1))) & ((1u << cells) - 1);
}

// The next cell of a row's cell mask in traversal order (x rising when forward), taken out of
// the mask.
inline int takeNextCell(uint32_t& mask, bool forward) {
    if (forward) {
        const int i = __builtin_ctz(mask);
        mask &= mask - 1;
        return i;
    }
    const int i = 31 - __builtin_clz(mask);
    mask &= ~(1u << i);
    return i;
}

// The gradient of the trilinear interpolant of v at p (cell index coordinates).
inline void trilinearGradient(const float v[8], const float p[3], float g[3]) {
    const float x = p[0], y = p[1], z = p[2];
    const float d4 = v[4] - v[0], d5 = v[5] - v[1], d6 = v[6] - v[2], d7 = v[7] - v[3];
    g[0] = (1 - y) * ((1 - z) * d4 + z * d5) + y * ((1 - z) * d6 + z * d7);
    const float e2 = v[2] - v[0], e3 = v[3] - v[1], e6 = v[6] - v[4], e7 = v[7] - v[5];
    g[1] = (1 - x) * ((1 - z) * e2 + z * e3) + x * ((1 - z) * e6 + z * e7);
    const float f1 = v[1] - v[0], f3 = v[3] - v[2], f5 = v[5] - v[4], f7 = v[7] - v[6];
    g[2] = (1 - x) * ((1 - y) * f1 + y * f3) + x * ((1 - y) * f5 + y * f7);
}

// The eight samples of the cell whose vertex 0 is sample `first` of a volume of type S.
// v[k] = sample k - sample 0 and *iso_rel = iso - sample 0 (CellWork::value).
template <class S>
inline void relativeValues(const S (&x)[8], double iso, float v[8], float* iso_rel) {
    if constexpr (std::is_integral<S>::value && sizeof(S) <= 2) {
        // Exact in float already.
        const float base = float(x[0]);
        for (int k = 0; k < 8; ++k) v[k] = float(x[k]) - base;
    } else {
        const double base = double(x[0]);
        for (int k = 0; k < 8; ++k) v[k] = float(double(x[k]) - base);
    }
    *iso_rel = float(iso - double(x[0]));
}

template <class S>
void loadCellValues(const void* samples, size_t first, size_t X, size_t XY, double iso, float v[8], float* iso_rel) {
    const S* p = static_cast<const S*>(samples) + first;
    const S x[8] = {p[0], p[XY], p[X], p[X + XY], p[1], p[1 + XY], p[1 + X], p[1 + X + XY]};
    relativeValues(x, iso, v, iso_rel);
}

template <class S>
void centralOf(const void* samples, const std::array<size_t, 3>& dims, size_t x, size_t y, size_t z, const float* p,
               float* g) {
    centralDifferenceAt(static_cast<const S*>(samples), dims, x, y, z, p, g);
}

// The samples centralDifferenceAt reads for the cell whose lowest corner is (x, y, z), into n, when
// the cell is away from the volume's border (then combineNeighbourhood(n, p, g) gives the bits of
// centralDifferenceAt(data, dims, x, y, z, p, g) at every p); false on the border. Loaded once, a
// magnified cell's pixels weight the same samples at their own points.
template <class S>
[[gnu::always_inline]] inline bool loadCentralNeighbourhood(const S* data, const std::array<size_t, 3>& dims, size_t x,
                                                            size_t y, size_t z, central_detail::Neighbourhood& n) {
    if (!(x >= 1 && x + 2 < dims[0] && y >= 1 && y + 2 < dims[1] && z >= 1 && z + 2 < dims[2])) return false;
    const ptrdiff_t X = ptrdiff_t(dims[0]), XY = ptrdiff_t(dims[0] * dims[1]);
    const S* base = data + x + size_t(X) * y + size_t(XY) * z;
    if constexpr (central_detail::kSmallInteger<S>) central_detail::loadNeighbourhoodRows(base, X, XY, n);
    else central_detail::loadNeighbourhoodSamples(base, X, XY, n);
    return true;
}

template <class S>
bool neighbourhoodOf(const void* samples, const std::array<size_t, 3>& dims, size_t x, size_t y, size_t z,
                     central_detail::Neighbourhood& n) {
    return loadCentralNeighbourhood(static_cast<const S*>(samples), dims, x, y, z, n);
}

// How the traversal reads the real samples when they are not the ones it traverses (a quantized
// copy): a cell's values, its central-difference gradient and the samples that gradient weighs
// (loadCentralNeighbourhood), for the volume's sample type.
struct SeparateSamples {
    void (*values)(const void*, size_t, size_t, size_t, double, float*, float*);
    void (*central)(const void*, const std::array<size_t, 3>&, size_t, size_t, size_t, const float*, float*);
    bool (*neighbourhood)(const void*, const std::array<size_t, 3>&, size_t, size_t, size_t,
                          central_detail::Neighbourhood&);
};
template <class S>
SeparateSamples separateSamplesOf() {
    return {loadCellValues<S>, centralOf<S>, neighbourhoodOf<S>};
}
inline SeparateSamples separateSamples(ScalarType type) {
    return visitScalar(type, [](auto tag) { return separateSamplesOf<typename decltype(tag)::type>(); });
}

ISOPLANE_SIMD_KERNELS_END
}  // namespace isoplane
