// SPDX-License-Identifier: BSD-3-Clause
// The decompressed-table cache (runtime/table_cache.h): a hit answers exactly as decompressing
// does, a damaged or stale cache file is ignored and rewritten, an unwritable folder falls back
// to decompressing, two processes opening at once are safe. A hostile cache is
// table_cache_hostile_test.cpp's.
#include <catch2/catch.hpp>

#include <dirent.h>
#include <fcntl.h>
#include <grp.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "runtime/crc32.h"
#include "runtime/indexing.h"
#include "runtime/table_cache.h"
#include "runtime/table_reader.h"
#include "tablegen/generate.h"
#include "tests/runtime/table_cache_test_util.h"
#include "tests/test_util.h"

using namespace isoplane;
using namespace table_cache_test;

TEST_CASE("a cache hit answers every look-up exactly as decompressing does") {
    CacheFolder cache;
    const Table plain = Table::open(sourceTable(), Verify::Full, Load::Map, Cache::Off);
    CHECK(plain.info().cache == CacheUse::None);
    const std::vector<LookupResult> expected = everyLookup(plain);

    const Table first = Table::open(sourceTable(), Verify::Structure);
    CHECK(first.info().cache == CacheUse::Written);
    CHECK(first.info().cache_file.rfind(cache.folder + "/isoplane-r6-edge-crossings-exact48-L2.5.", 0) == 0);
    for (const Verify verify : {Verify::Structure, Verify::Full})
        for (const Load load : {Load::Map, Load::Read}) {
            const Table hit = Table::open(sourceTable(), verify, load);
            REQUIRE(hit.info().cache == CacheUse::Hit);
            CHECK(sameLookups(everyLookup(hit), expected));
            const TableInfo& a = hit.info();
            const TableInfo& b = plain.info();
            CHECK((a.r == b.r && a.level == b.level && a.method == b.method && a.scheme == b.scheme &&
                   a.entries == b.entries && a.index_entries == b.index_entries && a.generator == b.generator));
            CHECK(std::memcmp(hit.geometry(), plain.geometry(), a.entries * sizeof(Isoplane)) == 0);
            CHECK(std::memcmp(hit.flags(), plain.flags(), a.entries) == 0);
            CHECK(std::memcmp(hit.residuals(), plain.residuals(), a.entries * sizeof(float)) == 0);
            CHECK(std::memcmp(hit.remap(), plain.remap(), a.index_entries * sizeof(uint32_t)) == 0);
        }
    // The cache file is itself a valid, uncompressed table file.
    const Table copy = Table::open(first.info().cache_file, Verify::Full, Load::Map, Cache::Off);
    CHECK(copy.info().cache == CacheUse::None);
    CHECK(sameLookups(everyLookup(copy), expected));
}

TEST_CASE("a damaged, truncated or stale cache file is ignored and rewritten") {
    CacheFolder cache;
    const std::vector<LookupResult> expected = everyLookup(Table::open(sourceTable(), Verify::Full, Load::Map, Cache::Off));
    const std::string cache_file = Table::open(sourceTable(), Verify::Structure).info().cache_file;
    const uint64_t size = isoplane_test::readBytes(cache_file).size();

    SECTION("truncated") {
        REQUIRE(truncate(cache_file.c_str(), off_t(size - 1)) == 0);
        CHECK(openedWith(Verify::Structure) == CacheUse::Written);
    }
    SECTION("empty") {
        REQUIRE(truncate(cache_file.c_str(), 0) == 0);
        CHECK(openedWith(Verify::Structure) == CacheUse::Written);
    }
    SECTION("longer than its sections") {
        std::vector<unsigned char> bytes = isoplane_test::readBytes(cache_file);
        bytes.push_back(0);
        isoplane_test::writeBytes(cache_file, bytes);
        CHECK(openedWith(Verify::Structure) == CacheUse::Written);
    }
    SECTION("a flipped header byte") {
        corrupt(cache_file, 20);  // the method
        CHECK(openedWith(Verify::Structure) == CacheUse::Written);
    }
    SECTION("a flipped directory byte") {
        corrupt(cache_file, 128 + 48);  // the first section's raw CRC
        CHECK(openedWith(Verify::Structure) == CacheUse::Written);
    }
    SECTION("another table's raw copy under this name") {
        isoplane_test::TempDir other;
        const std::string other_path = other.file("other.iptab");
        generateTableFile(other_path, Scheme::Exact48, 6, Method::AllVoxels, 2.5, 3, 2);
        const std::string other_cache = Table::open(other_path, Verify::Structure).info().cache_file;
        REQUIRE(std::rename(other_cache.c_str(), cache_file.c_str()) == 0);
        CHECK(openedWith(Verify::Structure) == CacheUse::Written);
    }
    SECTION("a flipped byte inside a section: Verify::Full's digest finds it") {
        corrupt(cache_file, size - 72);
        const Table full = Table::open(sourceTable(), Verify::Full);
        CHECK(full.info().cache == CacheUse::Written);
        CHECK(sameLookups(everyLookup(full), expected));
    }
    SECTION("a wrong source digest: Verify::Full finds it, Verify::Structure does not read it") {
        corrupt(cache_file, size - 1);
        CHECK(openedWith(Verify::Structure) == CacheUse::Hit);
        const Table full = Table::open(sourceTable(), Verify::Full);
        CHECK(full.info().cache == CacheUse::Written);
        CHECK_THAT(full.info().cache_message, Catch::Contains("does not match its source's SHA-256"));
        CHECK(sameLookups(everyLookup(full), expected));
    }
    SECTION("a second hard link to the entry") {
        const std::string other = cache_file.substr(0, cache_file.find_last_of('/')) + "/second-name";
        REQUIRE(::link(cache_file.c_str(), other.c_str()) == 0);
        const Table t = Table::open(sourceTable(), Verify::Structure);
        CHECK(t.info().cache == CacheUse::Written);
        CHECK_THAT(t.info().cache_message, Catch::Contains("has 2 hard links, not 1"));
        ::unlink(other.c_str());
    }
    // Rewritten whole: the next open of any kind hits, and answers as decompressing does.
    const Table after = Table::open(sourceTable(), Verify::Full);
    CHECK(after.info().cache == CacheUse::Hit);
    CHECK(sameLookups(everyLookup(after), expected));
}

