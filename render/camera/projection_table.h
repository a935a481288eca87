// SPDX-License-Identifier: BSD-3-Clause
// The cell projection table (paper section 4.3): the orthographic camera's cell marker and
// footprint (render/camera/camera.h, points 1 and 3). With an orthographic view all cells project to
// congruent polygons, so one cell is projected once: its 8 vertices, their convex hull, and the
// hull's bounding-rectangle minimum corner, the projection marker (the paper's "lower left"; here
// the minimum column and row, rows growing down the screen). For each of n x n sub-pixel marker
// positions (sample at the centre of each sub-pixel square) the table stores the fraction of the
// hull's area inside each pixel of a K x K footprint whose first pixel holds the marker. K is the
// smallest size that holds the hull at every sampled position: 3 for a unit cube with one pixel per
// voxel spacing, 4 for 1 x 1 x 2 spacing (section 5.2).
// The marker of cell (x, y, z) is marker0 + x*step[0] + y*step[1] + z*step[2] (the paper's
// incremental offsets from the first cell).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "render/camera/camera.h"

namespace isoplane {

constexpr int kMarkerSteps = 20;  // the paper's 20 x 20 sub-pixel positions

struct CellProjection {
    int n = kMarkerSteps;
    int K = 3;
    // Image position (pixels) of the marker of the cell whose vertex 0 is at world origin, and its
    // change per cell along each volume axis: {column, row}.
    std::array<double, 2> marker0{0, 0};
    std::array<std::array<double, 2>, 3> step{};
    std::array<double, 2> vertex0{0, 0};      // the cell's vertex 0 relative to its marker
    std::vector<std::array<double, 2>> hull;  // counter-clockwise, marker at (0, 0)
    double hull_area = 0;                     // in pixels^2
    // n*n*K*K (+4 padding): [(sy*n + sx)*K*K + row*K + col]; empty when built for polygons with K > 4
    std::vector<float> fraction;
    // For K <= 4, per marker position and footprint row, the byte mask of the columns with a
    // non-zero fraction (byte col = 0x01): n*n*K words, [(sy*n + sx)*K + row]. It lets the
    // traversal test four bytes of its finished-pixel map at once (render/cpu/occlusion.h).
    std::vector<uint32_t> cover;

    const float* fractions(int sx, int sy) const { return &fraction[size_t(sy * n + sx) * K * K]; }
    const uint32_t* covers(int sx, int sy) const { return &cover[size_t(sy * n + sx) * K]; }
};

// The image position (pixels, {column, row}) of the marker of cell (x, y, z), the index of its
// vertex 0 in the projection's volume: marker0 + x step[0] + y step[1] + z step[2].
inline std::array<double, 2> cellMarker(const CellProjection& P, const std::array<size_t, 3>& cell) {
    std::array<double, 2> m = P.marker0;
    for (int a = 0; a < 3; ++a)
        for (int k = 0; k < 2; ++k) m[size_t(k)] += double(cell[size_t(a)]) * P.step[size_t(a)][size_t(k)];
    return m;
}

// An inclusive rectangle of pixels; may reach outside the image.
struct PixelRect {
    int col0 = 0, col1 = -1, row0 = 0, row1 = -1;
};

// The pixels the K x K footprints of the cells first..last (inclusive, per axis) can touch: every
// pixel with a non-zero fraction (or cover bit) of any of those cells lies inside. The marker is
// affine in the cell index, so its extremes are at the corner cells of the range; the footprint
// of a marker m holds the pixels floor(m) .. floor(m) + K - 1 on each image axis.
// Inline: the block order calls it once per block, tens of thousands of times a frame.
inline PixelRect cellRangeFootprint(const CellProjection& P, const std::array<size_t, 3>& first,
                                    const std::array<size_t, 3>& last) {
    double lo[2] = {P.marker0[0], P.marker0[1]}, hi[2] = {P.marker0[0], P.marker0[1]};
    for (int a = 0; a < 3; ++a)
        for (int k = 0; k < 2; ++k) {
            const double s0 = double(first[size_t(a)]) * P.step[size_t(a)][size_t(k)];
            const double s1 = double(last[size_t(a)]) * P.step[size_t(a)][size_t(k)];
            lo[k] += std::min(s0, s1);
            hi[k] += std::max(s0, s1);
        }
    PixelRect r;
    r.col0 = int(std::floor(lo[0]));
    r.row0 = int(std::floor(lo[1]));
    r.col1 = int(std::floor(hi[0])) + P.K - 1;
    r.row1 = int(std::floor(hi[1])) + P.K - 1;
    return r;
}

// Throws isoplane::Error if the footprint would exceed 16 x 16 pixels (a scale far above 1).
// margin > 0 (pixels) makes room for fragments that reach that far beyond the cell's projection
// (coverage.h): the marker moves up and left by margin, K grows to hold the larger shape, and a
// footprint row's cover mask holds every pixel within margin of the hull at the positions of its
// sub-pixel bin. margin = 0 is the paper's table. polygons: the cells are drawn as fragment
// polygons (coverage, 'over'), which read the fractions only through the cover masks, so beyond
// K = 4, where there are none, the table is not built (at scale 2 its 25,600 clips are most of a
// new view's planning).
CellProjection buildCellProjection(const Camera& camera, const std::array<double, 3>& spacing,
                                   int n = kMarkerSteps, double margin = 0, bool polygons = false);

// Area of the part of a convex polygon inside the axis-aligned box [x0, x1] x [y0, y1].
double clippedArea(const std::vector<std::array<double, 2>>& polygon, double x0, double y0, double x1,
                   double y1);

}  // namespace isoplane
