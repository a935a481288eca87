// SPDX-License-Identifier: BSD-3-Clause
// computeEntry: paper section 4.1, with the decisions documented in tablegen/entry.h.
#include "tablegen/entry.h"

#include <array>
#include <cmath>

#include "tablegen/method_registry.h"
#include "tablegen/plane_clip.h"
#include "tablegen/plane_fit.h"

namespace isoplane {
namespace {

// Only the minimum-norm solutions of singular masks carry rounding noise; full-rank fits are
// exact, and their zero gradients exactly zero.
constexpr double kZeroGradient = 1e-9;

}  // namespace

uint8_t markAllVoxels(const uint8_t*, int, double) { return 0xFF; }

uint8_t markEdgeCrossings(const uint8_t v[8], int, double level) {
    // The marked set depends only on which vertices are above: one table of 256 masks.
    static const auto table = [] {
        std::array<uint8_t, 256> t{};
        for (int above = 0; above < 256; ++above)
            for (int i = 0; i < 8; ++i)
                for (int bit = 1; bit < 8; bit <<= 1)
                    if ((above >> i & 1) != (above >> (i ^ bit) & 1)) t[above] |= uint8_t(1u << i);
        return t;
    }();
    int above = 0;
    for (int i = 0; i < 8; ++i) above |= int(v[i] > level) << i;
    return table[above];
}

uint8_t markSansClamped(const uint8_t v[8], int r, double) {
    uint8_t mask = 0;
    for (int i = 0; i < 8; ++i) {
        const bool extreme = v[i] == 0 || v[i] == r - 1;
        const bool plateau = v[i ^ 1] == v[i] && v[i ^ 2] == v[i] && v[i ^ 4] == v[i];
        if (!(extreme && plateau)) mask |= uint8_t(1u << i);
    }
    return mask;
}

uint8_t markedVertices(const uint8_t v[8], int r, double level, Method method) {
    const MethodFitRow& row = methodFit(method);
    return row.marked ? row.marked(v, r, level) : 0;  // a method without a fit marks no vertex
}

EntryValue computeEntry(const uint8_t v[8], int r, double level, Method method) {
    EntryValue out;
    bool any_above = false, any_below = false;
    for (int i = 0; i < 8; ++i) (v[i] > level ? any_above : any_below) = true;
    if (!(any_above && any_below)) {
        out.flags = kFlagEmpty;
        return out;
    }
    const MethodFitRow& row = methodFit(method);
    if (!row.marked) return row.unfitted_entry(v, level);
    const uint8_t mask = row.marked(v, r, level);
    const PlaneFit fit = fitPlane(v, mask);
    out.residual = float(fit.residual);
    // The scaled plane det*(A,B,C) . p = det*(level - D) has integer coefficients (exact for
    // level * det representable, as for every half-integer level), so vertex tests are exact.
    const std::array<double, 3> gradient{fit.scaled[0], fit.scaled[1], fit.scaled[2]};
    const double length = std::sqrt(gradient[0] * gradient[0] + gradient[1] * gradient[1] + gradient[2] * gradient[2]);
    if (fit.rank_deficient) out.flags |= kFlagAmbiguous;
    if (length < kZeroGradient * fit.scale) {
        out.flags |= kFlagAmbiguous;
        return out;
    }
    const double area = clippedPlaneArea(gradient, level * fit.scale - fit.scaled[3]);
    for (int k = 0; k < 3; ++k) out.plane.normal[k] = float(gradient[k] / length);
    out.plane.area = float(area);
    if (area <= 0) out.flags |= kFlagHole;
    return out;
}

}  // namespace isoplane
