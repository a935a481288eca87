// SPDX-License-Identifier: BSD-3-Clause
// Random cells of an integer sample type that straddle an isovalue, for the tests that hold an
// integer cell quantizer to the double one: most cells' values lie near the isovalue, where the
// rounding is decided, and one in four spans the type's whole range, where the extremes are.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

namespace isoplane {

// tries cells of type I: in three of four every value within spread of floor(iso), in the fourth
// anywhere in I's range; the cells with all eight values on one side of iso are skipped (only
// surface cells are quantized). visit(x, xd) gets each straddling cell's samples, and the same
// as doubles.
template <class I, class Visit>
void forStraddlingCells(std::mt19937& rng, double iso, int spread, int tries, Visit visit) {
    const int lo_limit = int(std::numeric_limits<I>::min()), hi_limit = int(std::numeric_limits<I>::max());
    for (int i = 0; i < tries; ++i) {
        I x[8];
        double xd[8];
        int above = 0;
        for (int k = 0; k < 8; ++k) {
            const int wide = lo_limit + int(rng() % uint32_t(hi_limit - lo_limit + 1));
            const int near = int(std::floor(iso)) - spread + int(rng() % uint32_t(2 * spread + 1));
            x[k] = I(std::clamp(i % 4 == 0 ? wide : near, lo_limit, hi_limit));
            xd[k] = double(x[k]);
            above += xd[k] > iso;
        }
        if (above == 0 || above == 8) continue;
        visit(x, xd);
    }
}

}  // namespace isoplane
