// Per-mask least-squares solution operators (tablegen/plane_fit.h).
#include "tablegen/plane_fit.h"

#include <Eigen/Dense>

namespace isoplane {
namespace {

struct MaskOperators {
    double op[256][4][8];  // coefficients = op[mask] * v
    int rank[256];

    MaskOperators() {
        for (int mask = 0; mask < 256; ++mask) {
            int rows = __builtin_popcount(unsigned(mask));
            for (int k = 0; k < 4; ++k)
                for (int i = 0; i < 8; ++i) op[mask][k][i] = 0;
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
            const Eigen::MatrixXd pinv = cod.pseudoInverse();
            for (int k = 0; k < 4; ++k)
                for (int row = 0; row < rows; ++row) op[mask][k][vertex_of_row[row]] = pinv(k, row);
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
    for (int k = 0; k < 4; ++k) {
        double sum = 0;
        for (int i = 0; i < 8; ++i) sum += ops.op[mask][k][i] * double(v[i]);
        fit.coefficients[k] = sum;
    }
    const auto& c = fit.coefficients;
    for (int i = 0; i < 8; ++i) {
        if (!(mask >> i & 1)) continue;
        const double e = c[0] * ((i >> 2) & 1) + c[1] * ((i >> 1) & 1) + c[2] * (i & 1) + c[3] - v[i];
        fit.residual += e * e;
    }
    fit.rank_deficient = ops.rank[mask] < 4;
    return fit;
}

int fitRank(uint8_t mask) { return operators().rank[mask]; }

}  // namespace isoplane
