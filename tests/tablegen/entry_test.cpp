// SPDX-License-Identifier: BSD-3-Clause
// Entries on hard cases: levels equal to vertex values, planes through vertices, edges and faces,
// the marking rules, and no NaN anywhere.
#include <catch2/catch.hpp>

#include <cmath>

#include "runtime/indexing.h"
#include "tablegen/entry.h"
#include "tablegen/plane_fit.h"
#include "tablegen/reference_entry.h"

using namespace isoplane;

TEST_CASE("an integer level equal to vertex values counts them as below") {
    const uint8_t all_at_level[8] = {1, 1, 1, 1, 1, 1, 1, 1};
    CHECK(computeEntry(all_at_level, 3, 1.0, Method::EdgeCrossings).flags == kFlagEmpty);
    const uint8_t one_above[8] = {1, 1, 1, 1, 1, 1, 1, 2};
    const EntryValue e = computeEntry(one_above, 3, 1.0, Method::EdgeCrossings);
    CHECK(e.flags == 0);
    CHECK(e.plane.area > 0);
    const uint8_t none_above[8] = {0, 1, 0, 1, 0, 1, 0, 1};
    CHECK(computeEntry(none_above, 3, 1.0, Method::AllVoxels).flags == kFlagEmpty);
}

TEST_CASE("a corner crossing: the edge-crossings plane cuts the corner triangle exactly") {
    // v7 = 2, the rest 0, level 1: edge-crossings marks 7, 3, 5, 6 and fits f = 2(x + y + z) - 4
    // exactly, so f = 1 is x + y + z = 2.5: a triangle of side sqrt(2)/2 at vertex 7.
    const uint8_t v[8] = {0, 0, 0, 0, 0, 0, 0, 2};
    CHECK(markedVertices(v, 3, 1.0, Method::EdgeCrossings) == (1 << 7 | 1 << 3 | 1 << 5 | 1 << 6));
    const EntryValue e = computeEntry(v, 3, 1.0, Method::EdgeCrossings);
    CHECK(e.residual == 0.0f);
    CHECK(e.plane.area == Approx(std::sqrt(3.0) / 8));
    for (int k = 0; k < 3; ++k) CHECK(e.plane.normal[k] == Approx(1 / std::sqrt(3.0)));
    // all-voxels spreads the same data over the cell: its plane misses the cell, a hole.
    const EntryValue a = computeEntry(v, 3, 1.0, Method::AllVoxels);
    CHECK(a.flags == kFlagHole);
    CHECK(a.plane.area == 0.0f);
}

TEST_CASE("a fitted plane lying on a cell face keeps the whole face") {
    // r = 2: vertices 0 and 3 below, the rest above; edge-crossings fits f = x/2 + 1/2, whose
    // level-0.5 plane is the face x = 0 exactly (exact arithmetic, no rounding either way).
    const uint8_t v[8] = {0, 1, 1, 0, 1, 1, 1, 1};
    const EntryValue e = computeEntry(v, 2, 0.5, Method::EdgeCrossings);
    CHECK(e.flags == 0);
    CHECK(e.plane.area == 1.0f);
    CHECK(e.plane.normal[0] == 1.0f);
    CHECK(e.plane.normal[1] == 0.0f);
    CHECK(e.plane.normal[2] == 0.0f);
}

TEST_CASE("planes through an edge: the diagonal section has the maximal area sqrt 2") {
    // f = x - y + 1 on r = 3 at level 1: the plane x = y through edges 0-1 and 6-7.
    uint8_t v[8];
    for (int i = 0; i < 8; ++i) v[i] = uint8_t(((i >> 2) & 1) - ((i >> 1) & 1) + 1);
    const EntryValue e = computeEntry(v, 3, 1.0, Method::AllVoxels);
    CHECK(e.flags == 0);
    CHECK(e.plane.area == Approx(std::sqrt(2.0)));
}

