// SPDX-License-Identifier: BSD-3-Clause
// Slow reference entry (tablegen/reference_entry.h).
#include "tablegen/reference_entry.h"

#include "tablegen/method_registry.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace isoplane {
namespace {

using Vec = std::array<long double, 3>;

constexpr int kEdges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                               {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

using Real = long double;
Vec corner(int i) { return {Real((i >> 2) & 1), Real((i >> 1) & 1), Real(i & 1)}; }

bool isNeighbour(int i, int j) {
    for (const auto& e : kEdges)
        if ((e[0] == i && e[1] == j) || (e[0] == j && e[1] == i)) return true;
    return false;
}

// Exact rationals, enough for the normal equations of a unit cube (numerators and denominators
// stay far below 2^62; products are formed in 128 bits and reduced).
struct Rational {
    int64_t num = 0, den = 1;
    static int64_t gcd(int64_t a, int64_t b) {
        a = a < 0 ? -a : a, b = b < 0 ? -b : b;
        while (b) a %= b, std::swap(a, b);
        return a ? a : 1;
    }
    static Rational make(__int128 n, __int128 d) {
        if (d < 0) n = -n, d = -d;
        __int128 a = n < 0 ? -n : n, b = d;
        while (b) a %= b, std::swap(a, b);
        if (a == 0) a = 1;
        return {int64_t(n / a), int64_t(d / a)};
    }
    Rational operator-(const Rational& o) const { return make(__int128(num) * o.den - __int128(o.num) * den, __int128(den) * o.den); }
    Rational operator*(const Rational& o) const { return make(__int128(num) * o.num, __int128(den) * o.den); }
    Rational operator/(const Rational& o) const { return make(__int128(num) * o.den, __int128(den) * o.num); }
    bool zero() const { return num == 0; }
};

// Solves G x = b (4x4) by Gauss-Jordan elimination over the rationals; false when G is singular.
bool solve4(Rational G[4][5], Rational x[4]) {
    for (int col = 0; col < 4; ++col) {
        int pivot = -1;
        for (int row = col; row < 4 && pivot < 0; ++row)
            if (!G[row][col].zero()) pivot = row;
        if (pivot < 0) return false;
        for (int k = 0; k < 5; ++k) std::swap(G[col][k], G[pivot][k]);
        for (int row = 0; row < 4; ++row) {
            if (row == col || G[row][col].zero()) continue;
            const Rational f = G[row][col] / G[col][col];
            for (int k = col; k < 5; ++k) G[row][k] = G[row][k] - f * G[col][k];
        }
    }
    for (int k = 0; k < 4; ++k) x[k] = G[k][4] / G[k][k];
    return true;
}

}  // namespace

bool referenceMarkedAllVoxels(const uint8_t*, int, double, int) { return true; }

bool referenceMarkedEdgeCrossings(const uint8_t v[8], int, double level, int i) {
    for (const auto& e : kEdges)
        if ((e[0] == i || e[1] == i) && ((v[e[0]] > level) != (v[e[1]] > level))) return true;
    return false;
}

bool referenceMarkedSansClamped(const uint8_t v[8], int r, double, int i) {
    if (v[i] != 0 && v[i] != r - 1) return true;
    for (int j = 0; j < 8; ++j)
        if (isNeighbour(i, j) && v[j] != v[i]) return true;
    return false;
}

long double referencePlaneArea(const Vec& n, long double c) {
    const long double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (len == 0) return 0;
    std::vector<Vec> points;
    for (const auto& e : kEdges) {
        const Vec a = corner(e[0]), b = corner(e[1]);
        const long double fa = n[0] * a[0] + n[1] * a[1] + n[2] * a[2] - c;
        const long double fb = n[0] * b[0] + n[1] * b[1] + n[2] * b[2] - c;
        if (fa == 0) points.push_back(a);
        if (fb == 0) points.push_back(b);
        if ((fa < 0 && fb > 0) || (fa > 0 && fb < 0)) {
            const long double t = fa / (fa - fb);
            points.push_back({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])});
        }
    }
    if (points.size() < 3) return 0;
    Vec centre{0, 0, 0};
    for (const Vec& p : points)
        for (int k = 0; k < 3; ++k) centre[k] += p[k] / points.size();
    // An orthonormal basis (e1, e2) of the plane.
    const Vec unit{n[0] / len, n[1] / len, n[2] / len};
    const Vec helper = std::fabs(unit[0]) < 0.9L ? Vec{1, 0, 0} : Vec{0, 1, 0};
    Vec e1{unit[1] * helper[2] - unit[2] * helper[1], unit[2] * helper[0] - unit[0] * helper[2],
           unit[0] * helper[1] - unit[1] * helper[0]};
    const long double l1 = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
    for (auto& x : e1) x /= l1;
    const Vec e2{unit[1] * e1[2] - unit[2] * e1[1], unit[2] * e1[0] - unit[0] * e1[2], unit[0] * e1[1] - unit[1] * e1[0]};
    std::vector<std::pair<long double, std::array<long double, 2>>> polar;
    for (const Vec& p : points) {
        const Vec d{p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]};
        const long double u = d[0] * e1[0] + d[1] * e1[1] + d[2] * e1[2];
        const long double w = d[0] * e2[0] + d[1] * e2[1] + d[2] * e2[2];
        polar.push_back({std::atan2(w, u), {u, w}});
    }
    std::sort(polar.begin(), polar.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    long double twice = 0;
    for (size_t i = 0; i < polar.size(); ++i) {
        const auto& a = polar[i].second;
        const auto& b = polar[(i + 1) % polar.size()].second;
        twice += a[0] * b[1] - a[1] * b[0];
    }
    return std::fabs(twice) / 2;
}

