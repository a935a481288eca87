// SPDX-License-Identifier: BSD-3-Clause
// The decompressed-table cache (runtime/table_cache.h): a hit answers exactly as decompressing
// does, a damaged or stale cache file is ignored and rewritten, an unwritable folder falls back
// to decompressing, two processes opening at once are safe; and against a hostile cache: other
// users' folders and files, links, relative paths, forged checksums, entries rewritten after
// the open, FIFOs, killed writers' temporaries, the size bound and the file size limit.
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
#include "tests/test_util.h"

using namespace isoplane;

namespace {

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
const std::string& sourceTable() {
    static isoplane_test::TempDir dir;
    static const std::string path = [] {
        const std::string p = dir.file("isoplane-r6-edge-crossings-exact48-L2.5.iptab");
        generateTableFile(p, Scheme::Exact48, 6, Method::EdgeCrossings, 2.5, 3, 2);
        return p;
    }();
    return path;
}

// Every paper-form tuple (so every entry, through the remap) and its look-up.
std::vector<LookupResult> everyLookup(const Table& t) {
    const PaperIndexer paper(t.range());
    std::vector<uint8_t> tuples(8 * paper.entryCount());
    for (uint64_t p = 0; p < paper.entryCount(); ++p) paper.unrank(p, &tuples[8 * p]);
    std::vector<LookupResult> out(paper.entryCount());
    t.lookupFullBatch(tuples.data(), paper.entryCount(), out.data());
    return out;
}

bool sameLookups(const std::vector<LookupResult>& a, const std::vector<LookupResult>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (std::memcmp(&a[i].plane, &b[i].plane, sizeof(Isoplane)) != 0 || a[i].residual != b[i].residual ||
            a[i].flags != b[i].flags || a[i].entry != b[i].entry)
            return false;
    return true;
}

CacheUse openedWith(Verify verify, Load load = Load::Map) {
    return Table::open(sourceTable(), verify, load).info().cache;
}

void corrupt(const std::string& path, uint64_t offset) {
    std::vector<unsigned char> bytes = isoplane_test::readBytes(path);
    REQUIRE(offset < bytes.size());
    bytes[offset] ^= 0x40;
    isoplane_test::writeBytes(path, bytes);
}

}  // namespace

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


// ---- A hostile cache. Each case must end with the right answers (or a refusal), never with a
// planted table's answers, a hang or a signal; the refusals print a message naming the file.

