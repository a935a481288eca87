// SPDX-License-Identifier: BSD-3-Clause
// How the cube's symmetries carry normals (runtime/symmetry.h): applyToNormal is the matrix M
// times n and applyInverseToNormal its transpose, written out here as products with the matrix
// entries; the inverse's forward map equals the element's inverse map; and a tuple's gradient is
// carried as its vertices are (the gradient of g.v is M applied to v's gradient).
#include <catch2/catch.hpp>

#include <array>
#include <random>

#include "runtime/symmetry.h"

using namespace isoplane;

namespace {

std::array<double, 3> product(const CubeSymmetry& g, const std::array<double, 3>& n, bool transpose) {
    std::array<double, 3> out{};
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) out[r] += (transpose ? g.matrix[c][r] : g.matrix[r][c]) * n[c];
    return out;
}

// The least-squares gradient of a tuple (vertex i at ((i >> 2) & 1, (i >> 1) & 1, i & 1)).
std::array<double, 3> gradient(const uint8_t v[8]) {
    std::array<double, 3> g{};
    for (int i = 0; i < 8; ++i)
        for (int k = 0; k < 3; ++k) g[k] += (((i >> (2 - k)) & 1) ? 0.25 : -0.25) * v[i];
    return g;
}

}  // namespace

TEST_CASE("symmetry normals: forward is M n, inverse is M^T n, for every element", "[symmetry]") {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> coord(-1, 1);
    const auto& group = cubeSymmetries();
    for (int a = 0; a < kSymmetryCount; ++a)
        for (int trial = 0; trial < 20; ++trial) {
            const std::array<double, 3> n{coord(rng), coord(rng), coord(rng)};
            INFO("element " << a);
            CHECK(group[a].applyToNormal(n) == product(group[a], n, false));
            CHECK(group[a].applyInverseToNormal(n) == product(group[a], n, true));
            CHECK(group[inverseSymmetry(a)].applyToNormal(n) == group[a].applyInverseToNormal(n));
        }
}

TEST_CASE("symmetry normals: a tuple's gradient turns with its vertices", "[symmetry]") {
    std::mt19937 rng(9);
    std::uniform_int_distribution<int> value(0, 9);
    const auto& group = cubeSymmetries();
    for (int trial = 0; trial < 50; ++trial) {
        uint8_t v[8], w[8];
        for (uint8_t& x : v) x = uint8_t(value(rng));
        for (int a = 0; a < kSymmetryCount; ++a) {
            group[a].applyToTuple(v, w);
            INFO("element " << a);
            const std::array<double, 3> gv = gradient(v), gw = gradient(w);
            // Both directions agree: w's gradient carried back is v's.
            const std::array<double, 3> back = group[a].applyInverseToNormal(gw), forward = group[a].applyToNormal(gv);
            bool ok_forward = true, ok_back = true;
            for (int k = 0; k < 3; ++k) ok_forward &= forward[k] == gw[k], ok_back &= back[k] == gv[k];
            CHECK(ok_forward == ok_back);
            CHECK(ok_back);
        }
    }
}