TEST_CASE("an unwritable cache folder falls back to decompressing in memory") {
    isoplane_test::TempDir dir;
    const std::vector<LookupResult> expected = everyLookup(Table::open(sourceTable(), Verify::Full, Load::Map, Cache::Off));
    unsetenv("ISOPLANE_TABLE_CACHE");

    SECTION("a folder that cannot be created (below a regular file)") {
        isoplane_test::writeBytes(dir.file("file"), {1});
        setenv("ISOPLANE_CACHE_DIR", dir.file("file/cache").c_str(), 1);
        const Table t = Table::open(sourceTable(), Verify::Structure);
        CHECK(t.info().cache == CacheUse::Unavailable);
        CHECK(sameLookups(everyLookup(t), expected));
    }
    SECTION("a read-only folder") {
        // Mode 0500 stops everyone but root, and CI runs as root; /proc refuses new files to all.
        const std::string folder = geteuid() == 0 ? std::string("/proc") : dir.file("readonly");
        if (geteuid() != 0) REQUIRE(mkdir(folder.c_str(), 0500) == 0);
        setenv("ISOPLANE_CACHE_DIR", folder.c_str(), 1);
        const Table t = Table::open(sourceTable(), Verify::Structure);
        CHECK(t.info().cache == CacheUse::Unavailable);
        CHECK(sameLookups(everyLookup(t), expected));
        if (geteuid() != 0) chmod(folder.c_str(), 0700);
    }
    // No temporary file is left behind.
    CHECK(isoplane_test::runCommand("find '" + dir.path() + "' -name '*.tmp*' | grep -q .").status != 0);
}

TEST_CASE("the cache can be switched off by the environment and by the open option") {
    CacheFolder cache;
    setenv("ISOPLANE_TABLE_CACHE", "off", 1);
    CHECK(openedWith(Verify::Structure) == CacheUse::None);
    unsetenv("ISOPLANE_TABLE_CACHE");
    CHECK(Table::open(sourceTable(), Verify::Structure, Load::Map, Cache::Off).info().cache == CacheUse::None);
    struct stat st {};
    CHECK(::stat(cache.folder.c_str(), &st) != 0);  // nothing was written

    // Small tables decode in well under a millisecond and are not cached.
    const std::string small = cache.dir.file("r4.iptab");
    generateTableFile(small, Scheme::Exact48, 4, Method::EdgeCrossings, 1.5, 3, 1);
    CHECK(Table::open(small, Verify::Structure).info().cache == CacheUse::None);
    // Nor are uncompressed ones, which are mapped in place already.
    const std::string raw = cache.dir.file("raw.iptab");
    generateTableFile(raw, Scheme::Exact48, 6, Method::EdgeCrossings, 2.5, 0, 2);
    CHECK(Table::open(raw, Verify::Structure).info().cache == CacheUse::None);
}

TEST_CASE("two processes opening, rewriting and removing the cache at once stay correct") {
    CacheFolder cache;
    const std::vector<LookupResult> expected = everyLookup(Table::open(sourceTable(), Verify::Full, Load::Map, Cache::Off));
    std::fflush(nullptr);
    pid_t children[2];
    for (int c = 0; c < 2; ++c) {
        children[c] = fork();
        if (children[c] == 0) {
            for (int i = 0; i < 12; ++i) {
                const Table t = Table::open(sourceTable(), i % 3 == 2 ? Verify::Full : Verify::Structure);
                if (t.info().cache == CacheUse::Unavailable || t.info().cache == CacheUse::None) _exit(3);
                if (!sameLookups(everyLookup(t), expected)) _exit(4);
                // Removing the file under the other process's mapping must not disturb it.
                if (c == 1 && i % 4 == 1) ::unlink(t.info().cache_file.c_str());
            }
            _exit(0);
        }
    }
    for (const pid_t pid : children) {
        int status = 0;
        waitpid(pid, &status, 0);
        CHECK(WIFEXITED(status));
        CHECK(WEXITSTATUS(status) == 0);
    }
    const Table after = Table::open(sourceTable(), Verify::Full);
    CHECK(after.info().cache != CacheUse::Unavailable);
    CHECK(sameLookups(everyLookup(after), expected));
    CHECK(isoplane_test::runCommand("find '" + cache.folder + "' -name '*.tmp*' | grep -q .").status != 0);
}
