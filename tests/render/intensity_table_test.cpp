// SPDX-License-Identifier: BSD-3-Clause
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
    // Normal towards increasing values, away from the eye: the outward normal faces the eye.
    int calls = 0;
    auto geometry = [&](const uint8_t*) {
        ++calls;
        FragmentGeometry g;
        g.normal[2] = 1;
        g.alpha = 0.75f;
        return g;
    };
    bool computed = false;
    float alpha = 0;
    const uint32_t ea = table.entry(a, &alpha, geometry, &computed);
    CHECK(alpha == 0.75f);
    CHECK(calls == 1);
    CHECK(computed);
    CHECK(table.pagesAllocated() == 1);
    computed = false;
    CHECK(table.entry(a, &alpha, geometry, &computed) == ea);
    CHECK_FALSE(computed);
    CHECK(calls == 1);
    table.entry(b, &alpha, geometry, &computed);  // same page (v0..v3 equal)
    CHECK(table.pagesAllocated() == 1);
    table.entry(c, &alpha, geometry, &computed);
    CHECK(table.pagesAllocated() == 2);
    // The stored colour is shade() of the outward normal, in 8 bits.
    const auto expect = shade(lighting, {0, 0, -1}, d);
    float rgb[3];
    entryColor(ea, rgb);
    for (int k = 0; k < 3; ++k) CHECK(rgb[k] == Approx(expect[k]).margin(0.5 / 255 + 1e-6));
    CHECK((ea & kIntensityComputed) != 0);
    CHECK((ea & kIntensityInvisible) == 0);
    // Back-facing tuples are cached as invisible, without a colour.
    const uint8_t d8[8] = {7, 7, 7, 7, 0, 0, 0, 0};
    auto back = [](const uint8_t*) {
        FragmentGeometry g;
        g.flags = kIntensityBackfacing;
        return g;
    };
    const uint32_t eb = table.entry(d8, &alpha, back, &computed);
    CHECK((eb & kIntensityBackfacing) != 0);
    CHECK((eb & 0xffffff) == 0);
    CHECK(alpha == 0.0f);
}

TEST_CASE("reset keeps the pages but recomputes every entry for the new view") {
    Lighting lighting;
    IntensityTable table(6, lighting, {0, 0, 1});
    const uint8_t a[8] = {5, 4, 3, 2, 1, 0, 0, 1};
    int calls = 0;
    auto geometry = [&](const uint8_t*) {
        ++calls;
        FragmentGeometry g;
        g.normal[2] = 1;
        g.alpha = 0.25f * calls;
        return g;
    };
    float alpha = 0;
    bool computed = false;
    const uint32_t before = table.entry(a, &alpha, geometry, &computed);
    for (int image = 0; image < 70; ++image) {  // across the epoch wrap-around
        table.reset(lighting, {0, 1, 0});
        CHECK(table.pagesAllocated() == 0);
        computed = false;
        const uint32_t e = table.entry(a, &alpha, geometry, &computed);
        CHECK(computed);
        CHECK(alpha == 0.25f * calls);
        CHECK(table.pagesAllocated() == 1);
        CHECK(table.pagesInMemory() == 1);
        CHECK((e & 0xffffff) != (before & 0xffffff));  // lit from another direction
    }
    CHECK(calls == 71);
}

TEST_CASE("prepare keeps entries only for the same view, lighting and table") {
    Lighting lighting;
    IntensityTable table(4, lighting, {0, 0, 1});
    int calls = 0;
    auto geometry = [&](const uint8_t*) {
        ++calls;
        FragmentGeometry g;
        g.normal[2] = 1;
        g.alpha = 0.5f;
        return g;
    };
    const uint8_t a[8] = {0, 1, 2, 3, 3, 2, 1, 0};
    float alpha;
    bool computed;
    int key1 = 0, key2 = 0;
    CHECK_FALSE(table.prepare(lighting, {0, 0, 1}, &key1));
    table.entry(a, &alpha, geometry, &computed);
    CHECK(table.prepare(lighting, {0, 0, 1}, &key1));
    CHECK(table.pagesAllocated() == 0);
    table.entry(a, &alpha, geometry, &computed);
    CHECK(calls == 1);
    CHECK(table.pagesAllocated() == 1);
    CHECK_FALSE(table.prepare(lighting, {0, 0, 1}, &key2));
    table.entry(a, &alpha, geometry, &computed);
    CHECK(calls == 2);
    lighting.ambient = 0.2;
    CHECK_FALSE(table.prepare(lighting, {0, 0, 1}, &key2));
    CHECK_FALSE(table.prepare(lighting, {0, 1, 0}, &key2));
}