namespace {

// Length of {s in [0,1] : a + (b - a) s > level}, by solving the linear equation directly.
Real superLevelLength(Real a, Real b, Real level) {
    const bool above_a = a > level, above_b = b > level;
    if (above_a == above_b) return above_a ? 1 : 0;
    const Real s = (level - a) / (b - a);
    return above_a ? s : 1 - s;
}

// 16-point Gauss-Legendre quadrature of the line lengths over [a, b].
Real gaussPanel(Real f00, Real f10, Real f01, Real f11, Real level, Real a, Real b) {
    static const Real node[8] = {0.0950125098376374401853193L, 0.2816035507792589132304605L, 0.4580167776572273863424194L,
                                 0.6178762444026437484466718L, 0.7554044083550030338951012L, 0.8656312023878317438804679L,
                                 0.9445750230732325760779884L, 0.9894009349916499325961542L};
    static const Real weight[8] = {0.1894506104550684962853967L, 0.1826034150449235888667637L, 0.1691565193950025381893121L,
                                   0.1495959888165767320815017L, 0.1246289712555338720524763L, 0.0951585116824927848099251L,
                                   0.0622535239386478928628438L, 0.0271524594117540948517806L};
    const Real half = (b - a) / 2, mid = (b + a) / 2;
    Real sum = 0;
    for (int k = 0; k < 8; ++k)
        for (Real u : {mid - half * node[k], mid + half * node[k]})
            sum += weight[k] * superLevelLength(f00 + (f10 - f00) * u, f01 + (f11 - f01) * u, level);
    return half * sum;
}

// Bisects a panel until its two halves agree with it: the length is smooth on the panel but a
// pole of its rational form may lie just outside.
Real adaptivePanel(Real f00, Real f10, Real f01, Real f11, Real level, Real a, Real b, Real whole, int depth) {
    const Real m = (a + b) / 2;
    const Real left = gaussPanel(f00, f10, f01, f11, level, a, m);
    const Real right = gaussPanel(f00, f10, f01, f11, level, m, b);
    if (depth == 0 || std::fabs(left + right - whole) < 1e-16L) return left + right;
    return adaptivePanel(f00, f10, f01, f11, level, a, m, left, depth - 1) +
           adaptivePanel(f00, f10, f01, f11, level, m, b, right, depth - 1);
}

// Area of {f > level} on a face: adaptive quadrature of the line lengths over the pieces
// between the face edges' level crossings, where the length is smooth.
Real referenceFaceArea(Real f00, Real f10, Real f01, Real f11, Real level) {
    std::vector<Real> cuts = {0, 1};
    for (auto [a, b] : {std::pair<Real, Real>{f00, f10}, {f01, f11}})
        if ((a > level) != (b > level)) cuts.push_back((level - a) / (b - a));
    std::sort(cuts.begin(), cuts.end());
    Real area = 0;
    for (size_t i = 0; i + 1 < cuts.size(); ++i) {
        const Real whole = gaussPanel(f00, f10, f01, f11, level, cuts[i], cuts[i + 1]);
        area += adaptivePanel(f00, f10, f01, f11, level, cuts[i], cuts[i + 1], whole, 40);
    }
    return area;
}

}  // namespace

