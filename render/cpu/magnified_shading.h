// SPDX-License-Identifier: BSD-3-Clause
// Per-pixel shading of magnified cells. One colour per fragment is exact enough while a cell
// projects to about a pixel: its few pixels would differ by less than the image shows. A cell
// magnified to several pixels (a small volume seen close, or a coarse axis of an anisotropic one)
// drawn in one colour is a flat facet, and the smooth central-difference normal the reference
// and VTK's per-vertex normals interpolate across it shows as a mosaic of cells instead. So
// where a cell edge projects longer than kMagnifiedCellPixels, each pixel a fragment adds
// sub-samples to is shaded on its own, as the rays through the fragment's sub-samples there would
// meet the surface: the ray through their centroid is followed through the cell to where the trilinear
// interpolant of the cell's samples first rises through the isovalue, and the real samples'
// gradient is shaded there. The fragment's plane only stands in for that crossing where the ray
// finds none in the cell: a plane fitted to a cell holding two sheets of a thin structure lies
// between them, where the gradient is weak and turns at random, and shading it there shows as
// specks. Internal to the renderer.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

#include "common/simd.h"
#include "render/central_gradient.h"
#include "render/coverage.h"

namespace isoplane {

// The longest projected cell edge (pixels) up to which a fragment takes one colour. Two keeps
// every view at up to twice the magnification of one pixel per sample (the scales the project's
// images use on isotropic volumes) as it was; beyond, a cell's fragment spans enough pixels for
// its facet to show.
constexpr double kMagnifiedCellPixels = 2.0;

// Whether the view's cells are magnified beyond kMagnifiedCellPixels along some axis.
inline bool magnifiedCells(const CoverageView& view) {
    double longest = 0;
    for (const auto& s : view.step) longest = std::max(longest, s[0] * s[0] + s[1] * s[1]);
    return longest > kMagnifiedCellPixels * kMagnifiedCellPixels;
}

namespace magnified_detail {

// Per byte of a mask (two rows of four sub-samples, bit 4 j + i) in one word, count | su << 8 |
// sv << 16: its count, the sum of 2 i + 1 and the sum of 2 j + 1 over its set bits (j = 0, 1
// within the byte), in the mask's high byte (rows 2 and 3, 4 / 8 further down) the sum of
// 2 j + 1 + 4. A mask's two words add without a carry between the fields (each sum stays under
// 256), so its sums are one addition and three extractions.
constexpr std::array<uint32_t, 256> byteSums(bool high) {
    std::array<uint32_t, 256> t{};
    for (int b = 0; b < 256; ++b) {
        uint32_t count = 0, su = 0, sv = 0;
        for (int bit = 0; bit < 8; ++bit)
            if (b >> bit & 1) count += 1, su += 2 * (bit & 3) + 1, sv += 2 * (bit >> 2) + 1 + (high ? 4 : 0);
        t[size_t(b)] = count | su << 8 | sv << 16;
    }
    return t;
}
inline constexpr std::array<uint32_t, 256> kLowByteSums = byteSums(false);
inline constexpr std::array<uint32_t, 256> kHighByteSums = byteSums(true);

// 1 / (8 count) for a mask of count sub-samples, as the division would give it (a constant
// expression rounds as the run-time division does): a table look-up instead of a division a pixel.
constexpr std::array<float, 17> centroidScales() {
    std::array<float, 17> t{};
    for (int count = 1; count <= 16; ++count) t[size_t(count)] = 1.0f / (8.0f * float(count));
    return t;
}
inline constexpr std::array<float, 17> kCentroidScale = centroidScales();

}  // namespace magnified_detail

// The centroid of a 4 x 4 sub-sample mask's set bits (bit 4 j + i at ((2i + 1) / 8, (2j + 1) / 8)
// of its pixel), in pixel units from the pixel's corner. mask must not be 0. The sums are
// integers, read per byte: rows 2 and 3 lie 4 / 8 further down than rows 0 and 1.
inline void maskCentroid(uint32_t mask, float* cu, float* cv) {
    using magnified_detail::kHighByteSums, magnified_detail::kLowByteSums;
    const uint32_t sums = kLowByteSums[mask & 0xffu] + kHighByteSums[(mask >> 8) & 0xffu];
    const float scale = magnified_detail::kCentroidScale[sums & 0xffu];
    *cu = float(int(sums >> 8 & 0xffu)) * scale, *cv = float(int(sums >> 16)) * scale;
}

// The points of the plane n.x = rho (cell index coordinates from the cell's vertex 0, n facing
// the eye: n.e != 0) under the pixels of a fragment's footprint: the ray through screen offset s
// from vertex 0 meets the plane at x(s) = s_u A + s_v B + (rho / n.e) e, A = a - (n.a / n.e) e,
// B = b - (n.b / n.e) e (render/coverage.h's ray test). ou, ov: vertex 0's offset plus the
// marker's fraction, so that footprint pixel (col, row) starts at screen offset (col - ou, row - ov).
struct FragmentPoints {
    float origin[3], col[3], row[3];
    float e[3];  // the rays' direction (index units per unit depth, away from the eye)

