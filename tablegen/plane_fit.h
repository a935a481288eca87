// Least-squares fit of f(p) = A x + B y + C z + D to the marked vertices of a cell (paper section
// 4.1). The design matrix depends only on which vertices are marked, so the solution operator
// (the 4x8 pseudo-inverse, zero columns for unmarked vertices) is computed once per mask with
// Eigen's complete orthogonal decomposition, and a fit is then a 4x8 matrix-vector product.
#pragma once

#include <array>
#include <cstdint>

namespace isoplane {

struct PlaneFit {
    std::array<double, 4> coefficients{};  // A, B, C, D
    double residual = 0;                   // sum over marked vertices of (f(p_i) - v_i)^2
    bool rank_deficient = false;           // the marked points do not determine f
};

PlaneFit fitPlane(const uint8_t v[8], uint8_t marked_mask);

// Rank of the 4-column design matrix of a mask (tests and reports).
int fitRank(uint8_t marked_mask);

}  // namespace isoplane