// The vector-area method: the divergence-theorem face sums of tablegen/vector_area_entry.h by
// quadrature instead of its closed form.
ReferenceEntry referenceVectorAreaEntry(const uint8_t v[8], double level) {
    ReferenceEntry out;
    Vec a{0, 0, 0};
    for (int axis = 0; axis < 3; ++axis) {
        int others[2], n = 0;
        for (int k = 0; k < 3; ++k)
            if (k != axis) others[n++] = 4 >> k;
        for (int side = 0; side < 2; ++side) {
            const int base = side ? 4 >> axis : 0;
            const Real face = referenceFaceArea(v[base], v[base | others[0]], v[base | others[1]],
                                                v[base | others[0] | others[1]], level);
            a[axis] += side ? face : -face;
        }
    }
    const Real len = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    if (len < 1e-12L) {
        out.flags = kFlagAmbiguous;
        return out;
    }
    out.normal = {a[0] / len, a[1] / len, a[2] / len};
    out.area = len;
    return out;
}

ReferenceEntry referenceEntry(const uint8_t v[8], int r, double level, Method method) {
    ReferenceEntry out;
    int above = 0;
    for (int i = 0; i < 8; ++i) above += v[i] > level;
    if (above == 0 || above == 8) {
        out.flags = kFlagEmpty;
        return out;
    }
    const MethodFitRow& method_row = methodFit(method);
    if (!method_row.reference_marked) return method_row.reference_unfitted_entry(v, level);
    Rational G[4][5];
    int marked_count = 0;
    for (int i = 0; i < 8; ++i) {
        if (!method_row.reference_marked(v, r, level, i)) continue;
        ++marked_count;
        const int64_t a[4] = {(i >> 2) & 1, (i >> 1) & 1, i & 1, 1};
        for (int row = 0; row < 4; ++row) {
            for (int col = 0; col < 4; ++col) G[row][col].num += a[row] * a[col];
            G[row][4].num += a[row] * v[i];
        }
    }
    Rational x[4];
    if (marked_count < 4 || !solve4(G, x)) {
        out.flags = kFlagAmbiguous;  // the fast path's minimum-norm plane is not re-derived here
        return out;
    }
    // Scale the plane to integer coefficients: n . p = level * L - D * L with L the common
    // denominator, so that the polygon's vertex tests are exact.
    int64_t L = 1;
    for (const Rational& q : x) L = L / Rational::gcd(L, q.den) * q.den;
    Real n[4];
    for (int k = 0; k < 4; ++k) n[k] = Real(x[k].num * (L / x[k].den));
    for (int i = 0; i < 8; ++i) {
        if (!method_row.reference_marked(v, r, level, i)) continue;
        const Vec p = corner(i);
        const Real e = (n[0] * p[0] + n[1] * p[1] + n[2] * p[2] + n[3]) / Real(L) - v[i];
        out.residual += e * e;
    }
    const Real len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (len == 0) {
        out.flags = kFlagAmbiguous;
        return out;
    }
    out.normal = {n[0] / len, n[1] / len, n[2] / len};
    out.area = referencePlaneArea({n[0], n[1], n[2]}, Real(level) * L - n[3]);
    if (out.area == 0) out.flags |= kFlagHole;
    return out;
}

}  // namespace isoplane