    FragmentPoints() = default;

    FragmentPoints(const CoverageView& view, const float n[3], float rho, float fu, float fv) {
        double ne = 0, na = 0, nb = 0;
        for (int k = 0; k < 3; ++k) ne += n[k] * view.e[k], na += n[k] * view.a[k], nb += n[k] * view.b[k];
        const double ou = view.vertex0[0] + fu, ov = view.vertex0[1] + fv;
        for (int k = 0; k < 3; ++k) {
            const double A = view.a[k] - na / ne * view.e[k], B = view.b[k] - nb / ne * view.e[k];
            col[k] = float(A), row[k] = float(B);
            origin[k] = float(rho / ne * view.e[k] - ou * A - ov * B);
            e[k] = float(view.e[k]);
        }
    }

    // The point under (cc + cu, rr + cv) of the footprint (it may lie outside the cell).
    void at(int cc, int rr, float cu, float cv, float p[3]) const {
        const float u = float(cc) + cu, v = float(rr) + cv;
        for (int k = 0; k < 3; ++k) p[k] = origin[k] + u * col[k] + v * row[k];
    }
};

// The trilinear interpolant at p of values v (vertex 4 x + 2 y + z).
inline float trilinearAt(const float v[8], const float p[3]) {
    const float x = p[0], y = p[1], z = p[2];
    const float c00 = v[0] + (v[1] - v[0]) * z, c01 = v[2] + (v[3] - v[2]) * z;
    const float c10 = v[4] + (v[5] - v[4]) * z, c11 = v[6] + (v[7] - v[6]) * z;
    const float c0 = c00 + (c01 - c00) * y, c1 = c10 + (c11 - c10) * y;
    return c0 + (c1 - c0) * x;
}

ISOPLANE_SIMD_KERNELS_BEGIN

// The steps a ray's path through a cell is sampled at for its first crossing: fine enough for the
// two sheets of a structure one cell thick.
constexpr int kCrossingSteps = 8;

// Where a magnified fragment's pixel is shaded. FirstCrossing: where its ray first rises through
// the isovalue in the cell (surfacePoints4), which a plane fitted to a cell holding two sheets
// of a thin structure misses. Plane: where the ray meets the fragment's plane, clamped to the
// cell, without the search: for a layer seen at a small weight (a translucent layer's colour
// enters a pixel at most at its opacity), whose specks show that much fainter, and which is
// mostly a thick surface (a skin) rather than thin sheets.
enum class PixelPoint { FirstCrossing, Plane };

namespace magnified_detail {

// std::clamp(x, 0, 1) per lane, NaN and -0 kept as it keeps them.
[[gnu::always_inline]] inline simd::f32x4 clampUnit(simd::f32x4 x) {
    const simd::f32x4 zero = simd::f32x4::zero(), one = simd::f32x4::splat(1.0f);
    return simd::select(simd::greater(x, one), one, simd::select(simd::greater(zero, x), zero, x));
}

// trilinearAt at four points (lanes of x, y, z), each lane the same operations as the scalar.
[[gnu::always_inline]] inline simd::f32x4 trilinear4(const float v[8], simd::f32x4 x, simd::f32x4 y, simd::f32x4 z) {
    using simd::f32x4;
    const f32x4 c00 = f32x4::splat(v[0]) + f32x4::splat(v[1] - v[0]) * z;
    const f32x4 c01 = f32x4::splat(v[2]) + f32x4::splat(v[3] - v[2]) * z;
    const f32x4 c10 = f32x4::splat(v[4]) + f32x4::splat(v[5] - v[4]) * z;
    const f32x4 c11 = f32x4::splat(v[6]) + f32x4::splat(v[7] - v[6]) * z;
    const f32x4 c0 = c00 + (c01 - c00) * y, c1 = c10 + (c11 - c10) * y;
    return c0 + (c1 - c0) * x;
}

}  // namespace magnified_detail

// Where the ray through point through, direction e, first rises through iso inside the cell
// (values v, vertex 4 x + 2 y + z, iso and v relative to the same sample): into p, linearly
// between the two of the path's kCrossingSteps + 1 evenly spaced samples (from where the ray
// enters the cell to where it leaves) that bracket it, else through clamped to the cell. Returns
// whether a crossing was found. The definition of surfacePoints4, which the renderer runs; steps
// in place of kCrossingSteps defines surfacePoints4<steps>.
inline bool surfacePoint(const float v[8], float iso, const float through[3], const float e[3], float p[3],
                         int steps = kCrossingSteps) {
    float t0 = -1e30f, t1 = 1e30f;
    for (int k = 0; k < 3; ++k) {
        if (e[k] == 0) {
            if (!(through[k] >= 0 && through[k] <= 1)) t1 = -1e30f;
            continue;
        }
        const float a = -through[k] / e[k], b = (1 - through[k]) / e[k];
        t0 = std::max(t0, std::min(a, b)), t1 = std::min(t1, std::max(a, b));
    }
    if (t0 < t1) {
        const float dt = (t1 - t0) * (1.0f / float(steps));
        float prev_t = t0, prev = 0, x[3];
        for (int i = 0; i <= steps; ++i) {
            const float t = t0 + float(i) * dt;
            for (int k = 0; k < 3; ++k) x[k] = std::clamp(through[k] + t * e[k], 0.0f, 1.0f);
            const float f = trilinearAt(v, x) - iso;
            if (i > 0 && prev < 0 && f >= 0) {
                const float at = prev_t + dt * (prev / (prev - f));
                for (int k = 0; k < 3; ++k) p[k] = std::clamp(through[k] + at * e[k], 0.0f, 1.0f);
                return true;
            }
            prev_t = t, prev = f;
        }
    }
    for (int k = 0; k < 3; ++k) p[k] = std::clamp(through[k], 0.0f, 1.0f);
    return false;
}

// The rays of the pixels a magnified fragment shades, where each meets the fragment's plane
// (FragmentPoints::at under the centroid of the fragment's own sub-samples there), in lanes of four:
// the first n in the order added, the rest of the last group of eight copies of the last ray.
struct FragmentRays {
    static constexpr int kMost = 16 * 16;  // the most pixels of a footprint (planView's limit)
    alignas(16) float x[kMost], y[kMost], z[kMost];
    int n = 0;

