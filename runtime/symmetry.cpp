// SPDX-License-Identifier: BSD-3-Clause
// The cube's symmetry group, built once from its definition (runtime/symmetry.h) and checked by
// tests/runtime/symmetry_test.cpp against the group axioms.
#include "runtime/symmetry.h"

namespace isoplane {
namespace {

constexpr uint8_t kPermutations[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                         {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};

struct Group {
    std::array<CubeSymmetry, kSymmetryCount> elements;
    int compose[kSymmetryCount][kSymmetryCount];
    int inverse[kSymmetryCount];

    Group() {
        for (int p = 0; p < 6; ++p) {
            for (int mask = 0; mask < 8; ++mask) {
                CubeSymmetry& g = elements[8 * p + mask];
                for (int k = 0; k < 3; ++k) {
                    g.axis[k] = kPermutations[p][k];
                    g.flip[k] = uint8_t((mask >> (2 - k)) & 1);
                    for (int c = 0; c < 3; ++c) g.matrix[k][c] = 0;
                    g.matrix[k][g.axis[k]] = g.flip[k] ? -1 : 1;
                }
                for (int i = 0; i < 8; ++i) {
                    const int p_in[3] = {(i >> 2) & 1, (i >> 1) & 1, i & 1};
                    int q[3];
                    for (int k = 0; k < 3; ++k) q[k] = p_in[g.axis[k]] ^ g.flip[k];
                    g.vertex[i] = uint8_t(4 * q[0] + 2 * q[1] + q[2]);
                }
                for (int i = 0; i < 8; ++i) g.source[g.vertex[i]] = uint8_t(i);
            }
        }
        for (int a = 0; a < kSymmetryCount; ++a) {
            for (int b = 0; b < kSymmetryCount; ++b) {
                // a o b as a vertex permutation identifies the element uniquely (the cube's
                // symmetries act faithfully on its vertices).
                uint8_t perm[8];
                for (int i = 0; i < 8; ++i) perm[i] = elements[a].vertex[elements[b].vertex[i]];
                compose[a][b] = find(perm);
            }
        }
        for (int a = 0; a < kSymmetryCount; ++a) {
            for (int b = 0; b < kSymmetryCount; ++b) {
                if (compose[b][a] == 0) inverse[a] = b;
            }
        }
    }

    int find(const uint8_t* perm) const {
        for (int g = 0; g < kSymmetryCount; ++g) {
            bool same = true;
            for (int i = 0; i < 8 && same; ++i) same = elements[g].vertex[i] == perm[i];
            if (same) return g;
        }
        return -1;
    }
};

const Group& group() {
    static const Group instance;
    return instance;
}

}  // namespace

std::array<double, 3> CubeSymmetry::applyToNormal(const std::array<double, 3>& n) const {
    std::array<double, 3> out{};
    for (int k = 0; k < 3; ++k) out[k] = matrix[k][axis[k]] * n[axis[k]];
    return out;
}

std::array<double, 3> CubeSymmetry::applyInverseToNormal(const std::array<double, 3>& n) const {
    std::array<double, 3> out{};
    for (int k = 0; k < 3; ++k) out[axis[k]] = matrix[k][axis[k]] * n[k];
    return out;
}

const std::array<CubeSymmetry, kSymmetryCount>& cubeSymmetries() { return group().elements; }
int composeSymmetries(int a, int b) { return group().compose[a][b]; }
int inverseSymmetry(int a) { return group().inverse[a]; }

}  // namespace isoplane
