// SPDX-License-Identifier: BSD-3-Clause
// Writes the checked-in golden and corrupted table files of tests/formats/data/table/ (format
// 1.0). Run once per format version: make_table_corpus tests/formats/data/table
// Each corrupted file damages one thing and keeps every checksum that would otherwise fire first,
// so that each exercises exactly one validation path.
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "runtime/table_layout.h"
#include "runtime/crc32.h"
#include "tablegen/generate.h"
#include "tests/test_util.h"

using namespace isoplane;
using Bytes = std::vector<unsigned char>;

namespace {

TableFileHeader& header(Bytes& b) { return *reinterpret_cast<TableFileHeader*>(b.data()); }
SectionRecord& record(Bytes& b, int i) { return *reinterpret_cast<SectionRecord*>(b.data() + 128 + 64 * i); }

void fixCrcs(Bytes& b) {
    TableFileHeader& h = header(b);
    h.directory_crc = crc32(b.data() + 128, 64 * h.section_count);
    h.header_crc = crc32(b.data(), 124);
}

void emit(const std::string& dir, const char* name, const Bytes& b) { isoplane_test::writeBytes(dir + "/" + name, b); }

// The golden files: one r = 2 table, uncompressed and zstd-compressed.
void writeGoodTables(const std::string& dir, const GeneratedTable& t) {
    for (int level : {0, 3}) {
        std::vector<SectionPayload> sections = tableSections(t);
        writeTableFile(dir + (level ? "/good-r2-v1.0-zstd.iptab" : "/good-r2-v1.0.iptab"), t.params, sections, level);
    }
}

// The uncompressed golden file with one thing in its header, directory or sections damaged.
void writeDamagedFiles(const std::string& dir, const Bytes& good) {
    Bytes b = good;
    std::memcpy(b.data(), "ISOPLTAC", 8);
    emit(dir, "bad-magic.iptab", b);

    b = good;
    header(b).version_major = 2;
    fixCrcs(b);
    emit(dir, "newer-major.iptab", b);

    emit(dir, "truncated-header.iptab", Bytes(good.begin(), good.begin() + 100));
    emit(dir, "truncated-section.iptab", Bytes(good.begin(), good.end() - 40));

    b = good;
    b[record(b, 0).offset + 5] ^= 0x10;  // a bit of the geometry section
    emit(dir, "flipped-byte.iptab", b);

    b = good;
    header(b).flags |= 0x80;
    fixCrcs(b);
    emit(dir, "reserved-bit.iptab", b);

    b = good;
    record(b, 1).reserved1[3] = 1;
    fixCrcs(b);
    emit(dir, "reserved-section-bytes.iptab", b);

    b = good;
    header(b).generator[3] ^= 1;  // no checksum fixed: the header checksum fires
    emit(dir, "bad-header-crc.iptab", b);

    b = good;
    header(b).entry_count = 23;
    fixCrcs(b);
    emit(dir, "inconsistent-entry-count.iptab", b);

    b = good;
    header(b).level = 1.5;  // outside 0..r-1 for r = 2
    fixCrcs(b);
    emit(dir, "inconsistent-level.iptab", b);

    b = good;
    header(b).scheme = uint8_t(Scheme::Exact96);
    header(b).range = 3;  // exact96 at odd r
    fixCrcs(b);
    emit(dir, "exact96-odd-range.iptab", b);

    b = good;
    std::memcpy(b.data(), "\x28\xB5\x2F\xFD", 4);
    emit(dir, "bare-zstd.iptab", b);
}

// The zstd golden file with a byte of its geometry stream changed, every checksum kept valid.
void writeCorruptZstdStream(const std::string& dir) {
    Bytes z = isoplane_test::readBytes(dir + "/good-r2-v1.0-zstd.iptab");
    z[record(z, 0).offset + record(z, 0).stored_bytes / 2] ^= 0x55;
    SectionRecord& rec = record(z, 0);
    rec.stored_crc = crc32(z.data() + rec.offset, rec.stored_bytes);  // get past the stored CRC
    fixCrcs(z);
    emit(dir, "corrupt-zstd-stream.iptab", z);
}

// Forward compatibility (SPEC.md 4.1): a later minor version may add optional sections (kind >=
// 0x8000), which a 1.0 reader skips; an unknown kind below 0x8000 is refused.
void writeFutureSectionFiles(const std::string& dir, const GeneratedTable& t) {
    for (const uint32_t kind : {0x8F00u, 0x0042u}) {
        std::vector<SectionPayload> sections = tableSections(t);
        const uint32_t extra[4] = {1, 2, 3, 4};
        SectionPayload future;
        future.kind = SectionKind(kind);
        future.element_bytes = 4;
        future.element_count = 4;
        future.data = extra;
        sections.push_back(std::move(future));
        const std::string name = kind >= 0x8000 ? "/future-minor-optional-section.iptab" : "/unknown-required-section.iptab";
        writeTableFile(dir + name, t.params, sections, 0);
        Bytes f = isoplane_test::readBytes(dir + name);
        header(f).version_minor = 1;
        fixCrcs(f);
        isoplane_test::writeBytes(dir + name, f);
    }
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fputs("usage: make_table_corpus DIR\n", stderr);
        return 2;
    }
    const std::string dir = argv[1];
    const SchemeEnumeration e = enumerateScheme(Scheme::Exact48, 2, 1);
    GeneratedTable t = generateTable(e, Method::EdgeCrossings, 0.5, 1);
    writeGoodTables(dir, t);
    writeDamagedFiles(dir, isoplane_test::readBytes(dir + "/good-r2-v1.0.iptab"));
    writeCorruptZstdStream(dir);
    writeFutureSectionFiles(dir, t);
    std::puts("corpus written");
    return 0;
}
