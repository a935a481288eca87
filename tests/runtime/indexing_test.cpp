// SPDX-License-Identifier: BSD-3-Clause
// Entry counts, canonical forms and rank/unrank for the four schemes.
#include <catch2/catch.hpp>

#include <random>
#include <set>
#include <unordered_set>

#include "runtime/indexing.h"
#include "tablegen/enumerate.h"

using namespace isoplane;

namespace {
uint64_t pow8(int r) {
    uint64_t n = 1;
    for (int i = 0; i < 8; ++i) n *= uint64_t(r);
    return n;
}
}  // namespace

TEST_CASE("the paper scheme's entry counts equal Table 1") {
    CHECK(paperCount(2) == 65);
    CHECK(paperCount(4) == 5995);
    CHECK(paperCount(6) == 100446);
    CHECK(paperCount(8) == 793650);
    CHECK(paperCount(10) == 4076215);
}

TEST_CASE("Burnside's lemma gives the known counts of 2-colourings") {
    CHECK(burnsideCount48(2) == 22);  // cube vertex 2-colourings under the full octahedral group
    // 22 classes, 6 of them self-complementary: (22 + 6) / 2 (the brute-force test confirms it).
    CHECK(burnsideCount96(2) == 14);
}

TEST_CASE("brute-force orbit enumeration agrees with Burnside's lemma") {
    for (int r = 2; r <= 6; ++r) {
        std::unordered_set<uint32_t> classes48, classes96;
        const uint64_t n = pow8(r);
        for (uint64_t i = 0; i < n; ++i) {
            uint8_t v[8];
            fullUnrank(i, r, v);
            classes48.insert(canonicalForm(v, r, false).key);
            if (r % 2 == 0) classes96.insert(canonicalForm(v, r, true).key);
        }
        INFO("r = " << r);
        CHECK(classes48.size() == burnsideCount48(r));
        if (r % 2 == 0) CHECK(classes96.size() == burnsideCount96(r));
    }
}

TEST_CASE("the exact enumerations have Burnside's counts for every r in 2..10") {
    for (int r = 2; r <= 10; ++r) {
        INFO("r = " << r);
        const SchemeEnumeration e48 = enumerateScheme(Scheme::Exact48, r, 2);
        CHECK(e48.entries == burnsideCount48(r));
        CHECK(e48.remap.size() == paperCount(r));
        if (r % 2 == 0) CHECK(enumerateScheme(Scheme::Exact96, r, 2).entries == burnsideCount96(r));
        else CHECK_THROWS_AS(enumerateScheme(Scheme::Exact96, r, 2), Error);
    }
}

TEST_CASE("paper form: minimal vertex first, sorted neighbours, and the paper index is a bijection") {
    for (int r = 2; r <= 5; ++r) {
        const PaperIndexer paper(r);
        std::vector<int> hits(paper.entryCount(), 0);
        const uint64_t n = pow8(r);
        for (uint64_t i = 0; i < n; ++i) {
            uint8_t v[8], c[8];
            fullUnrank(i, r, v);
            const Rank rank = paper.rank(v);
            applySymmetry(rank.symmetry, v, c);
            for (int k = 1; k < 8; ++k) REQUIRE(c[0] <= c[k]);
            REQUIRE(c[1] <= c[2]);
            REQUIRE(c[2] <= c[4]);
            REQUIRE(rank.entry < paper.entryCount());
            uint8_t back[8];
            paper.unrank(rank.entry, back);
            REQUIRE(tupleKey(back) == tupleKey(c));
            hits[rank.entry] = 1;
        }
        for (int h : hits) REQUIRE(h == 1);  // every paper entry is reached
    }
}

