// SPDX-License-Identifier: BSD-3-Clause
// Plane-cube section area by dominant-axis projection (derivation in tablegen/plane_clip.h).
#include "tablegen/plane_clip.h"

#include <cmath>

namespace isoplane {
namespace {

struct Polygon {
    double x[8], y[8];
    int n = 0;
};

// Keeps the part of `in` where alpha*x + beta*y <= bound.
Polygon clipHalfPlane(const Polygon& in, double alpha, double beta, double bound) {
    Polygon out;
    for (int i = 0; i < in.n; ++i) {
        const int j = i + 1 == in.n ? 0 : i + 1;
        const double di = alpha * in.x[i] + beta * in.y[i] - bound;
        const double dj = alpha * in.x[j] + beta * in.y[j] - bound;
        if (di <= 0) out.x[out.n] = in.x[i], out.y[out.n] = in.y[i], ++out.n;
        if ((di < 0 && dj > 0) || (di > 0 && dj < 0)) {
            // Step from the endpoint nearer the line, so that a crossing close to a vertex keeps
            // its relative precision (tiny corner sections).
            const bool from_i = std::fabs(di) <= std::fabs(dj);
            const int a = from_i ? i : j, b = from_i ? j : i;
            const double t = (from_i ? di : dj) / (from_i ? di - dj : dj - di);
            out.x[out.n] = in.x[a] + t * (in.x[b] - in.x[a]);
            out.y[out.n] = in.y[a] + t * (in.y[b] - in.y[a]);
            ++out.n;
        }
    }
    return out;
}

double shoelace(const Polygon& p) {
    double twice = 0;
    for (int i = 0; i < p.n; ++i) {
        const int j = i + 1 == p.n ? 0 : i + 1;
        twice += p.x[i] * p.y[j] - p.x[j] * p.y[i];
    }
    return std::fabs(twice) * 0.5;
}

}  // namespace

double clippedPlaneArea(const std::array<double, 3>& n, double c) {
    int k = 0;
    for (int i = 1; i < 3; ++i)
        if (std::fabs(n[i]) > std::fabs(n[k])) k = i;
    if (n[k] == 0) return 0;
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    // n_a x + n_b y + n_k z = c with z in [0, 1]  <=>  s = n_a x + n_b y in [c - max(n_k,0), c - min(n_k,0)]
    const double lo = c - std::fmax(n[k], 0.0), hi = c - std::fmin(n[k], 0.0);
    // s at the square's corners bounds s over it: a side of the strip that lies outside the
    // square needs no clipping pass.
    const double s_min = std::fmin(0.0, n[a]) + std::fmin(0.0, n[b]);
    const double s_max = std::fmax(0.0, n[a]) + std::fmax(0.0, n[b]);
    if (hi < s_min || lo > s_max) return 0;
    Polygon strip;
    strip.n = 4;
    const double sx[4] = {0, 1, 1, 0}, sy[4] = {0, 0, 1, 1};
    for (int i = 0; i < 4; ++i) strip.x[i] = sx[i], strip.y[i] = sy[i];
    if (hi < s_max) strip = clipHalfPlane(strip, n[a], n[b], hi);
    if (strip.n >= 3 && lo > s_min) strip = clipHalfPlane(strip, -n[a], -n[b], -lo);
    if (strip.n < 3) return 0;
    const double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    return shoelace(strip) * length / std::fabs(n[k]);
}

}  // namespace isoplane
