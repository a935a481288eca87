// SPDX-License-Identifier: BSD-3-Clause
// The cache's acceptance rules as Table::open meets them (runtime/table_cache.h): an entry that
// another user owns, that its group or others can write, or whose size is not its source's is
// replaced with a message naming it; a source with a new identity gets an entry of its own; and a
// Verify::Full open never shares the bytes of an earlier mapped (unverified) hit, so an entry
// rewritten in place with every CRC kept is found by its digest. Each open's answers are those of
// the table decompressed without the cache.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "runtime/crc32.h"
#include "runtime/indexing.h"
#include "runtime/table_layout.h"
#include "tablegen/generate.h"
#include "tests/runtime/table_cache_test_util.h"
#include "tests/test_util.h"

using namespace isoplane;
using table_cache_test::everyLookup;
using table_cache_test::forgeCrc;
using table_cache_test::sameLookups;

namespace {

// A private cache folder and a compressed table above the caching threshold.
struct Cached {
    isoplane_test::TempDir dir;
    std::string folder = dir.file("cache");
    std::string source = dir.file("isoplane-r6-edge-crossings-exact48-L2.5.iptab");
    Cached() {
        setenv("ISOPLANE_CACHE_DIR", folder.c_str(), 1);
        unsetenv("ISOPLANE_TABLE_CACHE");
        generateTableFile(source, Scheme::Exact48, 6, Method::EdgeCrossings, 2.5, 3, 2);
    }
};

// Opens the source through the cache after `spoil` changed its entry; the entry must be replaced
// with a message holding `why`, and the table must answer as without the cache.
void expectReplaced(const char* why, void (*spoil)(const std::string& entry)) {
    Cached c;
    const std::vector<LookupResult> expected = everyLookup(Table::open(c.source, Verify::Full, Load::Map, Cache::Off));
    const std::string entry = Table::open(c.source, Verify::Structure).info().cache_file;
    REQUIRE(Table::open(c.source, Verify::Structure).info().cache == CacheUse::Hit);
    spoil(entry);
    const Table t = Table::open(c.source, Verify::Structure);
    INFO(t.info().cache_message);
    CHECK(t.info().cache == CacheUse::Written);
    CHECK(t.info().cache_message.find(why) != std::string::npos);
    CHECK(t.info().cache_message.find(entry) != std::string::npos);
    CHECK(sameLookups(everyLookup(t), expected));
    CHECK(Table::open(c.source, Verify::Structure).info().cache == CacheUse::Hit);  // the new entry
}

}  // namespace

TEST_CASE("cache open: an entry of another user, even of this group, is replaced", "[table_cache]") {
    if (geteuid() != 0) {
        WARN("skipped: giving a file to another user needs root");
        return;
    }
    expectReplaced("owned by uid", [](const std::string& e) { REQUIRE(::chown(e.c_str(), geteuid() + 777, getegid()) == 0); });
}

TEST_CASE("cache open: an entry its group can write is replaced", "[table_cache]") {
    expectReplaced("writable by its group", [](const std::string& e) { REQUIRE(::chmod(e.c_str(), 0620) == 0); });
}

TEST_CASE("cache open: an entry longer than its source implies is replaced", "[table_cache]") {
    expectReplaced("bytes, not the", [](const std::string& e) {
        std::vector<unsigned char> bytes = isoplane_test::readBytes(e);
        bytes.push_back(0);
        isoplane_test::writeBytes(e, bytes);
        REQUIRE(::chmod(e.c_str(), 0600) == 0);
    });
}

TEST_CASE("cache open: a source with a new identity gets an entry of its own", "[table_cache]") {
    Cached c;
    const std::string first = Table::open(c.source, Verify::Structure).info().cache_file;
    // The same bytes written again: a new change time, so a new key.
    isoplane_test::writeBytes(c.source, isoplane_test::readBytes(c.source));
    const Table t = Table::open(c.source, Verify::Structure);
    CHECK(t.info().cache == CacheUse::Written);
    CHECK(t.info().cache_file != first);
}

TEST_CASE("cache open: a full open does not share a mapped hit's unverified bytes", "[table_cache]") {
    Cached c;
    const std::vector<LookupResult> expected = everyLookup(Table::open(c.source, Verify::Full, Load::Map, Cache::Off));
    const std::string entry = Table::open(c.source, Verify::Structure).info().cache_file;
    const Table mapped = Table::open(c.source, Verify::Structure);  // held: its bytes stay remembered
    REQUIRE(mapped.info().cache == CacheUse::Hit);
    // Rewrite the entry's geometry in place, its CRC forged back to the directory's, so that only
    // the entry's digest can tell.
    std::vector<unsigned char> bytes = isoplane_test::readBytes(entry);
    SectionRecord rec;
    std::memcpy(&rec, bytes.data() + sizeof(TableFileHeader), sizeof rec);
    REQUIRE(rec.kind == uint32_t(SectionKind::Geometry));
    for (size_t k = 0; k < 64; ++k) bytes[rec.offset + rec.raw_bytes / 2 + k] ^= 0x5a;
    forgeCrc(&bytes[rec.offset], rec.raw_bytes, rec.raw_bytes - 16, rec.raw_crc);
    REQUIRE(crc32(&bytes[rec.offset], rec.raw_bytes) == rec.raw_crc);
    const int fd = ::open(entry.c_str(), O_WRONLY);
    REQUIRE(fd >= 0);
    REQUIRE(::pwrite(fd, bytes.data(), bytes.size(), 0) == ssize_t(bytes.size()));
    ::close(fd);
    const Table full = Table::open(c.source, Verify::Full);
    INFO(full.info().cache_message);
    CHECK(sameLookups(everyLookup(full), expected));
    CHECK(full.info().cache_message.find("replaced") != std::string::npos);
}