TEST_CASE("sans-clamped unmarks only extreme vertices on a plateau of their own value") {
    const uint8_t plateau[8] = {0, 0, 0, 3, 0, 3, 3, 3};  // vertex 0 and neighbours 1, 2, 4 all 0
    CHECK((markedVertices(plateau, 4, 1.5, Method::SansClamped) & 1) == 0);
    const uint8_t sloped[8] = {0, 0, 0, 3, 1, 3, 3, 3};   // neighbour 4 differs
    CHECK((markedVertices(sloped, 4, 1.5, Method::SansClamped) & 1) == 1);
    const uint8_t middle[8] = {1, 1, 1, 3, 1, 3, 3, 3};   // not extreme
    CHECK((markedVertices(middle, 4, 1.5, Method::SansClamped) & 1) == 1);
    CHECK((markedVertices(plateau, 4, 1.5, Method::SansClamped) >> 7 & 1) == 0);  // 7 = 3 with neighbours 3
}

TEST_CASE("every method marks at least four affinely independent vertices of a straddling cell") {
    // The paper: "there are at least four marked voxels for any of the three methods, so the
    // least-squares problem always has a unique solution". Checked on every tuple for r <= 4
    // (measured once over every exact48 class of r = 2..10 and each method: none is rank-deficient).
    for (int r = 2; r <= 4; ++r) {
        const double level = (r - 1) / 2.0;
        uint64_t n = 1;
        for (int i = 0; i < 8; ++i) n *= uint64_t(r);
        for (Method m : {Method::AllVoxels, Method::EdgeCrossings, Method::SansClamped})
            for (uint64_t i = 0; i < n; ++i) {
                uint8_t v[8];
                fullUnrank(i, r, v);
                if (computeEntry(v, r, level, m).flags & kFlagEmpty) continue;
                const uint8_t mask = markedVertices(v, r, level, m);
                REQUIRE(__builtin_popcount(mask) >= 4);
                REQUIRE(fitRank(mask) == 4);
            }
    }
}

TEST_CASE("a rank-deficient marked set is flagged ambiguous") {
    // No straddling cell produces one (above), so exercise the path with a coplanar mask directly.
    const uint8_t v[8] = {0, 1, 2, 3, 0, 0, 0, 0};
    const PlaneFit f = fitPlane(v, 0x0F);
    CHECK(f.rank_deficient);
    for (double c : f.coefficients) CHECK(std::isfinite(c));
}

TEST_CASE("no entry is ever NaN, areas lie in [0, sqrt 2], normals are unit or zero (r = 5, all tuples)") {
    const int r = 5;
    for (Method m : {Method::AllVoxels, Method::EdgeCrossings, Method::SansClamped})
        for (uint64_t i = 0; i < 390625; ++i) {
            uint8_t v[8];
            fullUnrank(i, r, v);
            const EntryValue e = computeEntry(v, r, 2.0, m);
            const double len = std::sqrt(double(e.plane.normal[0]) * e.plane.normal[0] +
                                         double(e.plane.normal[1]) * e.plane.normal[1] +
                                         double(e.plane.normal[2]) * e.plane.normal[2]);
            REQUIRE(std::isfinite(e.plane.area));
            REQUIRE(std::isfinite(e.residual));
            REQUIRE(e.plane.area >= 0);
            REQUIRE(e.plane.area <= std::sqrt(2.0) + 1e-6);
            REQUIRE((len == 0 || std::fabs(len - 1) < 1e-6));
            const bool empty = e.flags & kFlagEmpty;
            REQUIRE((empty || len > 0 || (e.flags & kFlagAmbiguous)));
            if (empty) REQUIRE(e.plane.area == 0);
        }
}

TEST_CASE("fast entries equal the rational reference on every r = 4 tuple and other levels") {
    for (double level : {1.5, 1.0, 0.25, 2.75})
        for (Method m : {Method::AllVoxels, Method::EdgeCrossings, Method::SansClamped})
            for (uint64_t i = 0; i < 65536; ++i) {
                uint8_t v[8];
                fullUnrank(i, 4, v);
                const EntryValue e = computeEntry(v, 4, level, m);
                const ReferenceEntry ref = referenceEntry(v, 4, level, m);
                REQUIRE(e.flags == ref.flags);
                if (ref.flags & (kFlagEmpty | kFlagAmbiguous)) continue;
                REQUIRE(std::fabs(e.plane.area - ref.area) < 1e-6);
                for (int k = 0; k < 3; ++k) REQUIRE(std::fabs(e.plane.normal[k] - ref.normal[k]) < 1e-6);
                REQUIRE(std::fabs(e.residual - ref.residual) < 1e-5 * (1 + ref.residual));
            }
}
