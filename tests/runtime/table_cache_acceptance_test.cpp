// SPDX-License-Identifier: BSD-3-Clause
// What the decompressed-table cache checks before it trusts an entry (runtime/table_cache.h),
// one rule at a time on an entry the cache itself wrote: the entry's owner, its mode, its size,
// the key it is named by (the source's identity, header and directory) and the checksum tier a
// read reached. Each case changes exactly one of these and expects the entry refused (or, for
// the key, named differently); the unchanged entry is read first, so a refusal is the rule's.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <string>
#include <vector>

#include "runtime/table_cache.h"
#include "runtime/table_reader.h"
#include "tablegen/generate.h"
#include "tests/test_util.h"

using namespace isoplane;

namespace {

// A compressed table above the caching threshold, and an entry for it written by the cache's
// own writer into a private folder.
struct WrittenEntry {
    isoplane_test::TempDir dir;
    std::string source = dir.file("isoplane-r6-edge-crossings-exact48-L2.5.iptab");
    std::string folder_path = dir.file("cache");
    OpenedTableFile opened;
    SourceIdentity identity;
    RawCopyLayout layout;
    std::string key, name, path;

    WrittenEntry() {
        generateTableFile(source, Scheme::Exact48, 6, Method::EdgeCrossings, 2.5, 3, 2);
        opened = openTableFile(source, Verify::Full, Load::Read, Cache::Off);
        struct stat st {};
        REQUIRE(::stat(source.c_str(), &st) == 0);
        identity = sourceIdentity(st);
        layout = rawCopyLayout(opened.header, opened.records);
        key = tableCacheKey(identity, opened.header, opened.records);
        name = tableCacheEntryName(source, key);
        const TableCacheFolder folder(folder_path);
        REQUIRE(folder.fd() >= 0);
        std::vector<const uint8_t*> data;
        for (const SectionRecord& rec : opened.records) data.push_back(sectionBytes(rec.kind));
        REQUIRE(writeTableCacheEntry(folder, name, key, layout, data) == "");
        path = folder_path + "/" + name;
    }

    // The decoded bytes of the source's section of this kind.
    const uint8_t* sectionBytes(uint32_t kind) const {
        const TableSections& s = opened.sections;
        switch (SectionKind(kind)) {
            case SectionKind::Geometry: return reinterpret_cast<const uint8_t*>(s.geometry);
            case SectionKind::Flags: return s.flags;
            case SectionKind::Residual: return reinterpret_cast<const uint8_t*>(s.residuals);
            case SectionKind::Remap: return reinterpret_cast<const uint8_t*>(s.remap);
            default: FAIL("unexpected section kind " << kind); return nullptr;
        }
    }

    TableCacheEntry read(TableCacheRead how = TableCacheRead::CopyVerified) const {
        const TableCacheFolder folder(folder_path);
        REQUIRE(folder.fd() >= 0);
        return readTableCacheEntry(folder, name, key, layout, how);
    }
};

}  // namespace

TEST_CASE("cache acceptance: the cache's own entry is read at every tier", "[table_cache]") {
    const WrittenEntry w;
    for (TableCacheRead how : {TableCacheRead::Map, TableCacheRead::Copy, TableCacheRead::CopyVerified}) {
        const TableCacheEntry e = w.read(how);
        INFO("read " << int(how));
        CHECK(e.status == TableCacheEntry::Status::Read);
        CHECK(e.problem == "");
        REQUIRE(e.bytes);
        CHECK(matchesRawCopyLayout(e.bytes.get(), w.layout.file_bytes, w.layout));
    }
}

TEST_CASE("cache acceptance: an entry owned by another user is refused, whatever its group", "[table_cache]") {
    const WrittenEntry w;
    REQUIRE(w.read().status == TableCacheEntry::Status::Read);
    if (geteuid() != 0) {
        WARN("skipped: giving a file to another user needs root");
        return;
    }
    // Another user, this process's own group: only the owner decides.
    REQUIRE(::chown(w.path.c_str(), geteuid() + 4242, getegid()) == 0);
    const TableCacheEntry e = w.read();
    CHECK(e.status == TableCacheEntry::Status::Unsafe);
    CHECK(!e.bytes);
    CHECK(e.problem.find("owned by uid " + std::to_string(geteuid() + 4242)) != std::string::npos);
    CHECK(e.problem.find(w.path) != std::string::npos);
}

