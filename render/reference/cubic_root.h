// SPDX-License-Identifier: BSD-3-Clause
// The first root of a cubic in an interval, for the ray-trilinear intersection of the reference
// ray caster (Marmitt, Kleer, Wald, Friedrich, Slusallek, "Fast and accurate ray-voxel
// intersection techniques for iso-surface ray tracing", VMV 2004, section 4: isolate the roots with
// the extrema of the cubic, then refine inside the first bracketing sub-interval).
#pragma once

namespace isoplane {

// g(s) = c[0] + c[1] s + c[2] s^2 + c[3] s^3. Finds the smallest s in [s0, s1] with g(s) = 0:
// the interval is cut at the real roots of g' that lie inside it, so that g is monotone on each
// piece; the first piece whose ends bracket a sign change (or end on an exact zero) holds the first
// root, which is refined by bisection to full double precision. A root of even multiplicity
// (the ray touching the surface without crossing it) is found when g is zero, to a relative
// tolerance, at the extremum that makes it; any other ray that merely comes close is a miss.
// Returns false when there is no root. Requires s0 <= s1 and finite coefficients.
// With rising_only, only a root where g goes from negative to positive counts (the ray entering
// the region above the level); touching roots are then skipped.
bool firstCubicRoot(const double c[4], double s0, double s1, double* root, bool rising_only = false);

// Every root of g in [s0, s1], ascending, by the same pieces, brackets and tolerances as
// firstCubicRoot (whose root is always roots[0]): a root shared by two pieces (an exact zero at a
// break point) is listed once. Returns the count, at most 3. With rising_only, only the roots where
// g goes from negative to positive.
int allCubicRoots(const double c[4], double s0, double s1, double roots[3], bool rising_only = false);

// g(s) for the same coefficients (Horner).
inline double evalCubic(const double c[4], double s) { return ((c[3] * s + c[2]) * s + c[1]) * s + c[0]; }

}  // namespace isoplane
