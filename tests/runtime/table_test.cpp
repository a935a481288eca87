// SPDX-License-Identifier: BSD-3-Clause
// Look-ups through table files: every tuple's look-up equals the direct fit of the tuple itself.
#include <catch2/catch.hpp>

#include <cstring>

#include <cmath>
#include <random>
#include <thread>

#include "runtime/indexing.h"
#include "tablegen/entry.h"
#include "tablegen/generate.h"
#include "tests/test_util.h"

using namespace isoplane;

namespace {

std::string writeTable(const isoplane_test::TempDir& dir, int r, Method m, Scheme s, int zstd_level) {
    const std::string path = dir.file(standardTableName(r, m, s, midpointLevel(r)));
    generateTableFile(path, s, r, m, midpointLevel(r), zstd_level, 2);
    return path;
}

void requireSameAsDirectFit(const Table& table, const uint8_t v[8]) {
    const TableInfo& info = table.info();
    const EntryValue direct = computeEntry(v, info.r, info.level, info.method);
    const LookupResult got = table.lookupFull(v);
    INFO("tuple " << int(v[0]) << int(v[1]) << int(v[2]) << int(v[3]) << int(v[4]) << int(v[5]) << int(v[6]) << int(v[7])
                  << " scheme " << schemeName(info.scheme) << " method " << methodName(info.method));
    REQUIRE(got.flags == direct.flags);
    REQUIRE(std::fabs(got.plane.area - direct.plane.area) <= 1e-6);
    if (direct.flags & kFlagAmbiguous) return;  // a minimum-norm plane has no canonical orientation
    for (int k = 0; k < 3; ++k) REQUIRE(std::fabs(got.plane.normal[k] - direct.plane.normal[k]) <= 1e-6);
    const Isoplane fast = table.lookup(v);
    REQUIRE(fast.area == got.plane.area);
    for (int k = 0; k < 3; ++k) REQUIRE(fast.normal[k] == got.plane.normal[k]);
}

}  // namespace

TEST_CASE("every tuple's look-up equals its direct fit, all schemes and methods, r = 2..4 exhaustive") {
    isoplane_test::TempDir dir;
    for (int r = 2; r <= 4; ++r)
        for (Method m : {Method::AllVoxels, Method::EdgeCrossings, Method::SansClamped})
            for (Scheme s : {Scheme::Full, Scheme::Paper, Scheme::Exact48, Scheme::Exact96}) {
                if (s == Scheme::Exact96 && r % 2) continue;
                const Table table = Table::open(writeTable(dir, r, m, s, r == 3 ? 0 : 3));
                uint64_t n = 1;
                for (int i = 0; i < 8; ++i) n *= uint64_t(r);
                for (uint64_t i = 0; i < n; ++i) {
                    uint8_t v[8];
                    fullUnrank(i, r, v);
                    requireSameAsDirectFit(table, v);
                }
            }
}

TEST_CASE("sampled tuples at r = 7, 8 and 10 look up to their direct fit") {
    isoplane_test::TempDir dir;
    std::mt19937_64 rng(11);
    for (int r : {7, 8, 10})
        for (Scheme s : {Scheme::Exact48, Scheme::Exact96, Scheme::Paper}) {
            if (s == Scheme::Exact96 && r % 2) continue;
            if (s == Scheme::Paper && r != 8) continue;
            const Table table = Table::open(writeTable(dir, r, Method::EdgeCrossings, s, 1));
            for (int k = 0; k < 100000; ++k) {
                uint8_t v[8];
                for (auto& x : v) x = uint8_t(rng() % uint64_t(r));
                requireSameAsDirectFit(table, v);
            }
        }
}

