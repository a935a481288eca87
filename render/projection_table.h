// SPDX-License-Identifier: BSD-3-Clause
// The cell projection table (paper section 4.3). With an orthographic view all cells project to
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

#include <array>
#include <cstdint>
#include <vector>

#include "render/view.h"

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
    std::vector<float> fraction;              // n*n*K*K (+4 padding): [(sy*n + sx)*K*K + row*K + col]
    // For K <= 4, per marker position and footprint row, the byte mask of the columns with a
    // non-zero fraction (byte col = 0x01): n*n*K words, [(sy*n + sx)*K + row]. It lets the
    // traversal test four bytes of its finished-pixel map at once (render/cpu/occlusion.h).
    std::vector<uint32_t> cover;

    const float* fractions(int sx, int sy) const { return &fraction[size_t(sy * n + sx) * K * K]; }
    const uint32_t* covers(int sx, int sy) const { return &cover[size_t(sy * n + sx) * K]; }
};

// Throws isoplane::Error if the footprint would exceed 16 x 16 pixels (a scale far above 1).
// margin > 0 (pixels) makes room for fragments that reach that far beyond the cell's projection
// (coverage.h): the marker moves up and left by margin, K grows to hold the larger shape, and a
// footprint row's cover mask holds every pixel within margin of the hull at the positions of its
// sub-pixel bin. margin = 0 is the paper's table.
CellProjection buildCellProjection(const Camera& camera, const std::array<double, 3>& spacing,
                                   int n = kMarkerSteps, double margin = 0);

// Area of the part of a convex polygon inside the axis-aligned box [x0, x1] x [y0, y1].
double clippedArea(const std::vector<std::array<double, 2>>& polygon, double x0, double y0, double x1,
                   double y1);

}  // namespace isoplane
