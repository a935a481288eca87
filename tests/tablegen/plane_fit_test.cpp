// SPDX-License-Identifier: BSD-3-Clause
// Exact least-squares fits: closed forms, masks and rank.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <random>

#include "tablegen/plane_fit.h"

using namespace isoplane;

TEST_CASE("all-voxels fit of linear data is exact with zero residual") {
    uint8_t v[8];
    for (int i = 0; i < 8; ++i) v[i] = uint8_t(1 + 2 * ((i >> 2) & 1) + 3 * ((i >> 1) & 1) + ((i & 1)));
    const PlaneFit f = fitPlane(v, 0xFF);
    CHECK(f.coefficients[0] == 2.0);
    CHECK(f.coefficients[1] == 3.0);
    CHECK(f.coefficients[2] == 1.0);
    CHECK(f.coefficients[3] == 1.0);
    CHECK(f.residual == 0.0);
    CHECK_FALSE(f.rank_deficient);
}

TEST_CASE("all-voxels gradient is the difference of face means") {
    std::mt19937 rng(4);
    for (int k = 0; k < 1000; ++k) {
        uint8_t v[8];
        for (auto& x : v) x = uint8_t(rng() % 10);
        const PlaneFit f = fitPlane(v, 0xFF);
        double hi = 0, lo = 0;
        for (int i = 0; i < 8; ++i) ((i >> 2) & 1 ? hi : lo) += v[i] / 4.0;
        REQUIRE(f.coefficients[0] == Approx(hi - lo).margin(1e-15));
    }
}

TEST_CASE("every mask's fit matches an Eigen least-squares solve") {
    std::mt19937 rng(8);
    for (int mask = 1; mask < 256; ++mask) {
        if (fitRank(uint8_t(mask)) < 4) continue;
        uint8_t v[8];
        for (auto& x : v) x = uint8_t(rng() % 10);
        const PlaneFit f = fitPlane(v, uint8_t(mask));
        const int rows = __builtin_popcount(unsigned(mask));
        Eigen::MatrixXd X(rows, 4);
        Eigen::VectorXd b(rows);
        for (int i = 0, row = 0; i < 8; ++i) {
            if (!(mask >> i & 1)) continue;
            X.row(row) << double((i >> 2) & 1), double((i >> 1) & 1), double(i & 1), 1.0;
            b[row++] = v[i];
        }
        const Eigen::Vector4d x = X.colPivHouseholderQr().solve(b);
        for (int k = 0; k < 4; ++k) REQUIRE(f.coefficients[k] == Approx(x[k]).margin(1e-12));
        REQUIRE(f.residual == Approx((X * x - b).squaredNorm()).margin(1e-12));
        for (int k = 0; k < 4; ++k) REQUIRE(f.scaled[k] == std::round(f.scaled[k]));  // exact integers
    }
}

TEST_CASE("coplanar and too-small masks are rank-deficient") {
    CHECK(fitRank(0x0F) == 3);  // face x = 0: vertices 0..3
    CHECK(fitRank(0x55) == 3);  // face z = 0: vertices 0, 2, 4, 6
    CHECK(fitRank(0x99) == 3);  // the diagonal plane through 0, 3, 4, 7
    CHECK(fitRank(0x07) == 3);  // three points
    CHECK(fitRank(0x17) == 4);  // tetrahedron 0, 1, 2, 4
    const uint8_t v[8] = {0, 1, 2, 3, 0, 0, 0, 0};
    CHECK(fitPlane(v, 0x0F).rank_deficient);
}
