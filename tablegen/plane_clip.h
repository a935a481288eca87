// SPDX-License-Identifier: BSD-3-Clause
// Area of the plane n . p = c inside the unit cube [0,1]^3 (paper section 4.1, "We clip this plane
// to the bounds of the cell, compute the area remaining").
//
// Derivation: with k the axis of the largest |n_k|, the section projects one-to-one onto the
// coordinate plane of the other two axes (a, b), where it is the unit square cut to the strip
// c - n_k <= n_a a + n_b b <= c (or the reverse for n_k < 0). The strip is clipped with two
// Sutherland-Hodgman passes, and area_3d = area_2d * |n| / |n_k|. Dividing only by the largest
// component (>= |n| / sqrt(3)) keeps the result stable for near-axis normals such as
// (1, 1e-9, 1e-9), and planes through vertices, edges and faces need no special case.
#pragma once

#include <array>

namespace isoplane {

// n need not be unit; returns 0 for n = 0.
double clippedPlaneArea(const std::array<double, 3>& n, double c);

}  // namespace isoplane
