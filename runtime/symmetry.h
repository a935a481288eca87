// SPDX-License-Identifier: BSD-3-Clause
// The 48 symmetries of the unit cube (the hyperoctahedral group B3), as vertex permutations and as
// signed 3x3 permutation matrices. Paper section 4.1: "rotations about the x-, y- and z-axes,
// reflections ... and combinations of these".
//
// A symmetry g maps a point p of the unit cube to q = M p + t with q[k] = p[axis[k]] when
// flip[k] == 0 and 1 - p[axis[k]] when flip[k] == 1, so M[k][axis[k]] = +-1. On vertices it is the
// permutation vertex i -> g(i). Acting on a cell's 8-tuple it moves each value with its vertex:
// (g.v)[g(i)] = v[i]. A linear field f with gradient n becomes f o g^-1, whose gradient is M n
// (M is orthogonal), so a normal found for g.v maps back to v's orientation as M^T n.
#pragma once

#include <array>
#include <cstdint>

namespace isoplane {

constexpr int kSymmetryCount = 48;

struct CubeSymmetry {
    uint8_t axis[3];    // q[k] is taken from p[axis[k]]
    uint8_t flip[3];    // 1: that coordinate is mirrored (q[k] = 1 - p[axis[k]])
    uint8_t vertex[8];  // vertex i maps to vertex[i]
    uint8_t source[8];  // the inverse permutation: (g.v)[k] = v[source[k]]
    int8_t matrix[3][3];

    // (g.v)[g(i)] = v[i]
    void applyToTuple(const uint8_t* v, uint8_t* out) const {
        for (int k = 0; k < 8; ++k) out[k] = v[source[k]];
    }
    // M n
    std::array<double, 3> applyToNormal(const std::array<double, 3>& n) const;
    // M^T n: the normal of g.v carried back to v's orientation
    std::array<double, 3> applyInverseToNormal(const std::array<double, 3>& n) const;
};

// The group, with element 0 the identity. Elements are ordered by (axis permutation, flip mask):
// index = 8 * permutation_index + (flip[0] << 2 | flip[1] << 1 | flip[2]).
const std::array<CubeSymmetry, kSymmetryCount>& cubeSymmetries();

// compose(a, b) is the symmetry "b, then a" (a o b); inverse(a) o a = identity.
int composeSymmetries(int a, int b);
int inverseSymmetry(int a);

// The symmetry mapping vertex j to vertex 0 by mirroring the axes where j has a 1 bit; with the
// ordering above it is element j itself (identity permutation, flip mask j), mapping i -> i ^ j.
inline int mirrorToOrigin(int j) { return j; }

}  // namespace isoplane
