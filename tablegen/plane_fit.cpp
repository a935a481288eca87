// SPDX-License-Identifier: BSD-3-Clause
// Per-mask exact least-squares operators (derivation in tablegen/plane_fit.h).
#include "tablegen/plane_fit.h"

#include <Eigen/Dense>

namespace isoplane {
namespace {

int64_t det3(const int64_t m[4][4], int skip_row, int skip_col) {
    int rows[3], cols[3];
    for (int i = 0, r = 0, c = 0; i < 4; ++i) {
        if (i != skip_row) rows[r++] = i;
        if (i != skip_col) cols[c++] = i;
    }
    auto at = [&](int r, int c) { return m[rows[r]][cols[c]]; };
    return at(0, 0) * (at(1, 1) * at(2, 2) - at(1, 2) * at(2, 1)) - at(0, 1) * (at(1, 0) * at(2, 2) - at(1, 2) * at(2, 0)) +
           at(0, 2) * (at(1, 0) * at(2, 1) - at(1, 1) * at(2, 0));
}

struct MaskOperators {
    int32_t op[256][4][8];  // adj(G) X^T, per vertex
    int64_t det[256];
    double pinv[256][4][8];  // Eigen pseudo-inverse, for singular masks
    int rank[256];

    MaskOperators() {
        for (int mask = 0; mask < 256; ++mask) {
            int64_t G[4][4] = {};
            for (int i = 0; i < 8; ++i) {
                if (!(mask >> i & 1)) continue;
                const int64_t a[4] = {(i >> 2) & 1, (i >> 1) & 1, i & 1, 1};
                for (int r = 0; r < 4; ++r)
                    for (int c = 0; c < 4; ++c) G[r][c] += a[r] * a[c];
            }
            int64_t adj[4][4];
            for (int r = 0; r < 4; ++r)
                for (int c = 0; c < 4; ++c) adj[c][r] = ((r + c) % 2 ? -1 : 1) * det3(G, r, c);
            det[mask] = 0;
            for (int c = 0; c < 4; ++c) det[mask] += G[0][c] * adj[c][0];
            for (int k = 0; k < 4; ++k)
                for (int i = 0; i < 8; ++i) {
                    op[mask][k][i] = 0;
                    pinv[mask][k][i] = 0;
                    if (!(mask >> i & 1)) continue;
                    const int64_t a[4] = {(i >> 2) & 1, (i >> 1) & 1, i & 1, 1};
                    int64_t sum = 0;
                    for (int c = 0; c < 4; ++c) sum += adj[k][c] * a[c];
                    op[mask][k][i] = int32_t(sum);
                }
            const int rows = __builtin_popcount(unsigned(mask));
            rank[mask] = 0;
            if (rows == 0) continue;
            Eigen::MatrixXd design(rows, 4);
            int vertex_of_row[8];
            for (int i = 0, row = 0; i < 8; ++i) {
                if (!(mask >> i & 1)) continue;
                design.row(row) << double((i >> 2) & 1), double((i >> 1) & 1), double(i & 1), 1.0;
                vertex_of_row[row++] = i;
            }
            Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(design);
            cod.setThreshold(1e-10);
            rank[mask] = int(cod.rank());
            const Eigen::MatrixXd p = cod.pseudoInverse();
            for (int k = 0; k < 4; ++k)
                for (int row = 0; row < rows; ++row) pinv[mask][k][vertex_of_row[row]] = p(k, row);
        }
    }
};

const MaskOperators& operators() {
    static const MaskOperators instance;
    return instance;
}

}  // namespace

PlaneFit fitPlane(const uint8_t v[8], uint8_t mask) {
    const MaskOperators& ops = operators();
    PlaneFit fit;
    const int64_t det = ops.det[mask];
    if (det != 0) {
        // |adj(G)| <= 3! 8^3 (3x3 minors of entries <= 8), so |op| <= 4 * 3072 and, with v < 16, a sum of
        // eight products stays below 2^21: 32 bits are exact.
        int32_t num[4];
        for (int k = 0; k < 4; ++k) {
            int32_t sum = 0;
            for (int i = 0; i < 8; ++i) sum += ops.op[mask][k][i] * int32_t(v[i]);
            num[k] = sum;
            fit.scaled[k] = double(sum);
            fit.coefficients[k] = double(sum) / double(det);
        }
        fit.scale = double(det);
        int64_t squared = 0;  // sum of (det * residual_i)^2, exact
        for (int i = 0; i < 8; ++i) {
            if (!(mask >> i & 1)) continue;
            const int64_t e = int64_t(num[0]) * ((i >> 2) & 1) + int64_t(num[1]) * ((i >> 1) & 1) + int64_t(num[2]) * (i & 1) +
                              num[3] - det * v[i];
            squared += e * e;
        }
        fit.residual = double(squared) / (double(det) * double(det));
        return fit;
    }
    fit.rank_deficient = true;
    for (int k = 0; k < 4; ++k) {
        double sum = 0;
        for (int i = 0; i < 8; ++i) sum += ops.pinv[mask][k][i] * double(v[i]);
        fit.coefficients[k] = sum;
        fit.scaled[k] = sum;
    }
    const auto& c = fit.coefficients;
    for (int i = 0; i < 8; ++i) {
        if (!(mask >> i & 1)) continue;
        const double e = c[0] * ((i >> 2) & 1) + c[1] * ((i >> 1) & 1) + c[2] * (i & 1) + c[3] - v[i];
        fit.residual += e * e;
    }
    return fit;
}

int fitRank(uint8_t mask) { return operators().rank[mask]; }

}  // namespace isoplane
