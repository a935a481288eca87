// SPDX-License-Identifier: BSD-3-Clause
// The table format's golden files keep reading, and every validation path gives its own
// sentence naming the file (files written by make_table_corpus.cpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>

#include "runtime/table_reader.h"
#include "formats/table/table_writer.h"
#include "tablegen/generate.h"
#include "tests/test_util.h"

using namespace isoplane;

namespace {
const std::string kCorpus = std::string(ISOPLANE_SOURCE_DIR) + "/tests/formats/data/table/";

void requireRejected(const std::string& name, const std::string& phrase) {
    const std::string path = kCorpus + name;
    INFO(name);
    REQUIRE_THROWS_WITH(Table::open(path), Catch::Contains(path) && Catch::Contains(phrase));
}
}  // namespace

TEST_CASE("the format 1.0 golden files open, fully verified, and hold today's entries") {
    const SchemeEnumeration e = enumerateScheme(Scheme::Exact48, 2, 1);
    const GeneratedTable fresh = generateTable(e, Method::EdgeCrossings, 0.5, 1);
    for (const char* name : {"good-r2-v1.0.iptab", "good-r2-v1.0-zstd.iptab"}) {
        const Table t = Table::open(kCorpus + name, Verify::Full);
        CHECK(t.info().r == 2);
        CHECK(t.info().method == Method::EdgeCrossings);
        CHECK(t.info().scheme == Scheme::Exact48);
        CHECK(t.info().entries == 22);
        for (uint64_t i = 0; i < 22; ++i) {
            CHECK(std::memcmp(&t.geometry()[i], &fresh.geometry[i], sizeof(Isoplane)) == 0);
            CHECK(t.flags()[i] == fresh.flags[i]);
        }
    }
}

TEST_CASE("today's writer reproduces the golden bytes, but for the generator string") {
    isoplane_test::TempDir dir;
    const SchemeEnumeration e = enumerateScheme(Scheme::Exact48, 2, 1);
    GeneratedTable t = generateTable(e, Method::EdgeCrossings, 0.5, 1);
    std::vector<SectionPayload> sections = tableSections(t);
    writeTableFile(dir.file("x.iptab"), t.params, sections, 0);
    auto mine = isoplane_test::readBytes(dir.file("x.iptab"));
    auto golden = isoplane_test::readBytes(kCorpus + "good-r2-v1.0.iptab");
    REQUIRE(mine.size() == golden.size());
    for (auto* b : {&mine, &golden}) std::memset(b->data() + offsetof(TableFileHeader, generator), 0, 32 + 36 + 4);
    CHECK(mine == golden);
}

TEST_CASE("each damaged file is rejected with its own reason") {
    requireRejected("bad-magic.iptab", "bad magic");
    requireRejected("bare-zstd.iptab", "bare zstd stream");
    requireRejected("newer-major.iptab", "newer than this reader");
    requireRejected("truncated-header.iptab", "truncated");
    requireRejected("truncated-section.iptab", "truncated");
    requireRejected("flipped-byte.iptab", "section geometry is corrupt");
    requireRejected("reserved-bit.iptab", "reserved header flag bits");
    requireRejected("reserved-section-bytes.iptab", "reserved bytes");
    requireRejected("bad-header-crc.iptab", "header checksum");
    requireRejected("inconsistent-entry-count.iptab", "holds 23 entries");
    requireRejected("inconsistent-level.iptab", "level 1.5");
    requireRejected("exact96-odd-range.iptab", "exact96");
    requireRejected("corrupt-zstd-stream.iptab", "section geometry");
    requireRejected("unknown-required-section.iptab", "unknown required section");
}

TEST_CASE("a later minor version with an unknown optional section opens, the section skipped") {
    const Table t = Table::open(kCorpus + "future-minor-optional-section.iptab", Verify::Full);
    CHECK(t.info().entries == 22);
    CHECK(t.entryErrors() == nullptr);
    const Table golden = Table::open(kCorpus + "good-r2-v1.0.iptab");
    for (uint64_t i = 0; i < 22; ++i) CHECK(std::memcmp(&t.geometry()[i], &golden.geometry()[i], sizeof(Isoplane)) == 0);
}

TEST_CASE("Table::openMemory validates bytes as open() validates the file they came from") {
    for (const char* name : {"good-r2-v1.0.iptab", "good-r2-v1.0-zstd.iptab"}) {
        auto bytes = isoplane_test::readBytes(kCorpus + name);
        const Table file = Table::open(kCorpus + name, Verify::Full);
        const Table memory = Table::openMemory(bytes.data(), bytes.size(), Verify::Structure, name);
        std::fill(bytes.begin(), bytes.end(), 0);  // the table holds its own copy
        CHECK(memory.info().entries == 22);
        uint8_t v[8];
        for (int key = 0; key < 256; ++key) {
            for (int k = 0; k < 8; ++k) v[k] = uint8_t(key >> k & 1);
            const LookupResult a = file.lookupFull(v), b = memory.lookupFull(v);
            CHECK(std::memcmp(&a.plane, &b.plane, sizeof(Isoplane)) == 0);
            CHECK(a.entry == b.entry);
        }
    }
    const auto bad = isoplane_test::readBytes(kCorpus + "flipped-byte.iptab");
    REQUIRE_THROWS_WITH(Table::openMemory(bad.data(), bad.size(), Verify::Full, "received.iptab"),
                        Catch::Contains("received.iptab") && Catch::Contains("section geometry is corrupt"));
    REQUIRE_THROWS_WITH(Table::openMemory(nullptr, 0, Verify::Full), Catch::Contains("truncated"));
}

