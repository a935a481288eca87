// SPDX-License-Identifier: BSD-3-Clause
// The decompressed-table cache (runtime/table_cache.h) against a hostile cache: other users'
// folders and files, links, relative paths, forged checksums, entries rewritten after the open,
// FIFOs, killed writers' temporaries, the size bound and the file size limit; and entries of
// several digest chunks, and sources rewritten with the same bytes.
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

// Each case must end with the right answers (or a refusal), never with a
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
