// SPDX-License-Identifier: BSD-3-Clause
// Least-squares fit of f(p) = A x + B y + C z + D to the marked vertices of a cell (paper section
// 4.1), in exact integer arithmetic.
//
// Derivation: with the design matrix X of the marked vertices (rows [x y z 1], entries 0 or 1)
// and G = X^T X, the solution is (A, B, C, D) = adj(G) X^T v / det(G). G depends only on which
// vertices are marked, so the integer operator adj(G) X^T (4x8, zero columns for unmarked
// vertices) and det(G) are computed once per mask (256). A fit is then an integer 4x8
// matrix-vector product: the numerators are exact, and so are the decisions that depend on them
// (a gradient that is exactly zero, a plane exactly through a vertex, an edge or a face). The
// clipping works on the plane scaled by det(G), whose coefficients are exact integers.
// A mask whose G is singular (the marked vertices are fewer than 4 or coplanar) takes Eigen's
// minimum-norm solution and is reported as rank-deficient.
#pragma once

#include <array>
#include <cstdint>

namespace isoplane {

struct PlaneFit {
    std::array<double, 4> coefficients{};  // A, B, C, D
    std::array<double, 4> scaled{};        // det(G) * (A, B, C, D): exact integers when full rank
    double scale = 1;                      // det(G) (1 for rank-deficient masks)
    double residual = 0;                   // sum over marked vertices of (f(p_i) - v_i)^2
    bool rank_deficient = false;           // the marked points do not determine f
};

PlaneFit fitPlane(const uint8_t v[8], uint8_t marked_mask);

// Rank of the 4-column design matrix of a mask (tests and reports).
int fitRank(uint8_t marked_mask);

}  // namespace isoplane