TEST_CASE("the full batch look-up equals lookupFull for every scheme") {
    isoplane_test::TempDir dir;
    std::mt19937_64 rng(5);
    for (Scheme s : {Scheme::Exact48, Scheme::Exact96, Scheme::Paper, Scheme::Full}) {
        const int r = 6;
        INFO(schemeName(s));
        const Table table = Table::open(writeTable(dir, r, Method::AllVoxels, s, 1));
        std::vector<uint8_t> tuples(8 * 20000);
        for (auto& x : tuples) x = uint8_t(rng() % r);
        std::vector<LookupResult> batch(20000);
        table.lookupFullBatch(tuples.data(), 20000, batch.data());
        for (size_t i = 0; i < 20000; ++i) {
            const LookupResult one = table.lookupFull(&tuples[8 * i]);
            REQUIRE(batch[i].entry == one.entry);
            REQUIRE(batch[i].flags == one.flags);
            REQUIRE(batch[i].residual == one.residual);
            REQUIRE(std::memcmp(&batch[i].plane, &one.plane, sizeof one.plane) == 0);
        }
    }
}

TEST_CASE("concurrent readers and the batch look-up agree with single look-ups") {
    isoplane_test::TempDir dir;
    const Table table = Table::open(writeTable(dir, 6, Method::SansClamped, Scheme::Exact48, 3));
    std::mt19937_64 rng(2);
    std::vector<uint8_t> tuples(8 * 50000);
    for (auto& x : tuples) x = uint8_t(rng() % 6);
    std::vector<Isoplane> batch(50000);
    table.lookupBatch(tuples.data(), 50000, batch.data());
    std::vector<Isoplane> per_thread[4];
    std::vector<std::thread> pool;
    for (int t = 0; t < 4; ++t)
        pool.emplace_back([&, t] {
            per_thread[t].resize(50000);
            for (size_t i = 0; i < 50000; ++i) per_thread[t][i] = table.lookup(&tuples[8 * i]);
        });
    for (auto& th : pool) th.join();
    for (int t = 0; t < 4; ++t)
        for (size_t i = 0; i < 50000; ++i) {
            REQUIRE(per_thread[t][i].area == batch[i].area);
            for (int k = 0; k < 3; ++k) REQUIRE(per_thread[t][i].normal[k] == batch[i].normal[k]);
        }
}

TEST_CASE("a structure-only open maps the file and answers like a fully verified one") {
    isoplane_test::TempDir dir;
    const std::string path = writeTable(dir, 5, Method::AllVoxels, Scheme::Exact48, 0);
    const Table full = Table::open(path, Verify::Full);
    const Table mapped = Table::open(path, Verify::Structure);
    CHECK(mapped.info().entries == full.info().entries);
    for (uint64_t e = 0; e < full.info().entries; ++e) REQUIRE(mapped.geometry()[e].area == full.geometry()[e].area);
}

namespace {

// Writes `t` with its remap words replaced by `remap`, every checksum valid, so that only the
// words' meaning is wrong.
std::string writeWithRemap(const isoplane_test::TempDir& dir, const std::string& name, const GeneratedTable& t,
                           const std::vector<uint32_t>& remap, int zstd_level) {
    std::vector<SectionPayload> sections = tableSections(t);
    for (SectionPayload& s : sections)
        if (s.kind == SectionKind::Remap) s.data = remap.data();
    const std::string path = dir.file(name);
    writeTableFile(path, t.params, sections, zstd_level);
    return path;
}

bool finite(const Isoplane& p) {
    return std::isfinite(p.normal[0]) && std::isfinite(p.normal[1]) && std::isfinite(p.normal[2]) && std::isfinite(p.area);
}

}  // namespace

