// SPDX-License-Identifier: BSD-3-Clause
// Per-pixel shading of magnified cells. One colour per fragment is exact enough while a cell
// projects to about a pixel: its few pixels would differ by less than the image shows. A cell
// magnified to several pixels (a small volume seen close, or a coarse axis of an anisotropic one)
// drawn in one colour is a flat facet, and the smooth central-difference normal the reference
// and VTK's per-vertex normals interpolate across it shows as a mosaic of cells instead. So
// where a cell edge projects longer than kMagnifiedCellPixels, each pixel a fragment adds
// sub-samples to is shaded on its own: the real samples' gradient at the point of the fragment's
// plane under the centroid of those sub-samples, as the rays through them would meet it.
// Internal to the renderer.
#pragma once

#include <algorithm>
#include <cstdint>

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

// The centroid of a 4 x 4 sub-sample mask's set bits (bit 4 j + i at ((2i + 1) / 8, (2j + 1) / 8)
// of its pixel), in pixel units from the pixel's corner. mask must not be 0.
inline void maskCentroid(uint32_t mask, float* cu, float* cv) {
    constexpr uint32_t kColumn = 0x1111u, kRow = 0x000fu;
    int su = 0, sv = 0;
    for (int i = 0; i < 4; ++i) {
        su += (2 * i + 1) * __builtin_popcount(mask & (kColumn << i));
        sv += (2 * i + 1) * __builtin_popcount(mask & (kRow << (4 * i)));
    }
    const float scale = 1.0f / (8.0f * float(__builtin_popcount(mask)));
    *cu = float(su) * scale, *cv = float(sv) * scale;
}

// The points of the plane n.x = rho (cell index coordinates from the cell's vertex 0, n facing
// the eye: n.e != 0) under the pixels of a fragment's footprint: the ray through screen offset s
// from vertex 0 meets the plane at x(s) = s_u A + s_v B + (rho / n.e) e, A = a - (n.a / n.e) e,
// B = b - (n.b / n.e) e (render/coverage.h's ray test). ou, ov: vertex 0's offset plus the
// marker's fraction, so that footprint pixel (col, row) starts at screen offset (col - ou, row - ov).
struct FragmentPoints {
    float origin[3], col[3], row[3];

    FragmentPoints() = default;

    FragmentPoints(const CoverageView& view, const float n[3], float rho, float fu, float fv) {
        double ne = 0, na = 0, nb = 0;
        for (int k = 0; k < 3; ++k) ne += n[k] * view.e[k], na += n[k] * view.a[k], nb += n[k] * view.b[k];
        const double ou = view.vertex0[0] + fu, ov = view.vertex0[1] + fv;
        for (int k = 0; k < 3; ++k) {
            const double A = view.a[k] - na / ne * view.e[k], B = view.b[k] - nb / ne * view.e[k];
            col[k] = float(A), row[k] = float(B);
            origin[k] = float(rho / ne * view.e[k] - ou * A - ov * B);
        }
    }

    // The point under (cc + cu, rr + cv) of the footprint, clamped to the cell.
    void at(int cc, int rr, float cu, float cv, float p[3]) const {
        const float u = float(cc) + cu, v = float(rr) + cv;
        for (int k = 0; k < 3; ++k) p[k] = std::clamp(origin[k] + u * col[k] + v * row[k], 0.0f, 1.0f);
    }
};

}  // namespace isoplane
