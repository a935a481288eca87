// Intensity table (render/intensity_table.h, paper section 4.2).
#include <catch2/catch.hpp>

#include <cmath>
#include <thread>
#include <vector>

#include "render/intensity_table.h"

using namespace isoplane;

TEST_CASE("pages are allocated on first use and entries computed once") {
    Lighting lighting;
    const std::array<double, 3> d{0, 0, 1};
    IntensityTable table(8, lighting, d);
    CHECK(table.pageCount() == 4096);
    CHECK(table.pagesAllocated() == 0);
    const uint8_t a[8] = {0, 1, 2, 3, 4, 5, 6, 7}, b[8] = {0, 1, 2, 3, 7, 7, 7, 7}, c[8] = {1, 1, 2, 3, 4, 5, 6, 7};
    const double n[3] = {0, 0, 1};  // towards increasing values, away from the eye: outward faces the eye
    bool computed = false;
    const uint32_t ea = table.entry(a, n, &computed);
    CHECK(computed);
    CHECK(table.pagesAllocated() == 1);
    computed = false;
    CHECK(table.entry(a, n, &computed) == ea);
    CHECK_FALSE(computed);
    table.entry(b, n, &computed);  // same page (v0..v3 equal)
    CHECK(table.pagesAllocated() == 1);
    table.entry(c, n, &computed);
    CHECK(table.pagesAllocated() == 2);
    // The stored colour is shade() of the outward normal, in 8 bits.
    const auto expect = shade(lighting, {0, 0, -1}, d);
    float rgb[3];
    entryColor(ea, rgb);
    for (int k = 0; k < 3; ++k) CHECK(rgb[k] == Approx(expect[k]).margin(0.5 / 255 + 1e-6));
    CHECK((ea & kIntensityComputed) != 0);
}

TEST_CASE("concurrent readers count each entry once") {
    Lighting lighting;
    IntensityTable table(4, lighting, {0, 0.6, 0.8});
    std::vector<uint64_t> counts(4, 0);
    std::vector<std::thread> pool;
    for (int t = 0; t < 4; ++t)
        pool.emplace_back([&, t] {
            for (int i = 0; i < 65536; ++i) {
                uint8_t v[8];
                for (int k = 0; k < 8; ++k) v[k] = uint8_t((i >> (2 * k)) & 3);
                const double n[3] = {0, -0.6, -0.8};
                bool computed = false;
                table.entry(v, n, &computed);
                counts[t] += computed;
            }
        });
    for (auto& th : pool) th.join();
    CHECK(counts[0] + counts[1] + counts[2] + counts[3] == 65536);
    CHECK(table.pagesAllocated() == 256);
}
