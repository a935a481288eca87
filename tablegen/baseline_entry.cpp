// SPDX-License-Identifier: BSD-3-Clause
// Baseline entry computation (tablegen/baseline_entry.h).
#include "tablegen/baseline_entry.h"

#include <Eigen/Dense>
#include <cmath>
#include <vector>

namespace isoplane {
namespace {

using V3 = Eigen::Vector3d;

std::vector<V3> clipAgainst(const std::vector<V3>& poly, int axis, double bound, bool keep_below) {
    std::vector<V3> out;
    for (size_t i = 0; i < poly.size(); ++i) {
        const V3& a = poly[i];
        const V3& b = poly[(i + 1) % poly.size()];
        const double da = keep_below ? a[axis] - bound : bound - a[axis];
        const double db = keep_below ? b[axis] - bound : bound - b[axis];
        if (da <= 0) out.push_back(a);
        if ((da < 0 && db > 0) || (da > 0 && db < 0)) out.push_back(a + (b - a) * (da / (da - db)));
    }
    return out;
}

double genericClipArea(const V3& n, double c) {
    const double len = n.norm();
    if (len == 0) return 0;
    const V3 unit = n / len;
    const V3 centre = unit * (c / len);
    V3 e1 = unit.cross(std::fabs(unit[0]) < 0.9 ? V3(1, 0, 0) : V3(0, 1, 0)).normalized();
    V3 e2 = unit.cross(e1);
    const double big = 4.0;
    std::vector<V3> poly = {centre + big * (e1 + e2), centre + big * (-e1 + e2), centre + big * (-e1 - e2),
                            centre + big * (e1 - e2)};
    for (int axis = 0; axis < 3 && poly.size() >= 3; ++axis) {
        poly = clipAgainst(poly, axis, 1.0, true);
        if (poly.size() >= 3) poly = clipAgainst(poly, axis, 0.0, false);
    }
    if (poly.size() < 3) return 0;
    V3 sum(0, 0, 0);
    for (size_t i = 0; i < poly.size(); ++i) sum += poly[i].cross(poly[(i + 1) % poly.size()]);
    return std::fabs(sum.dot(unit)) / 2;
}

}  // namespace

EntryValue baselineEntry(const uint8_t v[8], int r, double level, Method method) {
    EntryValue out;
    bool above = false, below = false;
    for (int i = 0; i < 8; ++i) (v[i] > level ? above : below) = true;
    if (!(above && below)) {
        out.flags = kFlagEmpty;
        return out;
    }
    const uint8_t mask = markedVertices(v, r, level, method);
    const int rows = __builtin_popcount(mask);
    Eigen::MatrixXd design(rows, 4);
    Eigen::VectorXd values(rows);
    for (int i = 0, row = 0; i < 8; ++i) {
        if (!(mask >> i & 1)) continue;
        design.row(row) << double((i >> 2) & 1), double((i >> 1) & 1), double(i & 1), 1.0;
        values[row++] = v[i];
    }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(design);
    const Eigen::Vector4d x = qr.solve(values);
    out.residual = float((design * x - values).squaredNorm());
    if (qr.rank() < 4) out.flags |= kFlagAmbiguous;
    const V3 gradient = x.head<3>();
    if (gradient.norm() < 1e-9) {
        out.flags |= kFlagAmbiguous;
        return out;
    }
    const V3 unit = gradient.normalized();
    const double area = genericClipArea(gradient, level - x[3]);
    for (int k = 0; k < 3; ++k) out.plane.normal[k] = float(unit[k]);
    out.plane.area = float(area);
    if (area < 1e-12) out.flags |= kFlagHole, out.plane.area = 0;
    return out;
}

}  // namespace isoplane