    // The ray of footprint pixel (cc, rr) whose sub-samples own (not 0) the fragment covers.
    void add(const FragmentPoints& points, int cc, int rr, uint32_t own) {
        float cu, cv, p[3];
        maskCentroid(own, &cu, &cv);
        points.at(cc, rr, cu, cv, p);
        x[n] = p[0], y[n] = p[1], z[n] = p[2];
        ++n;
    }
    // Fills the last group of eight (n > 0): the AVX2 kernels read rays eight at a time
    // (render/cpu/magnified_shading_avx2.h), the others four.
    void pad() {
        for (int i = n; i % 8 != 0; ++i) x[i] = x[n - 1], y[i] = y[n - 1], z[i] = z[n - 1];
    }
};

// surfacePoint of four rays of direction e through (x, y, z) (lanes), into (px, py, pz): each lane
// the float operations of surfacePoint for its ray alone, so a pixel's point does not depend on
// the rays beside it. Returns the lanes that found a crossing (bit per lane). kSteps: the
// samples of the path, as surfacePoint's steps.
template <int kSteps = kCrossingSteps>
inline int surfacePoints4(const float v[8], float iso, simd::f32x4 x, simd::f32x4 y, simd::f32x4 z, const float e[3],
                          simd::f32x4* px, simd::f32x4* py, simd::f32x4* pz) {
    using simd::f32x4;
    using magnified_detail::clampUnit;
    const f32x4 through[3] = {x, y, z}, zero = f32x4::zero(), one = f32x4::splat(1.0f);
    const f32x4 far = f32x4::splat(1e30f), sign = f32x4::splat(-0.0f);
    f32x4 t0 = simd::bitXor(far, sign), t1 = far;
    for (int k = 0; k < 3; ++k) {
        if (e[k] == 0) {
            const f32x4 inside = simd::greaterEqual(through[k], zero) & simd::greaterEqual(one, through[k]);
            t1 = simd::select(inside, t1, simd::bitXor(far, sign));
            continue;
        }
        const f32x4 ek = f32x4::splat(e[k]);
        const f32x4 a = simd::divide(simd::bitXor(through[k], sign), ek), b = simd::divide(one - through[k], ek);
        // std::min(a, b) and std::max(t0, .): b < a ? b : a, t0 < m ? m : t0.
        const f32x4 lo = simd::select(simd::greater(a, b), b, a), hi = simd::select(simd::greater(b, a), b, a);
        t0 = simd::select(simd::greater(lo, t0), lo, t0), t1 = simd::select(simd::greater(t1, hi), hi, t1);
    }
    const f32x4 open = simd::greater(t1, t0);
    const f32x4 dt = (t1 - t0) * f32x4::splat(1.0f / float(kSteps));
    const f32x4 ex = f32x4::splat(e[0]), ey = f32x4::splat(e[1]), ez = f32x4::splat(e[2]);
    f32x4 prev = zero, prev_t = t0, at_prev = zero, at_f = one, at_t = zero, found = zero;
    const int lanes_open = simd::signMask(open);
    for (int i = 0; i <= kSteps && lanes_open != 0; ++i) {
        const f32x4 t = t0 + f32x4::splat(float(i)) * dt;
        const f32x4 f = magnified_detail::trilinear4(v, clampUnit(x + t * ex), clampUnit(y + t * ey),
                                                     clampUnit(z + t * ez)) - f32x4::splat(iso);
        if (i > 0) {
            const f32x4 rising = simd::bitXor(found, simd::bitOr(found, open & simd::greater(zero, prev) &
                                                                            simd::greaterEqual(f, zero)));
            at_prev = simd::select(rising, prev, at_prev), at_f = simd::select(rising, f, at_f);
            at_t = simd::select(rising, prev_t, at_t), found = simd::bitOr(found, rising);
            if (simd::signMask(found) == lanes_open) break;
        }
        prev = f, prev_t = t;
    }
    const f32x4 at = at_t + dt * simd::divide(at_prev, at_prev - at_f);
    const f32x4 hit[3] = {clampUnit(x + at * ex), clampUnit(y + at * ey), clampUnit(z + at * ez)};
    *px = simd::select(found, hit[0], clampUnit(x));
    *py = simd::select(found, hit[1], clampUnit(y));
    *pz = simd::select(found, hit[2], clampUnit(z));
    return simd::signMask(found);
}

// The PixelPoint::Plane points of four rays through (x, y, z) (lanes; their points of the
// fragment's plane), into (px, py, pz): clamped to the cell, as surfacePoints4 gives a ray's
// point where it finds no crossing.
inline void planePoints4(simd::f32x4 x, simd::f32x4 y, simd::f32x4 z, simd::f32x4* px, simd::f32x4* py,
                         simd::f32x4* pz) {
    using magnified_detail::clampUnit;
    *px = clampUnit(x), *py = clampUnit(y), *pz = clampUnit(z);
}

// A cell's real samples as the pixels of its magnified fragment read them, loaded once per
// fragment: its values and isovalue (relative to vertex 0, as CellWork's) and, away from the
// volume's border (interior), the differences its central-difference gradient weighs: per axis
// a and pair (j, k) of the other two coordinates, inner = s(1) - s(-1) and outer = s(2) - s(0)
// along a (render/central_gradient.h's combineNeighbourhood).
struct CellShadingSamples {
    float v[8], iso;
    bool interior;
    alignas(16) float inner[3][4], outer[3][4];