TEST_CASE("meetsNewTuples: only a new scan of a view whose entries were kept") {
    Lighting lighting;
    IntensityTable table(4, lighting, {0, 0, 1});
    int key = 0;
    const std::vector<uint64_t> iso_a{1, 2, 3}, iso_b{1, 2, 4};
    // A new view: every entry is stale, which is not what the hint is for.
    CHECK_FALSE(table.prepare(lighting, {0, 0, 1}, &key));
    CHECK_FALSE(table.meetsNewTuples(iso_a));
    // The same view and scan: the kept entries are the ones this image meets.
    CHECK(table.prepare(lighting, {0, 0, 1}, &key));
    CHECK_FALSE(table.meetsNewTuples(iso_a));
    // The same view, another isovalue: tuples the kept entries have not seen.
    CHECK(table.prepare(lighting, {0, 0, 1}, &key));
    CHECK(table.meetsNewTuples(iso_b));
    CHECK(table.prepare(lighting, {0, 0, 1}, &key));
    CHECK_FALSE(table.meetsNewTuples(iso_b));
    CHECK(table.prepare(lighting, {0, 0, 1}, &key));
    CHECK(table.meetsNewTuples(iso_a));
    // A new view with a new isovalue, and a reset: the entries were not kept.
    CHECK_FALSE(table.prepare(lighting, {0, 1, 0}, &key));
    CHECK_FALSE(table.meetsNewTuples(iso_b));
    CHECK(table.prepare(lighting, {0, 1, 0}, &key));
    table.reset(lighting, {0, 1, 0});
    CHECK_FALSE(table.meetsNewTuples(iso_a));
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
                auto geometry = [](const uint8_t*) {
                    FragmentGeometry g;
                    g.normal[1] = -0.6, g.normal[2] = -0.8;
                    g.alpha = 0.5f;
                    return g;
                };
                bool computed = false;
                float alpha = 0;
                table.entry(v, &alpha, geometry, &computed);
                if (alpha != 0.5f) ++counts[t];  // a torn read would show here (and fail the sum)
                counts[t] += computed;
            }
        });
    for (auto& th : pool) th.join();
    CHECK(counts[0] + counts[1] + counts[2] + counts[3] == 65536);
    CHECK(table.pagesAllocated() == 256);
}

TEST_CASE("locate and entryAt give entry()'s slot, entry and page accounting") {
    Lighting lighting;
    const std::array<double, 3> d{0, 0, 1};
    IntensityTable table(8, lighting, d), other(8, lighting, d);
    int calls = 0;
    auto geometry = [&](const uint8_t* v) {
        ++calls;
        FragmentGeometry g;
        g.normal[2] = 1;
        g.alpha = 0.125f * float(v[7] + 1);
        return g;
    };
    const uint8_t a[8] = {0, 1, 2, 3, 4, 5, 6, 7}, b[8] = {7, 6, 5, 4, 3, 2, 1, 0};
    bool computed = false;
    float alpha = 0, alpha_other = 0;
    IntensityTable::Slot* slot = table.locate(a);
    CHECK(table.pagesAllocated() == 1);
    CHECK(table.locate(a) == slot);
    const uint32_t e = table.entryAt(slot, a, &alpha, geometry, &computed);
    CHECK(computed);
    CHECK(alpha == 1.0f);
    CHECK(e == other.entry(a, &alpha_other, geometry, &computed));
    computed = false;
    CHECK(table.entryAt(table.locate(a), a, &alpha, geometry, &computed) == e);
    CHECK_FALSE(computed);
    CHECK(calls == 2);  // once per table
    table.entryAt(table.locate(b), b, &alpha, geometry, &computed);
    CHECK(alpha == 0.125f);
    CHECK(table.pagesAllocated() == 2);
    // A new image claims the page again on locate.
    table.prepare(lighting, d, nullptr);
    CHECK(table.pagesAllocated() == 0);
    table.locate(a);
    CHECK(table.pagesAllocated() == 1);
}
