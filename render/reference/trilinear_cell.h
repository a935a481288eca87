// SPDX-License-Identifier: BSD-3-Clause
// The trilinear interpolant of one cell, restricted to a ray (Parker et al. 1998, section 3.2),
// and its gradient. Vertex i of the cell sits at ((i>>2)&1, (i>>1)&1, i&1) (runtime/isoplane.h).
#pragma once

#include <array>

namespace isoplane {

// Coefficients c[0..3] of g(s) = f(a + s b) - level, where f is the trilinear interpolant of the
// vertex values v[0..7] in cell-local coordinates, a the ray's local position at s = 0 and b its
// local displacement per unit s. Exact up to rounding; a and b need not stay inside the cell.
void cubicAlongRay(const double v[8], const std::array<double, 3>& a, const std::array<double, 3>& b,
                   double level, double c[4]);

// The trilinear interpolant and its gradient (per unit of local coordinate) at local point p.
double trilinearValue(const double v[8], const std::array<double, 3>& p);
std::array<double, 3> trilinearGradient(const double v[8], const std::array<double, 3>& p);

}  // namespace isoplane
