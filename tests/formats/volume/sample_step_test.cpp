// SPDX-License-Identifier: BSD-3-Clause
// Every N-th sample: the kept samples' values and world positions.
#include <catch2/catch.hpp>

#include "formats/volume/builtin.h"
#include "formats/volume/sample_step.h"

using namespace isoplane;

TEST_CASE("everyNthSample keeps samples (N i, N j, N k) at N times the spacing") {
    const Volume v = makeSphereVolume(41);
    for (size_t step : {2, 3}) {
        INFO(step);
        const Volume c = everyNthSample(v, step);
        const size_t n = 40 / step + 1;
        REQUIRE(c.dims == std::array<size_t, 3>{n, n, n});
        CHECK(c.spacing[0] == double(step) * v.spacing[0]);
        CHECK(c.type == v.type);
        CHECK(c.source == v.source);
        CHECK_FALSE(c.mapped);
        for (size_t z = 0; z < n; z += 3)
            for (size_t y = 0; y < n; y += 2)
                for (size_t x = 0; x < n; ++x) CHECK(c.value(x, y, z) == v.value(step * x, step * y, step * z));
    }
    CHECK(everyNthSample(v, 1).data == v.data);
}
