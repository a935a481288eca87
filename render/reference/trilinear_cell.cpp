// SPDX-License-Identifier: BSD-3-Clause
// The cubic of the trilinear interpolant along a ray (Parker, Shirley, Livnat, Hansen, Sloan,
// "Interactive ray tracing for isosurface rendering", Vis 1998, section 3.2): each vertex weight is
// a product of three factors, x or 1 - x per axis, each linear in s along the ray, so the weighted
// sum is a cubic; the product is expanded term by term.
#include "render/reference/trilinear_cell.h"

namespace isoplane {

void cubicAlongRay(const double v[8], const std::array<double, 3>& a, const std::array<double, 3>& b,
                   double level, double c[4]) {
    // Factor per axis and bit: bit 1 -> a + b s, bit 0 -> (1 - a) - b s.
    double f0[2][3], f1[2][3];
    for (int axis = 0; axis < 3; ++axis) {
        f0[1][axis] = a[axis];
        f1[1][axis] = b[axis];
        f0[0][axis] = 1 - a[axis];
        f1[0][axis] = -b[axis];
    }
    c[0] = -level;
    c[1] = c[2] = c[3] = 0;
    for (int i = 0; i < 8; ++i) {
        const int bx = (i >> 2) & 1, by = (i >> 1) & 1, bz = i & 1;
        const double p0 = f0[bx][0], p1 = f1[bx][0];
        const double q0 = f0[by][1], q1 = f1[by][1];
        const double r0 = f0[bz][2], r1 = f1[bz][2];
        c[0] += v[i] * (p0 * q0 * r0);
        c[1] += v[i] * (p1 * q0 * r0 + p0 * q1 * r0 + p0 * q0 * r1);
        c[2] += v[i] * (p1 * q1 * r0 + p1 * q0 * r1 + p0 * q1 * r1);
        c[3] += v[i] * (p1 * q1 * r1);
    }
}

double trilinearValue(const double v[8], const std::array<double, 3>& p) {
    double sum = 0;
    for (int i = 0; i < 8; ++i) {
        double wx = (i >> 2) & 1 ? p[0] : 1 - p[0];
        double wy = (i >> 1) & 1 ? p[1] : 1 - p[1];
        double wz = i & 1 ? p[2] : 1 - p[2];
        sum += v[i] * wx * wy * wz;
    }
    return sum;
}

std::array<double, 3> trilinearGradient(const double v[8], const std::array<double, 3>& p) {
    std::array<double, 3> g{0, 0, 0};
    for (int i = 0; i < 8; ++i) {
        const int bx = (i >> 2) & 1, by = (i >> 1) & 1, bz = i & 1;
        double wx = bx ? p[0] : 1 - p[0], dx = bx ? 1 : -1;
        double wy = by ? p[1] : 1 - p[1], dy = by ? 1 : -1;
        double wz = bz ? p[2] : 1 - p[2], dz = bz ? 1 : -1;
        g[0] += v[i] * dx * wy * wz;
        g[1] += v[i] * wx * dy * wz;
        g[2] += v[i] * wx * wy * dz;
    }
    return g;
}

}  // namespace isoplane