TEST_CASE("a scene table of no class (a scene without surface cells) encodes, opens and answers missing") {
    // Its sections are empty, with no data behind them (found by fuzz_scene_table under UBSan).
    const SchemeEnumeration e = enumerateScheme(Scheme::Exact48, 3, 1);
    GeneratedTable t = generateSceneTable(e, Method::EdgeCrossings, 1, {}, 1);
    for (int zstd : {0, 3}) {
        std::vector<SectionPayload> sections = tableSections(t);
        const std::vector<uint8_t> bytes = encodeTableFile(t.params, sections, zstd);
        const Table table = Table::openMemory(bytes.data(), bytes.size(), Verify::Full, "empty-scene.iptab");
        CHECK(table.info().entries == 0);
        const uint8_t v[8] = {0, 1, 2, 0, 1, 2, 0, 1};
        CHECK((table.lookupFull(v).flags & kFlagMissing) != 0);
    }
}

TEST_CASE("look-ups report only the stored flag bits, never a reserved bit as kFlagMissing") {
    // Verify::Structure does not read the flags section, so a stored byte may carry bit 3
    // (found by fuzz_table_lookup): lookupFull must not turn it into "missing".
    auto bytes = isoplane_test::readBytes(kCorpus + "good-r2-v1.0.iptab");
    auto* h = reinterpret_cast<TableFileHeader*>(bytes.data());
    for (uint32_t i = 0; i < h->section_count; ++i) {
        auto* rec = reinterpret_cast<SectionRecord*>(bytes.data() + 128 + 64 * i);
        if (rec->kind == uint32_t(SectionKind::Flags))
            for (uint64_t k = 0; k < rec->raw_bytes; ++k) bytes[rec->offset + k] |= kFlagMissing | 0xF0;
    }
    const Table t = Table::openMemory(bytes.data(), bytes.size(), Verify::Structure, "flags.iptab");
    uint8_t v[8];
    for (int key = 0; key < 256; ++key) {
        for (int k = 0; k < 8; ++k) v[k] = uint8_t(key >> k & 1);
        const LookupResult r = t.lookupFull(v);
        CHECK((r.flags & ~uint8_t(kFlagEmpty | kFlagAmbiguous | kFlagHole)) == 0);
        CHECK(r.entry < 22);
    }
}

TEST_CASE("missing files, folders and empty files are errors, not crashes") {
    isoplane_test::TempDir dir;
    REQUIRE_THROWS_WITH(Table::open(dir.file("absent.iptab")), Catch::Contains("absent.iptab") && Catch::Contains("cannot open"));
    REQUIRE_THROWS_WITH(Table::open(dir.path()), Catch::Contains("not a regular file"));
    isoplane_test::writeBytes(dir.file("empty.iptab"), {});
    REQUIRE_THROWS_WITH(Table::open(dir.file("empty.iptab")), Catch::Contains("truncated"));
}

TEST_CASE("every single-byte truncation and every flipped header byte is rejected cleanly") {
    const auto good = isoplane_test::readBytes(kCorpus + "good-r2-v1.0-zstd.iptab");
    isoplane_test::TempDir dir;
    const std::string path = dir.file("damaged.iptab");
    for (size_t n = 0; n < good.size(); n += 7) {
        isoplane_test::writeBytes(path, std::vector<unsigned char>(good.begin(), good.begin() + long(n)));
        REQUIRE_THROWS_AS(Table::open(path), Error);
    }
    for (size_t i = 0; i < good.size(); ++i) {
        auto bad = good;
        bad[i] ^= 0x01;
        isoplane_test::writeBytes(path, bad);
        INFO("byte " << i);
        bool rejected = false;
        try {
            Table::open(path, Verify::Full);
        } catch (const Error&) {
            rejected = true;
        }
        // Padding bytes between sections carry no meaning; every other byte is covered by a CRC.
        const bool in_padding = [&] {
            const auto* h = reinterpret_cast<const TableFileHeader*>(good.data());
            for (uint32_t s = 0; s < h->section_count; ++s) {
                const auto* r = reinterpret_cast<const SectionRecord*>(good.data() + 128 + 64 * s);
                if (i >= r->offset && i < r->offset + r->stored_bytes) return false;
            }
            return i >= 128 + 64 * h->section_count;
        }();
        if (!in_padding) REQUIRE(rejected);
    }
}
