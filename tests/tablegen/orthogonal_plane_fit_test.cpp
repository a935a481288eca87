// SPDX-License-Identifier: BSD-3-Clause
// The orthogonal plane fit with Ceres: exact on planar points, equal to the closed form on every
// r = 4 trilinear surface, and not trapped when the start is a stationary point.
#include <catch2/catch.hpp>

#include <cmath>

#include "tablegen/entry_error.h"
#include "tablegen/enumerate.h"

using namespace isoplane;

namespace {
double dot3(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
}  // namespace

TEST_CASE("points on a plane give back that plane, from a start 40 degrees off") {
    const Vec3 n{{2 / 7.0, 3 / 7.0, 6 / 7.0}};
    const double d = 0.8;
    // two directions in the plane
    const Vec3 u{{3 / 7.0, -2 / 7.0, 0}}, w{{n[1] * u[2] - n[2] * u[1], n[2] * u[0] - n[0] * u[2], n[0] * u[1] - n[1] * u[0]}};
    std::vector<Vec3> points;
    std::vector<double> weights;
    SurfaceMoments moments;
    uint32_t seed = 7;
    for (int i = 0; i < 200; ++i) {
        seed = seed * 1664525u + 1013904223u;
        const double s = (seed >> 8) / double(1 << 24) - 0.5;
        seed = seed * 1664525u + 1013904223u;
        const double t = (seed >> 8) / double(1 << 24) - 0.5;
        const double un = std::sqrt(dot3(u, u));
        Vec3 p;
        for (int k = 0; k < 3; ++k) p[k] = d * n[k] + s * u[k] / un + t * w[k] / un;
        points.push_back(p);
        weights.push_back(1 + (i % 3));
        moments.addPoint(p, weights.back());
    }
    const Vec3 start{{n[0] + 0.6, n[1] - 0.3, n[2]}};
    for (const OrthogonalPlane& fit : {fitOrthogonalPlane(moments, start, n), fitOrthogonalPlanePoints(points, weights, start, n)}) {
        CHECK(fit.converged);
        for (int k = 0; k < 3; ++k) CHECK(fit.normal[k] == Approx(n[k]).margin(1e-7));
        CHECK(fit.d == Approx(d).margin(1e-7));
        CHECK(fit.rms_distance < 1e-7);
    }
}

TEST_CASE("one residual per point and the four moment residuals find the same plane of a cloud") {
    std::vector<Vec3> points;
    std::vector<double> weights;
    SurfaceMoments moments;
    for (int i = 0; i < 50; ++i) {
        const double x = (i % 7) / 6.0, y = (i % 5) / 4.0;
        const Vec3 p{{x, y, 0.3 + 0.2 * x * x - 0.1 * y + 0.05 * std::sin(3.0 * i)}};
        points.push_back(p);
        weights.push_back(0.5 + (i % 4));
        moments.addPoint(p, weights.back());
    }
    const Vec3 start{{0, 0, 1}};
    const OrthogonalPlane a = fitOrthogonalPlane(moments, start, start);
    const OrthogonalPlane b = fitOrthogonalPlanePoints(points, weights, start, start);
    const OrthogonalPlane c = orthogonalPlaneClosedForm(moments, start);
    CHECK(dot3(a.normal, b.normal) == Approx(1).margin(1e-9));
    CHECK(dot3(a.normal, c.normal) == Approx(1).margin(1e-9));
    CHECK(a.d == Approx(b.d).margin(1e-7));
    CHECK(a.rms_distance == Approx(c.rms_distance).epsilon(1e-6));
    CHECK(a.rms_distance > 0.01);
}

TEST_CASE("a start on the covariance's largest axis still reaches the minimum") {
    // A box of points with spreads 1, 0.5 and 0.1 along x, y, z: x is a stationary point of E
    // (the maximum), where the gradient vanishes.
    SurfaceMoments moments;
    for (int i = -2; i <= 2; ++i)
        for (int j = -2; j <= 2; ++j)
            for (int k = -1; k <= 1; k += 2) moments.addPoint({{0.5 * i, 0.25 * j, 0.1 * k}}, 1);
    const OrthogonalPlane fit = fitOrthogonalPlane(moments, {{1, 0, 0}}, {{0, 0, 1}});
    CHECK(fit.normal[2] == Approx(1).margin(1e-7));
    CHECK(fit.rms_distance == Approx(0.1).epsilon(1e-7));
}

TEST_CASE("Ceres reaches the closed-form minimum on every r = 4 trilinear surface") {
    const SchemeEnumeration e = enumerateScheme(Scheme::Exact48, 4, 1);
    int fitted = 0, straddling = 0;
    for (uint64_t i = 0; i < e.entries; ++i) {
        uint8_t t[8];
        double v[8];
        e.entryTuple(i, t);
        int above = 0;
        for (int k = 0; k < 8; ++k) v[k] = t[k], above += t[k] > 1.5;
        straddling += above > 0 && above < 8;
        const TrilinearSurface s = trilinearSurface(v, 1.5, 8, true);
        if (s.area <= 0) continue;
        const OrthogonalPlane a = fitOrthogonalPlane(s.moments, s.vector_area, s.vector_area);
        const OrthogonalPlane c = orthogonalPlaneClosedForm(s.moments, s.vector_area);
        // equal cost; the normals may differ only where the minimum is not unique
        CHECK(a.rms_distance * a.rms_distance <= c.rms_distance * c.rms_distance + 1e-12);
        CHECK(a.converged);
        ++fitted;
    }
    CHECK(fitted == straddling);  // every straddling cell has a surface, no other does
}
