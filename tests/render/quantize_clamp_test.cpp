// SPDX-License-Identifier: BSD-3-Clause
// Clamp mode's step (render/quantize.h, makeClampMap): `step` data units make one quantization
// step, so the map with step s at x is the map with step 1 at iso + (x - iso) / s, for steps
// above and below 1; and one step above iso the value sits one level above where iso sits.
#include <catch2/catch.hpp>

#include <cmath>

#include "render/quantize.h"

using namespace isoplane;

TEST_CASE("clamp mode: step s data units are one quantization step", "[quantize]") {
    const double iso = 100.25, level = 3.5;
    const int r = 8;
    const QuantMap unit = makeClampMap(iso, level, r, 1.0);
    for (double step : {4.0, 0.25, 2.5, 1.0}) {
        const QuantMap m = makeClampMap(iso, level, r, step);
        INFO("step " << step);
        CHECK(m.scale == Approx(1.0 / step));
        int distinct = 0, last = -1;
        for (int k = -48; k <= 48; ++k) {
            // Offsets of a third of a step, so no value falls on a rounding edge.
            const double t = (k + 1.0 / 3.0) / 4.0;
            const int q = quantize(m, iso + t * step);
            CHECK(q == quantize(unit, iso + t));
            distinct += q != last, last = q;
        }
        CHECK(distinct == r);  // every level from 0 to r-1 is reached across +-12 steps
        CHECK(quantize(m, iso + step) == quantize(m, iso) + 1);
    }
}