TEST_CASE("unrank then rank is the identity for every scheme (exhaustive r <= 6, sampled up to 10)") {
    std::mt19937_64 rng(3);
    for (int r = 2; r <= 10; ++r) {
        const PaperIndexer paper(r);
        for (Scheme scheme : {Scheme::Paper, Scheme::Exact48, Scheme::Exact96}) {
            if (scheme == Scheme::Exact96 && r % 2) continue;
            const SchemeEnumeration e = enumerateScheme(scheme, r, 2);
            const uint64_t count = r <= 6 ? e.entries : 20000;
            for (uint64_t k = 0; k < count; ++k) {
                const uint64_t entry = r <= 6 ? k : rng() % e.entries;
                uint8_t t[8];
                e.entryTuple(entry, t);
                const Rank rank = scheme == Scheme::Paper ? paper.rank(t) : rankThroughRemap(paper, e.remap.data(), t);
                INFO("r = " << r << " scheme " << schemeName(scheme) << " entry " << entry);
                REQUIRE(rank.entry == entry);
            }
        }
        for (uint64_t k = 0; k < 1000; ++k) {
            const uint64_t i = rng() % pow8(r);
            uint8_t t[8];
            fullUnrank(i, r, t);
            REQUIRE(fullIndex(t, r) == i);
        }
    }
}

TEST_CASE("a tuple's exact rank reaches its class representative by the reported symmetry") {
    std::mt19937_64 rng(5);
    for (int r : {2, 3, 4, 7, 8, 10}) {
        const PaperIndexer paper(r);
        for (Scheme scheme : {Scheme::Exact48, Scheme::Exact96}) {
            if (scheme == Scheme::Exact96 && r % 2) continue;
            const SchemeEnumeration e = enumerateScheme(scheme, r, 2);
            for (int k = 0; k < 20000; ++k) {
                uint8_t v[8], image[8], rep[8];
                for (auto& x : v) x = uint8_t(rng() % uint64_t(r));
                const Rank rank = rankThroughRemap(paper, e.remap.data(), v);
                applySymmetry(rank.symmetry, v, image);
                if (rank.complement)
                    for (auto& x : image) x = uint8_t(r - 1 - x);
                e.entryTuple(rank.entry, rep);
                REQUIRE(tupleKey(image) == tupleKey(rep));
                REQUIRE(canonicalForm(v, r, scheme == Scheme::Exact96).key == tupleKey(rep));
            }
        }
    }
}

TEST_CASE("the fast canonical form of paper-form tuples equals the slow one") {
    for (int r : {2, 3, 4, 5}) {
        const PaperIndexer paper(r);
        for (uint64_t p = 0; p < paper.entryCount(); ++p) {
            uint8_t t[8];
            paper.unrank(p, t);
            REQUIRE(canonicalOfPaperForm(t, r, false).key == canonicalForm(t, r, false).key);
            if (r % 2 == 0) REQUIRE(canonicalOfPaperForm(t, r, true).key == canonicalForm(t, r, true).key);
        }
    }
}

TEST_CASE("remap words decode to the fields they were made of") {
    for (const uint32_t cls : {0u, 1u, 12345u, kRemapClassMask - 1})
        for (int g = 0; g < kSymmetryCount; ++g)
            for (const bool complement : {false, true}) {
                const uint32_t w = makeRemapWord(cls, g, complement);
                CHECK(remapClass(w) == cls);
                CHECK(remapSymmetry(w) == uint32_t(g));
                CHECK(remapComplement(w) == complement);
                CHECK_FALSE(remapReservedBitSet(w));
                CHECK(remapClass(withRemapClass(w, 7)) == 7);
                CHECK(remapSymmetry(withRemapClass(w, 7)) == uint32_t(g));
                CHECK(remapComplement(withRemapClass(w, 7)) == complement);
            }
    // The all-ones word of a scene table's absent class: every field at its maximum.
    CHECK(remapClass(kRemapMissing) == kRemapClassMask);
    CHECK(remapSymmetry(kRemapMissing) == 63);
    CHECK(remapComplement(kRemapMissing));
    CHECK(remapReservedBitSet(kRemapMissing));
}
