// SPDX-License-Identifier: BSD-3-Clause
// The trilinear isosurface by subdivision: exact on planar data, convergent, and checked against
// two references computed another way (a 2D quadrature of a graph surface, the divergence
// theorem on the cell's faces).
#include <catch2/catch.hpp>

#include <cmath>

#include "tablegen/entry.h"
#include "tablegen/entry_error.h"
#include "tablegen/plane_clip.h"
#include "tablegen/vector_area_entry.h"

using namespace isoplane;

namespace {

double norm3(const Vec3& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

double trilinear(const double v[8], double x, double y, double z) {
    double sum = 0;
    for (int i = 0; i < 8; ++i) {
        const double wx = i >> 2 & 1 ? x : 1 - x, wy = i >> 1 & 1 ? y : 1 - y, wz = i & 1 ? z : 1 - z;
        sum += v[i] * wx * wy * wz;
    }
    return sum;
}

// Area of {t > level} on the face where `axis` equals `side`: along each of n rows the bilinear
// restriction is linear in the free coordinate, so each row's measure is exact.
double faceAreaAbove(const double v[8], double level, int axis, int side, int n) {
    double total = 0;
    for (int k = 0; k < n; ++k) {
        const double u = (k + 0.5) / n;
        double p0[3], p1[3];
        const int a = (axis + 1) % 3, b = (axis + 2) % 3;
        p0[axis] = p1[axis] = side;
        p0[a] = p1[a] = u;
        p0[b] = 0, p1[b] = 1;
        const double f0 = trilinear(v, p0[0], p0[1], p0[2]) - level, f1 = trilinear(v, p1[0], p1[1], p1[2]) - level;
        if (f0 > 0 && f1 > 0) total += 1;
        else if (f0 > 0 || f1 > 0) total += (f0 > 0 ? f0 : f1) / std::fabs(f1 - f0);
    }
    return total / n;
}

}  // namespace

TEST_CASE("on planar data the trilinear surface is the table's plane, and all-voxels makes no error") {
    const int r = 8;
    int checked = 0;
    for (double level : {3.5, 2.25})
        for (int a = -3; a <= 3; ++a)
            for (int b = -3; b <= 3; ++b)
                for (int c = -3; c <= 3; ++c) {
                    // d puts the smallest vertex value at 0 .. the room left
                    const int lo = std::min(0, a) + std::min(0, b) + std::min(0, c);
                    const int hi = std::max(0, a) + std::max(0, b) + std::max(0, c);
                    if (hi - lo > r - 1) continue;
                    for (int d = -lo; d + hi <= r - 1; ++d) {
                        uint8_t t[8];
                        double v[8];
                        for (int i = 0; i < 8; ++i)
                            v[i] = t[i] = uint8_t(a * (i >> 2 & 1) + b * (i >> 1 & 1) + c * (i & 1) + d);
                        const TrilinearSurface s = trilinearSurface(v, level, 16, false);
                        const double expected = clippedPlaneArea({{double(a), double(b), double(c)}}, level - d);
                        CHECK(s.area == Approx(expected).margin(1e-9));
                        if (expected > 1e-6) {
                            CHECK(norm3(s.vector_area) == Approx(s.area).epsilon(1e-9));
                            const double g = std::sqrt(double(a * a + b * b + c * c));
                            CHECK(s.vector_area[0] / s.area == Approx(a / g).margin(1e-9));
                            CHECK(s.vector_area[1] / s.area == Approx(b / g).margin(1e-9));
                            CHECK(s.vector_area[2] / s.area == Approx(c / g).margin(1e-9));
                        }
                        const EntryValue e = computeEntry(t, r, level, Method::AllVoxels);
                        float row[kEntryErrorColumns];
                        entryErrorRow(t, level, e.plane, e.flags, 16, true, row);
                        CHECK(std::fabs(row[kColAreaError]) < 1e-5);
                        CHECK(row[kColNonlinearity] < 1e-9);
                        CHECK(row[kColVectorAreaError] < 1e-5);
                        if (!(e.flags & (kFlagEmpty | kFlagHole)) && expected > 1e-6) {
                            CHECK(row[kColAngleError] >= 0);
                            CHECK(row[kColAngleError] < 1e-3);
                            // the orthogonal fit of a plane is that plane
                            CHECK(row[kColFitRmsDistance] < 1e-6);
                            CHECK(row[kColFitAngle] < 1e-3);
                            CHECK(std::fabs(row[kColFitAreaError]) < 1e-5);
                            ++checked;
                        }
                    }
                }
    CHECK(checked > 500);
}

TEST_CASE("the subdivision converges at second order on smooth curved surfaces") {
    const double cases[][8] = {{0, 0, 0, 0, 0, 0, 0, 7}, {0, 1, 2, 4, 1, 3, 5, 7}, {7, 2, 3, 0, 5, 1, 0, 0}};
    for (const auto& v : cases) {
        const double a16 = trilinearSurface(v, 3.5, 16, false).area;
        const double a64 = trilinearSurface(v, 3.5, 64, false).area;
        const double a256 = trilinearSurface(v, 3.5, 256, false).area;
        CHECK(std::fabs(a16 - a64) / a64 < 5e-3);  // about 0.3 % at s = 16 on these
        // O(h^2): a four times finer step shrinks the difference about sixteen times
        CHECK(std::fabs(a64 - a256) < std::fabs(a16 - a64) / 8);
        const Vec3 n16 = trilinearSurface(v, 3.5, 16, false).vector_area;
        const Vec3 n64 = trilinearSurface(v, 3.5, 64, false).vector_area;
        for (int k = 0; k < 3; ++k) CHECK(std::fabs(n16[k] - n64[k]) < 2e-3);
    }
}

TEST_CASE("the area of t = 7xyz = 3.5 matches a quadrature of the graph z = 1/(2xy)") {
    const double v[8] = {0, 0, 0, 0, 0, 0, 0, 7};
    // area = ∫∫_{xy >= 1/2} sqrt(1 + (z/x)^2 + (z/y)^2) dy dx; x in [1/2, 1], y in [1/(2x), 1]
    const int n = 2000;
    double reference = 0;
    for (int i = 0; i < n; ++i) {
        const double x = 0.5 + 0.5 * (i + 0.5) / n, y0 = 0.5 / x, hy = (1 - y0) / n;
        for (int j = 0; j < n; ++j) {
            const double y = y0 + (j + 0.5) * hy, z = 0.5 / (x * y);
            reference += std::sqrt(1 + z * z / (x * x) + z * z / (y * y)) * hy * (0.5 / n);
        }
    }
    const TrilinearSurface s = trilinearSurface(v, 3.5, 128, false);
    CHECK(s.area == Approx(reference).epsilon(2e-4));
    // by symmetry the average normal is along (1, 1, 1)
    CHECK(s.vector_area[0] == Approx(s.vector_area[1]).epsilon(1e-9));
    CHECK(s.vector_area[0] == Approx(s.vector_area[2]).epsilon(1e-9));
    CHECK(s.vector_area[0] > 0);
}

TEST_CASE("the vector area equals the faces' areas above the level (divergence theorem)") {
    // ∮ over the boundary of U = {t > level} of the outward normal is 0, so ∫_S n dA =
    // Σ_faces ν_face · area(face ∩ U); covers the octree pruning (nothing may be skipped).
    uint32_t seed = 12345;
    for (int trial = 0; trial < 40; ++trial) {
        double v[8];
        for (double& x : v) {
            seed = seed * 1664525u + 1013904223u;
            x = double(seed >> 24 & 7);
        }
        if (trial == 0) {
            const double checker[8] = {7, 0, 0, 7, 0, 7, 7, 0};  // every face ambiguous
            std::copy(checker, checker + 8, v);
        }
        const double level = 3.5;
        const TrilinearSurface s = trilinearSurface(v, level, 64, false);
        for (int axis = 0; axis < 3; ++axis) {
            const double expected = faceAreaAbove(v, level, axis, 1, 20000) - faceAreaAbove(v, level, axis, 0, 20000);
            CHECK(s.vector_area[axis] == Approx(expected).margin(2e-3));
        }
    }
}

TEST_CASE("a curved entry has a positive area error and a tilted entry a positive angle error") {
    const uint8_t corner[8] = {0, 0, 0, 0, 0, 0, 0, 7};
    const EntryValue e = computeEntry(corner, 8, 3.5, Method::AllVoxels);
    float row[kEntryErrorColumns];
    entryErrorRow(corner, 3.5, e.plane, e.flags, 32, true, row);
    CHECK(std::fabs(row[kColAreaError]) > 0.05);
    CHECK(row[kColAngleError] < 1e-3);  // symmetric about (1, 1, 1): both normals lie on it
    CHECK(row[kColFitRmsDistance] > 0.01);
    CHECK(row[kColTrilinearVector] < row[kColTrilinearArea]);
    CHECK(row[kColNonlinearity] > 1);

    const uint8_t tilted[8] = {0, 0, 0, 0, 0, 1, 3, 7};
    const EntryValue t = computeEntry(tilted, 8, 3.5, Method::AllVoxels);
    entryErrorRow(tilted, 3.5, t.plane, t.flags, 32, true, row);
    CHECK(row[kColAngleError] > 0.02);
    CHECK(row[kColVectorAreaError] > 0.01);
}

TEST_CASE("bad subdivisions are refused") {
    const double v[8] = {0, 0, 0, 0, 0, 0, 0, 7};
    CHECK_THROWS_AS(trilinearSurface(v, 3.5, 0, false), Error);
}

TEST_CASE("the vector-area method's closed form is the limit of the subdivided surface") {
    uint32_t seed = 777;
    for (int trial = 0; trial < 60; ++trial) {
        double v[8];
        for (double& x : v) {
            seed = seed * 1664525u + 1013904223u;
            x = double(seed >> 24 & 7);
        }
        const std::array<double, 3> exact = trilinearVectorArea(v, 3.5);
        const Vec3 s32 = trilinearSurface(v, 3.5, 32, false).vector_area;
        const Vec3 s128 = trilinearSurface(v, 3.5, 128, false).vector_area;
        for (int k = 0; k < 3; ++k) {
            CHECK(std::fabs(s128[k] - exact[k]) < 2e-4);
            // second order: the error at s = 128 is about 1/16 of the error at s = 32 (at least
            // 1/4 on every tuple; below 1e-6 the subdivision's own rounding takes over)
            CHECK(std::fabs(s128[k] - exact[k]) <= std::fabs(s32[k] - exact[k]) / 4 + 1e-6);
        }
    }
}
