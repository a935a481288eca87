// SPDX-License-Identifier: BSD-3-Clause
// A fragment's shape (render/coverage.h: makeFragmentShape, crossingCentroid, fragmentShapeAt)
// bit for bit against the plain form of its contract: the edge crossings found by testing all 24
// (vertex, axis) pairs in order, and the bounding box of the corners and the planes' crossings of
// all 12 edges, one coordinate at a time. The renderer's images depend on every bit of a shape, so
// a faster form must give the same shapes; here over random tuples, normals, offsets and views of
// every sign pattern, with edge cases (normals along an axis, offsets at a corner's distance).
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <random>

#include "common/simd.h"
#include "render/camera/camera.h"
#include "render/camera/projection_table.h"
#include "render/coverage.h"
#include "tests/render/coverage_views.h"

using namespace isoplane;

namespace {

bool plainCentroid(const uint8_t q[8], double level, double c[3]) {
    c[0] = c[1] = c[2] = 0;
    int crossings = 0;
    for (int i = 0; i < 8; ++i)
        for (int axis = 0; axis < 3; ++axis) {
            const int bit = 4 >> axis;
            if (i & bit) continue;
            const int j = i | bit;
            if ((q[i] > level) == (q[j] > level)) continue;
            const double t = (level - q[i]) / (double(q[j]) - double(q[i]));
            c[0] += (i >> 2) & 1, c[1] += (i >> 1) & 1, c[2] += i & 1;
            c[axis] += t;
            ++crossings;
        }
    if (crossings == 0) return false;
    for (int k = 0; k < 3; ++k) c[k] /= crossings;
    return true;
}

bool plainShape(const CoverageView& view, const float nf[3], double rho, FragmentShape* out) {
    const double n[3] = {nf[0], nf[1], nf[2]};
    double ne = 0, na = 0, nb = 0;
    for (int k = 0; k < 3; ++k) ne += n[k] * view.e[k], na += n[k] * view.a[k], nb += n[k] * view.b[k];
    const double eps = view.dilation, Q = view.fixed_scale;
    auto fixed = [](double x) { return int16_t(simd::roundToInt32(std::clamp(x, -32767.0, 32767.0))); };
    std::memset(out, 0, sizeof *out);
    for (int k = 0; k < 3; ++k) {
        out->normal[k] = nf[k];
        const double g = (ne * view.a[k] - na * view.e[k]) * Q, h = (ne * view.b[k] - nb * view.e[k]) * Q;
        out->slab_g[k] = fixed(g), out->slab_h[k] = fixed(h);
        out->slab_g8[k] = fixed(g / 8), out->slab_h8[k] = fixed(h / 8);
    }
    out->slab_eps = float(eps * ne);
    out->slab_width = fixed((1 + 2 * eps) * ne * Q);
    out->rho = float(rho);
    double box[4] = {HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL};
    auto add = [&](double su, double sv) {
        box[0] = std::min(box[0], su), box[1] = std::max(box[1], su);
        box[2] = std::min(box[2], sv), box[3] = std::max(box[3], sv);
    };
    const double r_lo = rho - kPlaneShift, r_hi = rho + kPlaneShift;
    double dist[8];
    for (int i = 0; i < 8; ++i) {
        const std::array<double, 3>& x = view.corner[i];
        dist[i] = n[0] * x[0] + n[1] * x[1] + n[2] * x[2];
        if (dist[i] >= r_lo && dist[i] <= r_hi) add(view.corner_screen[i][0], view.corner_screen[i][1]);
    }
    for (int i = 0; i < 8; ++i)
        for (int bit : {1, 2, 4}) {
            if (i & bit) continue;
            const int j = i | bit;
            const double da = dist[i], db = dist[j];
            if ((da < r_lo && db < r_lo) || (da > r_hi && db > r_hi) || da == db) continue;
            const double inv = 1 / (db - da);
            const double du = view.corner_screen[j][0] - view.corner_screen[i][0];
            const double dv = view.corner_screen[j][1] - view.corner_screen[i][1];
            for (const double r : {r_lo, r_hi}) {
                const double t = (r - da) * inv;
                if (!(t >= 0 && t <= 1)) continue;
                add(view.corner_screen[i][0] + t * du, view.corner_screen[i][1] + t * dv);
            }
        }
    if (!(box[0] <= box[1])) return false;
    for (int k = 0; k < 4; ++k) {
        const double units = (k % 2 == 0 ? std::floor(box[k] * 256) : std::ceil(box[k] * 256));
        out->bbox[k] = int16_t(std::clamp(units, -32768.0, 32767.0));
    }
    return true;
}

bool sameShape(const FragmentShape& a, const FragmentShape& b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_CASE("crossingCentroid sums every tuple's edge crossings as the plain scan does, bit for bit") {
    std::mt19937 rng(24);
    std::uniform_int_distribution<int> sample(0, 7);
    int compared = 0, without = 0;
    for (const double level : {3.5, 2.0, 4.25, 0.5}) {
        for (int trial = 0; trial < 20000; ++trial) {
            uint8_t q[8];
            for (uint8_t& v : q) v = uint8_t(sample(rng));
            double got[3] = {9, 9, 9}, want[3];
            const bool has = crossingCentroid(q, level, got), plain = plainCentroid(q, level, want);
            REQUIRE(has == plain);
            without += !has;
            if (!has) continue;
            REQUIRE(std::memcmp(got, want, sizeof got) == 0);
            double rho = 0;
            const float n[3] = {0.48f, -0.6f, 0.64f};
            REQUIRE(crossingOffset(n, q, level, &rho));
            REQUIRE(rho == n[0] * want[0] + double(n[1]) * want[1] + double(n[2]) * want[2]);
            ++compared;
        }
    }
    CHECK(compared > 50000);
    CHECK(without > 100);  // tuples all on one side are among them
}

TEST_CASE("fragmentShapeAt gives the plain form's shape bit for bit on views of every sign pattern") {
    std::mt19937 rng(2026);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    std::uniform_real_distribution<double> offset(-0.3, 2.0);
    int compared = 0;
    for (const double azimuth : {30.0, 145.0, 210.0, 300.0, 0.0, 90.0})
        for (const double elevation : {20.0, -35.0, 0.0, 89.0})
            for (const std::array<double, 3>& spacing :
                 {std::array<double, 3>{1, 1, 1}, std::array<double, 3>{3.2, 3.2, 1.5}}) {
                const CoverageView view = testCoverageView(azimuth, elevation, spacing, spacing[0] > 1 ? 2.0 : 1.0);
                for (int trial = 0; trial < 600; ++trial) {
                    float n[3] = {unit(rng), unit(rng), unit(rng)};
                    if (trial % 7 == 0) n[trial % 3] = 0, n[(trial + 1) % 3] = 0;  // along an axis
                    const float len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
                    if (!(len > 0.1f)) continue;
                    for (float& x : n) x /= len;
                    double rho = offset(rng);
                    if (trial % 5 == 0) {  // a plane through a corner of the dilated cell
                        const std::array<double, 3>& x = view.corner[size_t(trial % 8)];
                        rho = double(n[0]) * x[0] + double(n[1]) * x[1] + double(n[2]) * x[2] + kPlaneShift;
                    }
                    FragmentShape got, want;
                    std::memset(&got, 0x5a, sizeof got);
                    const bool has = fragmentShapeAt(view, n, rho, &got), plain = plainShape(view, n, rho, &want);
                    REQUIRE(has == plain);
                    if (!has) continue;
                    INFO("view " << azimuth << "," << elevation << " n " << n[0] << " " << n[1] << " " << n[2]
                                 << " rho " << rho);
                    REQUIRE(sameShape(got, want));
                    ++compared;
                }
            }
    CHECK(compared > 15000);
}

TEST_CASE("makeFragmentShape is fragmentShapeAt at the crossings' offset") {
    const CoverageView view = testCoverageView(30, 20, {1, 1, 1}, 1);
    const uint8_t q[8] = {1, 2, 5, 6, 0, 7, 3, 4};
    const float n[3] = {0.267f, 0.535f, 0.802f};
    double c[3], rho = 0;
    REQUIRE(crossingCentroid(q, 3.5, c));
    REQUIRE(crossingOffset(n, q, 3.5, &rho));
    CHECK(rho == offsetAlong(n, c));
    FragmentShape a, b;
    REQUIRE(makeFragmentShape(view, n, q, 3.5, &a));
    REQUIRE(plainShape(view, n, rho, &b));
    CHECK(sameShape(a, b));
    const uint8_t none[8] = {5, 5, 5, 5, 5, 5, 5, 5};
    CHECK_FALSE(makeFragmentShape(view, n, none, 3.5, &a));
}