    // The differences of n, as combineNeighbourhood subtracts them.
    void setNeighbourhood(const central_detail::Neighbourhood& n) {
        for (int a = 0; a < 3; ++a) (n.near1[a] - n.before[a]).store(inner[a]), (n.after[a] - n.near0[a]).store(outer[a]);
    }
};

// combineNeighbourhood at four points (lanes of p) of an interior cell s, into g: each lane the
// float operations of combineNeighbourhood at its point alone.
inline void centralGradients4(const CellShadingSamples& s, const simd::f32x4 p[3], simd::f32x4 g[3]) {
    using simd::f32x4;
    const f32x4 one = f32x4::splat(1.0f);
    const f32x4 q[3] = {one - p[0], one - p[1], one - p[2]};
    // Per axis the weights of the pairs (j, k) of the other two axes, (0,0), (0,1), (1,0), (1,1).
    const int other[3][2] = {{1, 2}, {0, 2}, {0, 1}};
    for (int a = 0; a < 3; ++a) {
        const int j = other[a][0], k = other[a][1];
        const f32x4 w[4] = {q[j] * q[k], q[j] * p[k], p[j] * q[k], p[j] * p[k]};
        f32x4 t[4];
        for (int c = 0; c < 4; ++c)
            t[c] = w[c] * (q[a] * f32x4::splat(s.inner[a][c]) + p[a] * f32x4::splat(s.outer[a][c]));
        g[a] = f32x4::splat(0.5f) * ((t[0] + t[1]) + (t[2] + t[3]));
    }
}

ISOPLANE_SIMD_KERNELS_END
}  // namespace isoplane