TEST_CASE("remap words past the entries or beyond the 48 symmetries never leave the table") {
    isoplane_test::TempDir dir;
    const int r = 4;
    // Words a crafted file can hold with every checksum recomputed: class fields past the
    // entries (the first at exactly entry_count), symmetry fields 48..63, and both at once.
    const uint32_t kBadClasses[] = {0x00FFFFFFu, 0x80FFFFFFu, 0x3FFFFFFFu};
    for (Scheme scheme : {Scheme::Exact48, Scheme::Exact96}) {
        const SchemeEnumeration e = enumerateScheme(scheme, r, 2);
        for (const bool scene : {false, true}) {
            INFO(schemeName(scheme) << (scene ? " scene" : ""));
            std::vector<uint32_t> keys;
            for (uint32_t k = 0; k < 40; ++k) keys.push_back(e.entry_keys[(k * 37) % e.entries]);
            const GeneratedTable t = scene ? generateSceneTable(e, Method::EdgeCrossings, midpointLevel(r), keys, 2)
                                           : generateTable(e, Method::EdgeCrossings, midpointLevel(r), 2);
            const std::vector<uint32_t>& clean = *t.remapWords();
            std::vector<uint32_t> hostile = clean;
            std::vector<bool> bad(hostile.size(), false);
            const uint32_t entries = uint32_t(t.params.entry_count);
            for (size_t p = 3, k = 0; p < hostile.size(); p += 11, ++k) {
                uint32_t& w = hostile[p];
                switch (k % 5) {
                    case 0: w = entries | (w & ~kRemapClassMask & ~(1u << 31)); break;  // one past the last entry
                    case 1: w = kBadClasses[(k / 5) % 3]; break;
                    case 2: w = (w == kRemapMissing ? 0u : w & kRemapClassMask) | 48u << kRemapClassBits; break;
                    case 3: w = (w == kRemapMissing ? 0u : w & kRemapClassMask) | 63u << kRemapClassBits; break;
                    case 4: w = 0x7FFFFFFFu; break;
                }
                bad[p] = true;
            }
            const std::string clean_path = writeWithRemap(dir, "clean.iptab", t, clean, 0);
            const Table reference = Table::open(clean_path, Verify::Full);

            // Compressed: the open decodes the remap and refuses the first bad word by its index.
            const std::string packed = writeWithRemap(dir, "hostile-zstd.iptab", t, hostile, 3);
            REQUIRE_THROWS_WITH(Table::open(packed, Verify::Structure),
                                Catch::Contains(packed) && Catch::Contains("remap word 3 ") && Catch::Contains("invalid"));
            REQUIRE_THROWS_WITH(Table::open(packed, Verify::Full), Catch::Contains("remap word 3 "));

            // Mapped: Verify::Full refuses it; Verify::Structure opens it and every look-up of a bad
            // word answers "missing" with area 0, the others exactly as the clean table.
            const std::string mapped_path = writeWithRemap(dir, "hostile.iptab", t, hostile, 0);
            REQUIRE_THROWS_WITH(Table::open(mapped_path, Verify::Full), Catch::Contains("remap word 3 "));
            const Table mapped = Table::open(mapped_path, Verify::Structure);
            const PaperIndexer paper(r);
            const uint64_t n = uint64_t(r) * r * r * r * r * r * r * r;
            std::vector<uint8_t> tuples(8 * n);
            for (uint64_t i = 0; i < n; ++i) fullUnrank(i, r, &tuples[8 * i]);
            std::vector<Isoplane> batch(n);
            std::vector<LookupResult> full_batch(n);
            mapped.lookupBatch(tuples.data(), n, batch.data());
            mapped.lookupFullBatch(tuples.data(), n, full_batch.data());
            uint64_t bad_lookups = 0;
            for (uint64_t i = 0; i < n; ++i) {
                const uint8_t* v = &tuples[8 * i];
                const bool hits_bad = bad[paper.rank(v).entry];
                bool missing = false;
                const Isoplane one = mapped.lookup(v, &missing);
                const LookupResult full = mapped.lookupFull(v);
                REQUIRE(finite(one));
                REQUIRE(std::memcmp(&one, &batch[i], sizeof one) == 0);
                REQUIRE(std::memcmp(&full.plane, &full_batch[i].plane, sizeof one) == 0);
                REQUIRE(full.entry == full_batch[i].entry);
                REQUIRE(full.flags == full_batch[i].flags);
                if (hits_bad) {
                    ++bad_lookups;
                    REQUIRE(missing);
                    REQUIRE(one.area == 0);
                    REQUIRE(full.flags == kFlagMissing);
                    REQUIRE(full.entry == UINT32_MAX);
                } else {
                    const LookupResult want = reference.lookupFull(v);
                    REQUIRE(full.entry == want.entry);
                    REQUIRE(full.flags == want.flags);
                    REQUIRE(std::memcmp(&full.plane, &want.plane, sizeof one) == 0);
                }
            }
            CHECK(bad_lookups > 0);
        }
    }
}
