// SPDX-License-Identifier: BSD-3-Clause
// The vector-area method (derivation in tablegen/vector_area_entry.h).
#include "tablegen/vector_area_entry.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace isoplane {
namespace {

// (x - log(1 + x)) / x^2 for x in (-1, 0], by its series near 0 where the difference cancels.
double logRemainder(double x) {
    if (std::fabs(x) < 1e-2) {
        double sum = 0, power = 1;
        for (int k = 0; k < 8; ++k, power *= -x) sum += power / (k + 2);
        return sum;
    }
    return (x - std::log1p(x)) / (x * x);
}

struct Linear {
    double at0, slope;  // value at u = 0 and du
    double operator()(double u) const { return at0 + slope * u; }
};

// ∫_{ua}^{ub} p/q du for linear p, q with q of one sign on (ua, ub). With the base point b the
// end where |q| is larger, Δ the signed step to the other end, x = q'Δ/q(b) in (-1, 0] and
// c = p(b) q' - p' q(b) (the same at every point):
//     ∫_b^{b+Δ} p/q = Δ p(b)/q(b) - c (Δ/q(b))^2 (x - log(1+x))/x^2,
// which has no division by q' and so stays accurate when q is nearly constant.
double integrateRatio(const Linear& p, const Linear& q, double ua, double ub) {
    const bool base_at_a = std::fabs(q(ua)) >= std::fabs(q(ub));
    const double base = base_at_a ? ua : ub;
    const double delta = base_at_a ? ub - ua : ua - ub;
    const double qb = q(base), pb = p(base);
    double integral;
    const double q_far = q(base + delta);
    if (q_far * qb <= 0 || std::fabs(q_far) <= 1e-12 * std::fabs(qb)) {
        // q vanishes at the far end (up to rounding): the ratio stays in [0, 1] only because p
        // shares that root, so p/q is the constant p'/q'.
        integral = delta * p.slope / q.slope;
    } else {
        const double x = q.slope * delta / qb;
        const double c = pb * q.slope - p.slope * qb;
        const double step = delta / qb;
        integral = delta * pb / qb - c * step * step * logRemainder(x);
    }
    return base_at_a ? integral : -integral;
}

}  // namespace

double superLevelArea(double f00, double f10, double f01, double f11, double level) {
    // For a fixed u, f is linear in v between g0(u) = f(u,0) - level and g1(u) = f(u,1) - level;
    // the length of {v : f > level} is 1, 0, g0/(g0-g1) or g1/(g1-g0) by the signs of g0, g1.
    const Linear g0{f00 - level, f10 - f00};
    const Linear g1{f01 - level, f11 - f01};
    // 0, the roots of g0 and g1 inside (0, 1) in increasing order, 1.
    double breaks[4] = {0};
    int count = 1;
    for (const Linear& g : {g0, g1}) {
        if (g.slope == 0) continue;
        const double root = -g.at0 / g.slope;
        if (root > 0 && root < 1) breaks[count++] = root;
    }
    if (count == 3 && breaks[2] < breaks[1]) std::swap(breaks[1], breaks[2]);
    breaks[count++] = 1;
    double area = 0;
    for (int i = 0; i + 1 < count; ++i) {
        const double ua = breaks[i], ub = breaks[i + 1];
        if (ub <= ua) continue;
        const double mid = 0.5 * (ua + ub);
        const bool above0 = g0(mid) > 0, above1 = g1(mid) > 0;
        if (above0 && above1) area += ub - ua;
        else if (above0) area += integrateRatio(g0, Linear{g0.at0 - g1.at0, g0.slope - g1.slope}, ua, ub);
        else if (above1) area += integrateRatio(g1, Linear{g1.at0 - g0.at0, g1.slope - g0.slope}, ua, ub);
    }
    return std::clamp(area, 0.0, 1.0);
}

std::array<double, 3> trilinearVectorArea(const double v[8], double level) {
    std::array<double, 3> area{0, 0, 0};
    for (int axis = 0; axis < 3; ++axis) {
        const int normal_bit = 4 >> axis;
        const int u_bit = 4 >> ((axis + 1) % 3), v_bit = 4 >> ((axis + 2) % 3);
        for (int side = 0; side < 2; ++side) {
            const int base = side ? normal_bit : 0;
            const double a = superLevelArea(v[base], v[base | u_bit], v[base | v_bit], v[base | u_bit | v_bit], level);
            area[axis] += side ? a : -a;  // outward normal of the face x_axis = side
        }
    }
    return area;
}

EntryValue vectorAreaEntry(const uint8_t v[8], double level) {
    EntryValue out;
    double values[8];
    for (int i = 0; i < 8; ++i) values[i] = v[i];
    const std::array<double, 3> a = trilinearVectorArea(values, level);
    const double length = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    if (length < 1e-12) {
        out.flags = kFlagAmbiguous;
        return out;
    }
    for (int k = 0; k < 3; ++k) out.plane.normal[k] = float(a[k] / length);
    out.plane.area = float(length);
    return out;
}

}  // namespace isoplane