namespace {

struct ChildResult {
    int status;        // exit status, or 128 + the signal
    std::string text;  // its standard error
};

// Runs body (returning an exit status) in a child whose standard error is kept, stopped by
// SIGALRM after 60 s so that a hang is a failure, not a stuck test.
template <class Body>
ChildResult inChildWithErrors(Body body) {
    isoplane_test::TempDir dir;
    const std::string log = dir.file("stderr");
    ChildResult r;
    r.status = isoplane_test::inChild([&] {
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(fd, 2);
        alarm(60);
        return body();
    });
    const auto bytes = isoplane_test::readBytes(log);
    r.text.assign(bytes.begin(), bytes.end());
    return r;
}

// In a child: open the source twice as a renderer would, and exit 0 only when the first open
// did not hit the cache and both answer as the decompressed table (a planted entry's answers
// are exit 5). Each open's cache message goes to standard error.
int openRefusingCache(Verify verify) {
    const std::vector<LookupResult> expected = everyLookup(Table::open(sourceTable(), Verify::Full, Load::Map, Cache::Off));
    for (int open = 0; open < 2; ++open) {
        const Table t = Table::open(sourceTable(), verify);
        std::fprintf(stderr, "%s\n", t.info().cache_message.c_str());
        if (!sameLookups(everyLookup(t), expected)) return 5;
        if (open == 0 && t.info().cache == CacheUse::Hit) return 6;
    }
    return 0;
}

// The genuine entry of sourceTable() made in a fresh folder, then `poisoned`: every area of the
// geometry section zeroed, so that a renderer trusting it draws a blank image. Returns the
// entry's file name (as this build names it).
std::string poisonedEntry(std::vector<unsigned char>& poisoned) {
    isoplane_test::TempDir dir;
    setenv("ISOPLANE_CACHE_DIR", dir.file("genuine").c_str(), 1);
    const std::string cache_file = Table::open(sourceTable(), Verify::Structure).info().cache_file;
    poisoned = isoplane_test::readBytes(cache_file);
    // A raw copy's first section is the geometry: 16-byte entries, the area last.
    SectionRecord rec;
    std::memcpy(&rec, poisoned.data() + sizeof(TableFileHeader), sizeof rec);
    REQUIRE(rec.kind == uint32_t(SectionKind::Geometry));
    for (uint64_t e = 0; e < rec.element_count; ++e) std::memset(&poisoned[rec.offset + 16 * e + 12], 0, 4);
    return cache_file.substr(cache_file.find_last_of('/') + 1);
}

void plant(const std::string& folder, const std::string& name, const std::vector<unsigned char>& bytes) {
    ::mkdir(folder.c_str(), 0700);
    isoplane_test::writeBytes(folder + "/" + name, bytes);
}

// Sets the 4 bytes at `at` so that the CRC-32 of data[0..n) becomes `target`: CRC-32 is affine
// over GF(2), so the 32 bits there solve a 32 x 32 linear system.
void forgeCrc(uint8_t* data, size_t n, size_t at, uint32_t target) {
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

std::vector<std::string> filesIn(const std::string& folder) {
    std::vector<std::string> names;
    if (DIR* d = opendir(folder.c_str())) {
        while (const dirent* e = readdir(d))
            if (e->d_name[0] != '.') names.push_back(e->d_name);
        closedir(d);
    }
    return names;
}

bool anyTemporary(const std::string& folder) {
    for (const std::string& n : filesIn(folder))
        if (n.find(".tmp") != std::string::npos) return true;
    return false;
}

}  // namespace

TEST_CASE("a relative ISOPLANE_CACHE_DIR is refused with a message") {
    isoplane_test::TempDir dir;
    unsetenv("ISOPLANE_TABLE_CACHE");
    const ChildResult r = inChildWithErrors([&] {
        if (chdir(dir.path().c_str()) != 0) return 3;
        setenv("ISOPLANE_CACHE_DIR", "relative-cache", 1);
        return openRefusingCache(Verify::Structure);
    });
    INFO(r.text);
    CHECK(r.status == 0);
    CHECK_THAT(r.text, Catch::Contains("ISOPLANE_CACHE_DIR 'relative-cache' is a relative path"));
    struct stat st {};
    CHECK(::stat(dir.file("relative-cache").c_str(), &st) != 0);
}

TEST_CASE("a cache folder that others can write, or a link to one, is refused with a message") {
    std::vector<unsigned char> poisoned;
    const std::string name = poisonedEntry(poisoned);
    isoplane_test::TempDir dir;
    unsetenv("ISOPLANE_TABLE_CACHE");
    std::string folder = dir.file("cache"), expected_message;
    SECTION("writable by others") {
        plant(folder, name, poisoned);
        REQUIRE(chmod(folder.c_str(), 0777) == 0);
        expected_message = "is writable by its group or by others (mode 0777)";
    }
    SECTION("writable by its group") {
        plant(folder, name, poisoned);
        REQUIRE(chmod(folder.c_str(), 0770) == 0);
        expected_message = "is writable by its group or by others (mode 0770)";
    }
    SECTION("a symbolic link to a folder holding a planted entry") {
        plant(dir.file("elsewhere"), name, poisoned);
        REQUIRE(symlink(dir.file("elsewhere").c_str(), folder.c_str()) == 0);
        expected_message = "is a symbolic link";
    }
    SECTION("owned by another user") {
        if (geteuid() != 0) {
            WARN("skipped: needs root to give a folder to another user");
            SUCCEED();
            return;
        }
        plant(folder, name, poisoned);
        REQUIRE(chown(folder.c_str(), 65534, 65534) == 0);
        REQUIRE(chown((folder + "/" + name).c_str(), 65534, 65534) == 0);
        expected_message = "is owned by uid 65534, not by this user (uid 0)";
    }
    setenv("ISOPLANE_CACHE_DIR", folder.c_str(), 1);
    for (const Verify verify : {Verify::Structure, Verify::Full}) {
        const ChildResult r = inChildWithErrors([&] { return openRefusingCache(verify); });
        INFO(r.text);
        CHECK(r.status == 0);
        CHECK_THAT(r.text, Catch::Contains("table cache: the folder '" + folder + "'") && Catch::Contains(expected_message));
    }
    CHECK(filesIn(dir.file("elsewhere")).size() <= 1);
}

TEST_CASE("a planted entry that is not the user's own, or others can write, is replaced with a message") {
    std::vector<unsigned char> poisoned;
    const std::string name = poisonedEntry(poisoned);
    isoplane_test::TempDir dir;
    const std::string folder = dir.file("cache"), file = folder + "/" + name;
    plant(folder, name, poisoned);
    std::string expected_message;
    SECTION("writable by others") {
        REQUIRE(chmod(file.c_str(), 0666) == 0);
        expected_message = "is writable by its group or by others (mode 0666)";
    }
    SECTION("owned by another user") {
        if (geteuid() != 0) {
            WARN("skipped: needs root to give a file to another user");
            SUCCEED();
            return;
        }
        REQUIRE(chown(file.c_str(), 65534, 65534) == 0);
        expected_message = "is owned by uid 65534";
    }
    setenv("ISOPLANE_CACHE_DIR", folder.c_str(), 1);
    unsetenv("ISOPLANE_TABLE_CACHE");
    const ChildResult r = inChildWithErrors([&] { return openRefusingCache(Verify::Structure); });
    INFO(r.text);
    CHECK(r.status == 0);
    CHECK_THAT(r.text, Catch::Contains(name) && Catch::Contains(expected_message));
    // Replaced by the genuine entry: the next open hits it and answers right.
    struct stat st {};
    REQUIRE(::stat(file.c_str(), &st) == 0);
    CHECK(st.st_uid == geteuid());
    CHECK((st.st_mode & 0077) == 0);
    const Table t = Table::open(sourceTable(), Verify::Structure);
    CHECK(t.info().cache == CacheUse::Hit);
}

TEST_CASE("a victim running as another user is not served an entry planted in a folder it does not own") {
    if (geteuid() != 0) {
        WARN("skipped: needs root to run a victim as nobody");
        SUCCEED();
        return;
    }
    std::vector<unsigned char> poisoned;
    const std::string name = poisonedEntry(poisoned);
    // The attacker (root here) owns a shared folder, readable by all, with a planted entry; the
    // source table is readable by all; the victim runs as nobody.
    isoplane_test::TempDir dir;
    REQUIRE(chmod(dir.path().c_str(), 0755) == 0);
    const std::string source = dir.file("isoplane-r6-edge-crossings-exact48-L2.5.iptab");
    isoplane_test::writeBytes(source, isoplane_test::readBytes(sourceTable()));
    const std::string folder = dir.file("shared-cache");
    plant(folder, name, poisoned);
    REQUIRE(chmod(folder.c_str(), 0755) == 0);
    REQUIRE(chmod((folder + "/" + name).c_str(), 0644) == 0);
    const std::vector<LookupResult> expected = everyLookup(Table::open(source, Verify::Full, Load::Map, Cache::Off));
    const ChildResult r = inChildWithErrors([&] {
        if (setgroups(0, nullptr) != 0 || setgid(65534) != 0 || setuid(65534) != 0) return 3;
        setenv("ISOPLANE_CACHE_DIR", folder.c_str(), 1);
        unsetenv("ISOPLANE_TABLE_CACHE");
        const Table t = Table::open(source, Verify::Structure);
        std::fprintf(stderr, "%s\n", t.info().cache_message.c_str());
        if (!sameLookups(everyLookup(t), expected)) return 5;
        return t.info().cache == CacheUse::Hit ? 6 : 0;
    });
    INFO(r.text);
    CHECK(r.status == 0);
    CHECK_THAT(r.text, Catch::Contains("is owned by uid 0, not by this user (uid 65534)"));
}

// Verify::Structure maps an entry of the user's own folder without hashing it (only the user can
// have written it, runtime/table_cache.h); Verify::Full checks its SHA-256.
TEST_CASE("an entry in the user's own folder with forged CRCs is replaced under Verify::Full") {
    std::vector<unsigned char> poisoned;
    const std::string name = poisonedEntry(poisoned);
    // Forge the geometry section's CRC back to the directory's: 4 bytes of the last entry's
    // normal, so that every CRC of the file, header and directory included, is the genuine one.
    SectionRecord rec;
    std::memcpy(&rec, poisoned.data() + sizeof(TableFileHeader), sizeof rec);
    REQUIRE(rec.kind == uint32_t(SectionKind::Geometry));
    forgeCrc(&poisoned[rec.offset], rec.raw_bytes, rec.raw_bytes - 16, rec.raw_crc);
    REQUIRE(crc32(&poisoned[rec.offset], rec.raw_bytes) == rec.raw_crc);
    for (const Verify verify : {Verify::Full}) {
        isoplane_test::TempDir dir;
        const std::string folder = dir.file("cache");
        plant(folder, name, poisoned);
        setenv("ISOPLANE_CACHE_DIR", folder.c_str(), 1);
        unsetenv("ISOPLANE_TABLE_CACHE");
        const ChildResult r = inChildWithErrors([&] { return openRefusingCache(verify); });
        INFO(r.text);
        CHECK(r.status == 0);
        CHECK_THAT(r.text, Catch::Contains(name) && Catch::Contains("replaced"));
    }
}

// Copied hits: Verify::Full, and Verify::Structure with Load::Read (a Verify::Structure hit with
// Load::Map maps the entry, as an uncompressed table file is mapped).
TEST_CASE("an entry rewritten or truncated after a copied hit changes nothing the table answers") {
    CacheFolder cache;
    const std::vector<LookupResult> expected = everyLookup(Table::open(sourceTable(), Verify::Full, Load::Map, Cache::Off));
    const std::string cache_file = Table::open(sourceTable(), Verify::Structure).info().cache_file;
    for (const bool truncate_it : {false, true})
        for (const Verify verify : {Verify::Structure, Verify::Full}) {
            // An intact entry again (Verify::Full: a mapped hit would not hash the rewritten one).
            Table::open(sourceTable(), Verify::Full);
            const ChildResult r = inChildWithErrors([&] {
                const Table t = Table::open(sourceTable(), verify, verify == Verify::Full ? Load::Map : Load::Read);
                if (t.info().cache != CacheUse::Hit) return 3;
                if (truncate_it) {
                    if (truncate(cache_file.c_str(), 4096) != 0) return 4;
                } else {
                    // In place, as its owner could: the same size, the sections zeroed.
                    const int fd = ::open(cache_file.c_str(), O_WRONLY);
                    const std::vector<char> zeros(1 << 20, 0);
                    if (fd < 0 || pwrite(fd, zeros.data(), zeros.size(), 4096) != ssize_t(zeros.size())) return 4;
                    ::close(fd);
                }
                return sameLookups(everyLookup(t), expected) ? 0 : 5;
            });
            INFO(r.text);
            CHECK(r.status == 0);
        }
}

TEST_CASE("a FIFO under an entry's name neither hangs the open nor stays") {
    CacheFolder cache;
    const std::string cache_file = Table::open(sourceTable(), Verify::Structure).info().cache_file;
    REQUIRE(::unlink(cache_file.c_str()) == 0);
    REQUIRE(mkfifo(cache_file.c_str(), 0600) == 0);
    const ChildResult r = inChildWithErrors([&] { return openRefusingCache(Verify::Structure); });
    INFO(r.text);
    CHECK(r.status == 0);
    CHECK_THAT(r.text, Catch::Contains(cache_file + "' is not a regular file"));
    struct stat st {};
    REQUIRE(::lstat(cache_file.c_str(), &st) == 0);
    CHECK(S_ISREG(st.st_mode));
}

TEST_CASE("a killed first open's temporary is removed by a later open once stale") {
    CacheFolder cache;
    const std::string cache_file = Table::open(sourceTable(), Verify::Structure).info().cache_file;
    // A first open killed while it writes: opens that each write the entry anew until a
    // temporary is seen, then SIGKILL.
    bool left_one = false;
    for (int attempt = 0; attempt < 20 && !left_one; ++attempt) {
        std::fflush(nullptr);
        const pid_t pid = fork();
        if (pid == 0) {
            for (;;) {
                ::unlink(cache_file.c_str());
                Table::open(sourceTable(), Verify::Structure);
            }
        }
        const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
        while (!anyTemporary(cache.folder) && std::chrono::steady_clock::now() < until) {
        }
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
        left_one = anyTemporary(cache.folder);
    }
    REQUIRE(left_one);
    // Minutes later (the modification time set back), another run removes it; a temporary
    // whose writer still runs (this process) stays.
    std::string live;
    for (const std::string& n : filesIn(cache.folder))
        if (n.find(".tmp") != std::string::npos) {
            const timespec old[2] = {{time(nullptr) - 3600, 0}, {time(nullptr) - 3600, 0}};
            REQUIRE(utimensat(AT_FDCWD, (cache.folder + "/" + n).c_str(), old, 0) == 0);
            live = n.substr(0, n.find(".tmp")) + ".tmp-" + std::to_string(getpid()) + "-0123456789abcdef";
        }
    // And one an earlier version's kill left (mkstemp's name, no process id).
    const std::string legacy = cache_file.substr(cache_file.find_last_of('/') + 1) + ".tmpAbC123";
    const timespec old[2] = {{time(nullptr) - 3600, 0}, {time(nullptr) - 3600, 0}};
    for (const std::string& n : {live, legacy}) {
        isoplane_test::writeBytes(cache.folder + "/" + n, {1});
        REQUIRE(utimensat(AT_FDCWD, (cache.folder + "/" + n).c_str(), old, 0) == 0);
    }
    Table::open(sourceTable(), Verify::Structure);
    std::vector<std::string> temporaries;
    for (const std::string& n : filesIn(cache.folder))
        if (n.find(".tmp") != std::string::npos) temporaries.push_back(n);
    CHECK(temporaries == std::vector<std::string>{live});
}

TEST_CASE("the cache folder stays under its size bound, least recently used entries going first") {
    CacheFolder cache;
    isoplane_test::TempDir dir;
    std::vector<std::string> sources;
    for (const Method m : {Method::AllVoxels, Method::EdgeCrossings, Method::SansClamped}) {
        sources.push_back(dir.file(std::string(methodName(m)) + ".iptab"));
        generateTableFile(sources.back(), Scheme::Exact48, 6, m, 2.5, 3, 2);
    }
    // Each entry is 1.27 MB: 3 MiB holds two.
    setenv("ISOPLANE_CACHE_MAX_MB", "3", 1);
    std::vector<std::string> entries;
    for (int i = 0; i < 2; ++i) {
        entries.push_back(Table::open(sources[i], Verify::Structure).info().cache_file);
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    CHECK(Table::open(sources[0], Verify::Structure).info().cache == CacheUse::Hit);  // 0 is now the newer
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    entries.push_back(Table::open(sources[2], Verify::Structure).info().cache_file);
    unsetenv("ISOPLANE_CACHE_MAX_MB");
    struct stat st {};
    CHECK(::stat(entries[0].c_str(), &st) == 0);
    CHECK(::stat(entries[1].c_str(), &st) != 0);
    CHECK(::stat(entries[2].c_str(), &st) == 0);
}

TEST_CASE("a file size limit below the entry's size is a message, not SIGXFSZ, and leaves no temporary") {
    CacheFolder cache;
    const ChildResult r = inChildWithErrors([&] {
        // A program's default: writing the test's tables installed isoplane's own handler.
        signal(SIGXFSZ, SIG_DFL);
        const rlimit limit{512 * 1024, 512 * 1024};
        if (setrlimit(RLIMIT_FSIZE, &limit) != 0) return 3;
        const int status = openRefusingCache(Verify::Structure);
        return status;
    });
    INFO(r.text);
    CHECK(r.status == 0);
    CHECK_THAT(r.text, Catch::Contains("exceeds the file size limit"));
    CHECK(!anyTemporary(cache.folder));
}

TEST_CASE("an entry of several digest chunks reads back as written, and a flipped byte in any chunk is found") {
    isoplane_test::TempDir dir;
    const TableCacheFolder folder(dir.file("cache"));
    REQUIRE(folder.fd() >= 0);
    const OpenedTableFile source = openTableFile(sourceTable(), Verify::Structure);
    // The source's header and directory with sections made large enough for three chunks and a
    // piece: what is checked here is the writer's digest against the reader's, not a table.
    std::vector<SectionRecord> records = source.records;
    records[0].raw_bytes = (uint64_t(9) << 20) + 5;
    const RawCopyLayout layout = rawCopyLayout(source.header, records);
    std::vector<std::vector<uint8_t>> sections;
    std::vector<const uint8_t*> data;
    uint32_t x = 1;
    for (const SectionRecord& rec : layout.records) {
        sections.emplace_back(rec.raw_bytes);
        for (uint8_t& b : sections.back()) b = uint8_t((x = x * 1664525u + 1013904223u) >> 24);
        data.push_back(sections.back().data());
    }
    const std::string key(64, 'a'), name = "big" + std::string(".") + key + ".raw.iptab";
    REQUIRE(writeTableCacheEntry(folder, name, key, layout, data).empty());
    const TableCacheEntry entry = readTableCacheEntry(folder, name, key, layout);
    REQUIRE(entry.status == TableCacheEntry::Status::Read);
    for (size_t i = 0; i < layout.records.size(); ++i)
        CHECK(std::memcmp(entry.bytes.get() + layout.records[i].offset, data[i], layout.records[i].raw_bytes) == 0);
    for (const uint64_t at : {uint64_t(100), (uint64_t(4) << 20) + 3, layout.file_bytes - 1}) {
        const std::string path = folder.path() + "/" + name;
        REQUIRE(writeTableCacheEntry(folder, name, key, layout, data).empty());
        corrupt(path, at);
        const TableCacheEntry damaged = readTableCacheEntry(folder, name, key, layout);
        CHECK(damaged.status == TableCacheEntry::Status::Damaged);
        CHECK_THAT(damaged.problem, Catch::Contains("does not match its SHA-256"));
    }
}

TEST_CASE("a source rewritten with the same bytes, or replaced by a copy, gets an entry of its own") {
    CacheFolder cache;
    isoplane_test::TempDir dir;
    const std::string source = dir.file("isoplane-r6-copy.iptab");
    const std::vector<unsigned char> bytes = isoplane_test::readBytes(sourceTable());
    isoplane_test::writeBytes(source, bytes);
    const Table first = Table::open(source, Verify::Structure);
    REQUIRE(first.info().cache == CacheUse::Written);
    CHECK(Table::open(source, Verify::Structure).info().cache == CacheUse::Hit);
    // The same bytes written again: a new change time, so a new key; nothing here hashes the
    // source, and the entry of the old identity is never offered for it.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    isoplane_test::writeBytes(source, bytes);
    const Table again = Table::open(source, Verify::Structure);
    CHECK(again.info().cache == CacheUse::Written);
    CHECK(again.info().cache_file != first.info().cache_file);
    CHECK(sameLookups(everyLookup(again), everyLookup(Table::open(source, Verify::Full, Load::Map, Cache::Off))));
}
