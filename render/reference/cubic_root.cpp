// SPDX-License-Identifier: BSD-3-Clause
// Root isolation for a cubic on an interval (Marmitt et al. 2004, section 4; the cubic itself is
// that of Parker et al., "Interactive ray tracing for isosurface rendering", Vis 1998, section 3.2).
// Bisection rather than Newton: each bracket is monotone, so bisection cannot fail, and the cost is
// paid once per ray that hits, not per cell.
#include "render/reference/cubic_root.h"

#include <algorithm>
#include <cmath>

namespace isoplane {
namespace {

// Real roots of a s^2 + b s + c, in ascending order; the stable form avoids cancellation.
int quadraticRoots(double a, double b, double c, double out[2]) {
    if (a == 0) {
        if (b == 0) return 0;
        out[0] = -c / b;
        return 1;
    }
    double disc = b * b - 4 * a * c;
    if (disc < 0) return 0;
    double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    if (q == 0) {  // b == 0 and c == 0: a double root at 0
        out[0] = 0;
        return 1;
    }
    double r1 = q / a, r2 = c / q;
    out[0] = std::min(r1, r2);
    out[1] = std::max(r1, r2);
    return 2;
}

double bisect(const double c[4], double lo, double hi, double g_lo) {
    for (int i = 0; i < 200; ++i) {
        double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;  // the bracket is as narrow as doubles allow
        double g = evalCubic(c, mid);
        if (g == 0) return mid;
        if ((g < 0) == (g_lo < 0)) {
            lo = mid;
            g_lo = g;
        } else {
            hi = mid;
        }
    }
    return 0.5 * (lo + hi);
}

// The ends and the extrema of g strictly inside [s0, s1], ascending; returns their count.
int breakPoints(const double c[4], double s0, double s1, double pts[4]) {
    int n = 0;
    pts[n++] = s0;
    double ext[2];
    int m = quadraticRoots(3 * c[3], 2 * c[2], c[1], ext);
    for (int i = 0; i < m; ++i) {
        if (ext[i] > s0 && ext[i] < s1) pts[n++] = ext[i];
    }
    pts[n++] = s1;
    return n;
}

double touchTolerance(const double c[4]) {
    const double scale = std::fabs(c[0]) + std::fabs(c[1]) + std::fabs(c[2]) + std::fabs(c[3]);
    return 64 * 2.220446049250313e-16 * scale;
}

}  // namespace

int allCubicRoots(const double c[4], double s0, double s1, double roots[3], bool rising_only) {
    double pts[4];
    const int n = breakPoints(c, s0, s1, pts);
    const double touch = touchTolerance(c);
    int count = 0;
    double g_prev = evalCubic(c, pts[0]);
    if (!rising_only && g_prev == 0) roots[count++] = pts[0];
    for (int i = 1; i < n && count < 3; ++i) {
        const double g = evalCubic(c, pts[i]);
        if (rising_only) {
            if (g_prev <= 0 && g > 0) roots[count++] = g_prev == 0 ? pts[i - 1] : bisect(c, pts[i - 1], pts[i], g_prev);
        } else if (g == 0) {
            roots[count++] = pts[i];  // the next piece starts on this zero and does not list it again
        } else if (g_prev != 0 && (g < 0) != (g_prev < 0)) {
            roots[count++] = bisect(c, pts[i - 1], pts[i], g_prev);
        } else if (i < n - 1 && std::fabs(g) <= touch) {
            roots[count++] = pts[i];
            g_prev = 0;  // a touching extremum is a zero: the next piece must not list it again
            continue;
        }
        g_prev = g;
    }
    return count;
}

bool firstCubicRoot(const double c[4], double s0, double s1, double* root, bool rising_only) {
    // Break points: the ends and the extrema of g strictly inside.
    double pts[4];
    int n = 0;
    pts[n++] = s0;
    double ext[2];
    int m = quadraticRoots(3 * c[3], 2 * c[2], c[1], ext);
    for (int i = 0; i < m; ++i) {
        if (ext[i] > s0 && ext[i] < s1) pts[n++] = ext[i];
    }
    pts[n++] = s1;
    // The zero tolerance of a touching extremum: a few rounding errors of evaluating g there.
    const double scale = std::fabs(c[0]) + std::fabs(c[1]) + std::fabs(c[2]) + std::fabs(c[3]);
    const double touch = 64 * 2.220446049250313e-16 * scale;
    double g_prev = evalCubic(c, pts[0]);
    for (int i = 1; i < n; ++i) {
        double g = evalCubic(c, pts[i]);
        if (rising_only) {
            // g is monotone on the piece: it rises through zero iff g_prev <= 0 < g. (A piece that
            // rises to exactly 0 is decided by the next piece, or the next cell.)
            if (g_prev <= 0 && g > 0) {
                *root = g_prev == 0 ? pts[i - 1] : bisect(c, pts[i - 1], pts[i], g_prev);
                return true;
            }
        } else {
            if (g_prev == 0) {
                *root = pts[i - 1];
                return true;
            }
            if (g == 0 || (g < 0) != (g_prev < 0)) {
                *root = g == 0 ? pts[i] : bisect(c, pts[i - 1], pts[i], g_prev);
                return true;
            }
            if (i < n - 1 && std::fabs(g) <= touch) {  // an extremum that touches zero
                *root = pts[i];
                return true;
            }
        }
        g_prev = g;
    }
    return false;
}

}  // namespace isoplane
