// SPDX-License-Identifier: BSD-3-Clause
// Helpers shared by the table cache's tests (table_cache_test.cpp, table_cache_hostile_test.cpp):
// a cache folder per test, one source table above the caching threshold, and its look-ups.
#pragma once

#include <catch2/catch.hpp>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "runtime/crc32.h"
#include "runtime/indexing.h"
#include "runtime/table_cache.h"
#include "runtime/table_reader.h"
#include "tablegen/generate.h"
#include "tests/test_util.h"

namespace table_cache_test {

using namespace isoplane;

// The cache folder for one test, through the environment as a program would set it.
struct CacheFolder {
    isoplane_test::TempDir dir;
    std::string folder = dir.file("cache");
    CacheFolder() {
        setenv("ISOPLANE_CACHE_DIR", folder.c_str(), 1);
        unsetenv("ISOPLANE_TABLE_CACHE");
    }
};

// One compressed table above the caching threshold (r = 6: 1.3 MB decoded), shared by the tests.
inline const std::string& sourceTable() {
    static isoplane_test::TempDir dir;
    static const std::string path = [] {
        const std::string p = dir.file("isoplane-r6-edge-crossings-exact48-L2.5.iptab");
        generateTableFile(p, Scheme::Exact48, 6, Method::EdgeCrossings, 2.5, 3, 2);
        return p;
    }();
    return path;
}

// Every paper-form tuple (so every entry, through the remap) and its look-up.
inline std::vector<LookupResult> everyLookup(const Table& t) {
    const PaperIndexer paper(t.range());
    std::vector<uint8_t> tuples(8 * paper.entryCount());
    for (uint64_t p = 0; p < paper.entryCount(); ++p) paper.unrank(p, &tuples[8 * p]);
    std::vector<LookupResult> out(paper.entryCount());
    t.lookupFullBatch(tuples.data(), paper.entryCount(), out.data());
    return out;
}

inline bool sameLookups(const std::vector<LookupResult>& a, const std::vector<LookupResult>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (std::memcmp(&a[i].plane, &b[i].plane, sizeof(Isoplane)) != 0 || a[i].residual != b[i].residual ||
            a[i].flags != b[i].flags || a[i].entry != b[i].entry)
            return false;
    return true;
}

inline CacheUse openedWith(Verify verify, Load load = Load::Map) {
    return Table::open(sourceTable(), verify, load).info().cache;
}

inline void corrupt(const std::string& path, uint64_t offset) {
    std::vector<unsigned char> bytes = isoplane_test::readBytes(path);
    REQUIRE(offset < bytes.size());
    bytes[offset] ^= 0x40;
    isoplane_test::writeBytes(path, bytes);
}

// Sets the 4 bytes at `at` so that the CRC-32 of data[0..n) becomes `target`: CRC-32 is affine
// over GF(2), so the 32 bits there solve a 32 x 32 linear system.
inline void forgeCrc(uint8_t* data, size_t n, size_t at, uint32_t target) {
    std::memset(data + at, 0, 4);
    const uint32_t base = crc32(data, n);
    uint32_t effect[32];
    for (int b = 0; b < 32; ++b) {
        data[at + b / 8] = uint8_t(1u << (b % 8));
        effect[b] = crc32(data, n) ^ base;
        data[at + b / 8] = 0;
    }
    // Gaussian elimination: rows are the effects, each tracked with the bits that make it.
    uint32_t combo[32];
    for (int b = 0; b < 32; ++b) combo[b] = 1u << b;
    uint32_t want = base ^ target, patch = 0;
    for (int bit = 31, row = 0; bit >= 0; --bit) {
        int pivot = -1;
        for (int r = row; r < 32 && pivot < 0; ++r)
            if (effect[r] >> bit & 1) pivot = r;
        if (pivot < 0) continue;
        std::swap(effect[row], effect[pivot]);
        std::swap(combo[row], combo[pivot]);
        for (int r = 0; r < 32; ++r)
            if (r != row && (effect[r] >> bit & 1)) effect[r] ^= effect[row], combo[r] ^= combo[row];
        if (want >> bit & 1) want ^= effect[row], patch ^= combo[row];
        ++row;
    }
    for (int i = 0; i < 4; ++i) data[at + i] = uint8_t(patch >> (8 * i));
}

}  // namespace table_cache_test
