// SPDX-License-Identifier: BSD-3-Clause
// The cube's symmetry group against its definition and the group axioms.
#include <catch2/catch.hpp>

#include <set>

#include "runtime/symmetry.h"

using namespace isoplane;

TEST_CASE("the 48 symmetries are distinct vertex permutations that keep edges edges") {
    const auto& group = cubeSymmetries();
    std::set<std::vector<int>> seen;
    for (const CubeSymmetry& g : group) {
        std::vector<int> perm(g.vertex, g.vertex + 8);
        seen.insert(perm);
        for (int i = 0; i < 8; ++i) {
            CHECK(g.source[g.vertex[i]] == i);
            for (int bit = 1; bit < 8; bit <<= 1) {
                const int d = g.vertex[i] ^ g.vertex[i ^ bit];
                CHECK((d == 1 || d == 2 || d == 4));
            }
        }
    }
    CHECK(seen.size() == 48);
}

TEST_CASE("element 0 is the identity and element j mirrors vertex j to the origin") {
    for (int i = 0; i < 8; ++i) CHECK(cubeSymmetries()[0].vertex[i] == i);
    for (int j = 0; j < 8; ++j) {
        CHECK(cubeSymmetries()[mirrorToOrigin(j)].vertex[j] == 0);
        for (int i = 0; i < 8; ++i) CHECK(cubeSymmetries()[j].vertex[i] == (i ^ j));
    }
}

TEST_CASE("the matrix and the vertex permutation describe the same map") {
    for (const CubeSymmetry& g : cubeSymmetries()) {
        int det = 0;
        for (int i = 0; i < 8; ++i) {
            const int p[3] = {(i >> 2) & 1, (i >> 1) & 1, i & 1};
            int q[3];
            for (int k = 0; k < 3; ++k) {
                q[k] = g.flip[k];  // translation t
                for (int c = 0; c < 3; ++c) q[k] += g.matrix[k][c] * p[c];
            }
            CHECK(g.vertex[i] == 4 * q[0] + 2 * q[1] + q[2]);
        }
        const auto& m = g.matrix;
        det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
              m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
        CHECK((det == 1 || det == -1));
    }
}

TEST_CASE("composition and inverse follow the group axioms and match matrix products") {
    const auto& group = cubeSymmetries();
    for (int a = 0; a < 48; ++a) {
        CHECK(composeSymmetries(inverseSymmetry(a), a) == 0);
        CHECK(composeSymmetries(a, inverseSymmetry(a)) == 0);
        for (int b = 0; b < 48; ++b) {
            const int ab = composeSymmetries(a, b);
            REQUIRE(ab >= 0);
            for (int i = 0; i < 8; ++i) CHECK(group[ab].vertex[i] == group[a].vertex[group[b].vertex[i]]);
            const std::array<double, 3> n{0.3, -0.5, 0.81};
            const auto lhs = group[ab].applyToNormal(n);
            const auto rhs = group[a].applyToNormal(group[b].applyToNormal(n));
            for (int k = 0; k < 3; ++k) CHECK(lhs[k] == rhs[k]);
        }
        const std::array<double, 3> n{0.3, -0.5, 0.81};
        const auto back = group[a].applyInverseToNormal(group[a].applyToNormal(n));
        for (int k = 0; k < 3; ++k) CHECK(back[k] == n[k]);
    }
}

TEST_CASE("a symmetry moves the gradient of a linear field by M") {
    // f(p) = n . p + d sampled at the vertices; g.v samples f o g^-1, whose gradient is M n.
    const std::array<double, 3> n{2, -3, 5};
    for (const CubeSymmetry& g : cubeSymmetries()) {
        uint8_t v[8], w[8];
        for (int i = 0; i < 8; ++i) v[i] = uint8_t(10 + 2 * ((i >> 2) & 1) - 3 * ((i >> 1) & 1) + 5 * (i & 1));
        g.applyToTuple(v, w);
        const auto m = g.applyToNormal(n);
        // Finite differences of w along each axis from vertex 0.
        CHECK(w[4] - w[0] == Approx(m[0]));
        CHECK(w[2] - w[0] == Approx(m[1]));
        CHECK(w[1] - w[0] == Approx(m[2]));
    }
}