TEST_CASE("cache acceptance: an entry its group or others can write is refused", "[table_cache]") {
    for (mode_t mode : {mode_t(0620), mode_t(0602), mode_t(0660)}) {
        const WrittenEntry w;
        REQUIRE(w.read().status == TableCacheEntry::Status::Read);
        REQUIRE(::chmod(w.path.c_str(), mode) == 0);
        INFO("mode " << std::oct << mode);
        const TableCacheEntry e = w.read(TableCacheRead::Map);
        CHECK(e.status == TableCacheEntry::Status::Unsafe);
        CHECK(e.problem.find("writable by its group or by others") != std::string::npos);
        // Readable by others is not writable: still trusted.
        REQUIRE(::chmod(w.path.c_str(), 0644) == 0);
        CHECK(w.read(TableCacheRead::Map).status == TableCacheEntry::Status::Read);
    }
}

TEST_CASE("cache acceptance: an entry longer or shorter than its source implies is damaged", "[table_cache]") {
    for (int delta : {+1, +64, -1}) {
        const WrittenEntry w;
        REQUIRE(w.read().status == TableCacheEntry::Status::Read);
        std::vector<unsigned char> bytes = isoplane_test::readBytes(w.path);
        if (delta > 0) bytes.insert(bytes.end(), size_t(delta), 0);
        else bytes.resize(bytes.size() - size_t(-delta));
        isoplane_test::writeBytes(w.path, bytes);
        REQUIRE(::chmod(w.path.c_str(), 0600) == 0);
        INFO("size change " << delta);
        for (TableCacheRead how : {TableCacheRead::Map, TableCacheRead::Copy, TableCacheRead::CopyVerified}) {
            const TableCacheEntry e = w.read(how);
            CHECK(e.status == TableCacheEntry::Status::Damaged);
            CHECK(!e.bytes);
            CHECK(e.problem.find("bytes, not the") != std::string::npos);
        }
    }
}

TEST_CASE("cache acceptance: the key changes with every part of the source's identity, header and directory",
          "[table_cache]") {
    const WrittenEntry w;
    const std::string base = tableCacheKey(w.identity, w.opened.header, w.opened.records);
    CHECK(base == w.key);
    CHECK(base.size() == 64);
    std::vector<std::string> keys;
    for (int field = 0; field < 7; ++field) {
        SourceIdentity id = w.identity;
        uint64_t* u[] = {&id.device, &id.inode, &id.size};
        int64_t* s[] = {&id.mtime_s, &id.mtime_ns, &id.ctime_s, &id.ctime_ns};
        if (field < 3) *u[field] += 1;
        else *s[field - 3] += 1;
        keys.push_back(tableCacheKey(id, w.opened.header, w.opened.records));
    }
    TableFileHeader header = w.opened.header;
    header.level += 1;
    keys.push_back(tableCacheKey(w.identity, header, w.opened.records));
    // Every CRC and size of every section record is part of the directory.
    for (size_t i = 0; i < w.opened.records.size(); ++i) {
        for (int field = 0; field < 3; ++field) {
            std::vector<SectionRecord> records = w.opened.records;
            if (field == 0) records[i].stored_crc ^= 1;
            if (field == 1) records[i].raw_crc ^= 1;
            if (field == 2) records[i].stored_bytes += 1;
            keys.push_back(tableCacheKey(w.identity, w.opened.header, records));
        }
    }
    for (size_t i = 0; i < keys.size(); ++i) {
        INFO("change " << i);
        CHECK(keys[i] != base);
        CHECK(tableCacheEntryName(w.source, keys[i]) != w.name);
    }
}

TEST_CASE("cache acceptance: only a digest-checked read is marked verified", "[table_cache]") {
    const WrittenEntry w;
    CHECK(w.read(TableCacheRead::CopyVerified).verified);
    CHECK_FALSE(w.read(TableCacheRead::Copy).verified);
    CHECK_FALSE(w.read(TableCacheRead::Map).verified);
    // A flipped byte in the raw copy passes the unverified tiers (same size and layout) and fails
    // the verified one.
    std::vector<unsigned char> bytes = isoplane_test::readBytes(w.path);
    bytes[size_t(w.layout.records.back().offset)] ^= 0x10;
    isoplane_test::writeBytes(w.path, bytes);
    REQUIRE(::chmod(w.path.c_str(), 0600) == 0);
    CHECK(w.read(TableCacheRead::Copy).status == TableCacheEntry::Status::Read);
    CHECK_FALSE(w.read(TableCacheRead::Copy).verified);
    const TableCacheEntry checked = w.read(TableCacheRead::CopyVerified);
    CHECK(checked.status == TableCacheEntry::Status::Damaged);
    CHECK(checked.problem.find("SHA-256") != std::string::npos);
}
