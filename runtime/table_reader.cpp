// SPDX-License-Identifier: BSD-3-Clause
// Reader for table files, format 1.0 (runtime/SPEC.md). Validation order follows the
// spec's "validation" section so that a damaged file reports its first problem.
#include "runtime/table_reader.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zstd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "runtime/crc32.h"
#include "runtime/indexing.h"
#include "runtime/mapped_files.h"
#include "runtime/regular_file.h"
#include "runtime/table_cache.h"

namespace isoplane {
namespace {

[[noreturn]] void fail(const std::string& name, const std::string& problem) {
    throw Error(name + ": " + problem);
}

bool allZero(const uint8_t* p, size_t n) {
    for (size_t i = 0; i < n; ++i)
        if (p[i]) return false;
    return true;
}

// The whole file, mapped (Load::Map) or read into memory (Load::Read).
struct Mapping {
    void* base = MAP_FAILED;
    size_t bytes = 0;
    std::unique_ptr<uint8_t[]> copy;
    int registered = -1;
    SourceIdentity identity;  // the file's, for the cache's memory of what it verified
    ~Mapping() {
        unregisterMappedFile(registered);
        if (base != MAP_FAILED && !copy) munmap(base, bytes);
    }
};

std::shared_ptr<Mapping> mapFile(const std::string& path, Load load) {
    struct stat st {};
    std::string problem;
    const int fd = openRegularFile(path, &st, &problem);
    if (fd < 0) fail(path, problem);
    auto mapping = std::make_shared<Mapping>();
    mapping->bytes = size_t(st.st_size);
    mapping->identity = sourceIdentity(st);
    if (load == Load::Read) {
        mapping->copy.reset(new uint8_t[mapping->bytes + 1]);
        mapping->base = mapping->copy.get();
        size_t done = 0;
        while (done < mapping->bytes) {
            const ssize_t got = pread(fd, mapping->copy.get() + done, mapping->bytes - done, off_t(done));
            if (got < 0 && errno == EINTR) continue;
            if (got <= 0) {
                const int err = errno;
                ::close(fd);
                // Shorter than fstat said: the file shrank between the two, as good as truncated.
                fail(path, got < 0 ? std::string("cannot read the table file: ") + std::strerror(err)
                                   : "shrank while it was being read");
            }
            done += size_t(got);
        }
        ::close(fd);
        return mapping;
    }
    if (mapping->bytes > 0) mapping->base = mmap(nullptr, mapping->bytes, PROT_READ, MAP_PRIVATE, fd, 0);
    ::close(fd);
    if (mapping->bytes > 0 && mapping->base == MAP_FAILED)
        fail(path, std::string("cannot map the table file: ") + std::strerror(errno));
    if (mapping->bytes > 0) mapping->registered = registerMappedFile(mapping->base, mapping->bytes, path);
    return mapping;
}

// Every remap word names a held entry and one of the 48 symmetries, sets the complement only for
// exact96 and leaves bit 31 clear; a scene table may also mark a class absent.
void checkRemapWords(const std::string& path, const TableFileHeader& h, const uint32_t* remap) {
    const bool scene = h.flags & kHeaderFlagSceneSubset;
    const bool complement_allowed = Scheme(h.scheme) == Scheme::Exact96;
    for (uint64_t i = 0; i < h.index_count; ++i) {
        const uint32_t w = remap[i];
        if (w == kRemapMissing && scene) continue;
        std::string problem;
        if (remapReservedBitSet(w)) problem = "sets the reserved bit 31";
        else if (remapClass(w) >= h.entry_count)
            problem = "names entry " + std::to_string(remapClass(w)) + " of " + std::to_string(h.entry_count);
        else if (remapSymmetry(w) >= uint32_t(kSymmetryCount))
            problem = "names symmetry " + std::to_string(remapSymmetry(w)) + " of 48";
        else if (!complement_allowed && remapComplement(w)) problem = "sets the complement bit outside the exact96 scheme";
        if (problem.empty()) continue;
        char hex[16];
        std::snprintf(hex, sizeof hex, "0x%08X", unsigned(w));
        fail(path, "remap word " + std::to_string(i) + " (" + hex + ") is invalid: it " + problem);
    }
}

struct ExpectedSection {
    SectionKind kind;
    uint32_t element_bytes;
    bool required;
};

}  // namespace

std::string sectionKindName(uint32_t kind) {
    switch (SectionKind(kind)) {
        case SectionKind::Geometry: return "geometry";
        case SectionKind::Flags: return "flags";
        case SectionKind::Residual: return "residual";
        case SectionKind::Remap: return "remap";
        case SectionKind::SceneClasses: return "scene-classes";
        case SectionKind::EntryErrors: return "entry-errors";
    }
    return "kind " + std::to_string(kind);
}

uint64_t expectedEntryCount(Scheme scheme, int r) {
    switch (scheme) {
        case Scheme::Full: {
            uint64_t n = 1;
            for (int i = 0; i < 8; ++i) n *= uint64_t(r);
            return n;
        }
        case Scheme::Paper: return paperCount(r);
        case Scheme::Exact48: return burnsideCount48(r);
        case Scheme::Exact96: return burnsideCount96(r);
    }
    return 0;
}

void validateHeader(const TableFileHeader& h, uint64_t file_bytes, const std::string& name) {
    if (std::memcmp(h.magic, kTableMagic, 8) != 0) {
        if (std::memcmp(h.magic, "\x28\xB5\x2F\xFD", 4) == 0)
            fail(name, "is a bare zstd stream, not an isoplane table; tables compress per section inside the file");
        fail(name, "is not an isoplane table file (bad magic; expected \"ISOPLTAB\")");
    }
    if (h.version_major > kTableVersionMajor) {
        std::ostringstream s;
        s << "has table format version " << h.version_major << "." << h.version_minor
          << ", newer than this reader's " << kTableVersionMajor << "." << kTableVersionMinor
          << "; upgrade isoplane or regenerate the table with this version";
        fail(name, s.str());
    }
    if (h.version_major == 0) fail(name, "has table format version 0, which was never released");
    if (h.header_bytes != sizeof(TableFileHeader))
        fail(name, "has a header size of " + std::to_string(h.header_bytes) + " bytes; version 1 headers are 128");
    if (h.header_crc != crc32(&h, offsetof(TableFileHeader, header_crc)))
        fail(name, "has a corrupt header (header checksum mismatch)");
    if (!allZero(h.reserved, sizeof(h.reserved))) fail(name, "has reserved header bytes that are not zero");
    if (h.flags & ~kHeaderFlagSceneSubset) fail(name, "has reserved header flag bits set");
    if (h.generator[sizeof(h.generator) - 1] != 0) fail(name, "has a generator string without a terminating NUL");
    if (h.range < uint32_t(kMinRange) || h.range > uint32_t(kMaxRange))
        fail(name, "has range r = " + std::to_string(h.range) + "; supported ranges are 2..10");
    if (h.method >= kMethodCount) fail(name, "has an unknown fit method " + std::to_string(h.method));
    if (h.scheme > uint8_t(Scheme::Exact96)) fail(name, "has an unknown indexing scheme " + std::to_string(h.scheme));
    if (h.payload_encoding != uint8_t(PayloadEncoding::GeometryF32))
        fail(name, "has an unknown payload encoding " + std::to_string(h.payload_encoding));
    const int r = int(h.range);
    if (!std::isfinite(h.level) || h.level < 0 || h.level > r - 1) {
        std::ostringstream s;
        s << "has level " << h.level << " outside 0..r-1 = 0.." << r - 1;
        fail(name, s.str());
    }
    const Scheme scheme = Scheme(h.scheme);
    if (scheme == Scheme::Exact96 && (r % 2 != 0 || h.level != midpointLevel(r)))
        fail(name, "uses the exact96 scheme, which is valid only for even r at level (r-1)/2");
    const bool scene = h.flags & kHeaderFlagSceneSubset;
    if (scene && scheme != Scheme::Exact48 && scheme != Scheme::Exact96)
        fail(name, "is a scene table with a scheme other than exact48 or exact96");
    const uint64_t full = expectedEntryCount(scheme, r);
    if (scene ? h.entry_count > full : h.entry_count != full) {
        std::ostringstream s;
        s << "holds " << h.entry_count << " entries; scheme " << schemeName(scheme) << " at r = " << r
          << (scene ? " has at most " : " has ") << full;
        fail(name, s.str());
    }
    const bool exact = scheme == Scheme::Exact48 || scheme == Scheme::Exact96;
    const uint64_t index = exact ? paperCount(r) : 0;
    if (h.index_count != index)
        fail(name, "has index count " + std::to_string(h.index_count) + ", expected " + std::to_string(index));
    if (h.section_count == 0 || h.section_count > kMaxSections)
        fail(name, "has " + std::to_string(h.section_count) + " sections; 1.." + std::to_string(kMaxSections) + " allowed");
    const uint64_t directory_end = sizeof(TableFileHeader) + uint64_t(h.section_count) * sizeof(SectionRecord);
    if (file_bytes < directory_end)
        fail(name, "is truncated: " + std::to_string(file_bytes) + " bytes, the section directory ends at " +
                       std::to_string(directory_end));
}

namespace {

// Tier 1: the header, copied out of the file's first 128 bytes.
void readHeader(const Mapping& mapping, const std::string& path, OpenedTableFile& out) {
    out.path = path;
    out.file_bytes = mapping.bytes;
    if (out.file_bytes < sizeof(TableFileHeader))
        fail(path, "is truncated: " + std::to_string(out.file_bytes) + " bytes, a table header needs 128");
    std::memcpy(&out.header, mapping.base, sizeof(TableFileHeader));
    validateHeader(out.header, out.file_bytes, path);
}

constexpr uint64_t kMaxZstdExpansion = uint64_t(1) << 16;  // twice the format's 32768:1, for safety

// Tier 2 for one record on its own: reserved fields, codec, alignment, bounds, sizes.
void checkRecordPlacement(const SectionRecord& rec, const OpenedTableFile& out) {
    const std::string& path = out.path;
    const std::string sname = "section " + sectionKindName(rec.kind);
    const uint64_t directory_end = sizeof(TableFileHeader) + uint64_t(out.header.section_count) * sizeof(SectionRecord);
    if (rec.reserved0 != 0 || !allZero(rec.reserved1, sizeof(rec.reserved1)))
        fail(path, sname + " has reserved bytes that are not zero");
    if (rec.codec > uint16_t(SectionCodec::Zstd)) fail(path, sname + " has an unknown codec " + std::to_string(rec.codec));
    if (rec.offset % kSectionAlignment != 0) fail(path, sname + " does not start at a multiple of 64 bytes");
    if (rec.offset < directory_end) fail(path, sname + " overlaps the header or the directory");
    if (rec.offset > out.file_bytes || rec.stored_bytes > out.file_bytes - rec.offset)
        fail(path, "is truncated: " + sname + " needs bytes up to " + std::to_string(rec.offset + rec.stored_bytes) +
                       ", the file has " + std::to_string(out.file_bytes));
    if (rec.element_bytes == 0 || rec.raw_bytes / rec.element_bytes != rec.element_count ||
        rec.raw_bytes % rec.element_bytes != 0)
        fail(path, sname + " has inconsistent sizes");
    if (rec.codec == uint16_t(SectionCodec::None) && rec.stored_bytes != rec.raw_bytes)
        fail(path, sname + " is uncompressed but its stored and raw sizes differ");
    // A zstd block of 128 KiB takes at least 4 bytes (an RLE block), so no frame expands more
    // than 32768:1; the decode buffer is allocated from raw_bytes, which must be what the stored
    // bytes can hold (an optional section the reader does not know is otherwise unbounded).
    if (rec.codec == uint16_t(SectionCodec::Zstd) && rec.raw_bytes / kMaxZstdExpansion > rec.stored_bytes)
        fail(path, sname + " declares " + std::to_string(rec.raw_bytes) + " decoded bytes, more than its " +
                       std::to_string(rec.stored_bytes) + " zstd bytes can hold");
}

// Tier 2: the directory, each record on its own and against the others and the header.
void readDirectory(const Mapping& mapping, OpenedTableFile& out) {
    const std::string& path = out.path;
    const TableFileHeader& h = out.header;
    out.records.resize(h.section_count);
    std::memcpy(out.records.data(), static_cast<const uint8_t*>(mapping.base) + sizeof(TableFileHeader),
                h.section_count * sizeof(SectionRecord));
    if (crc32(out.records.data(), out.records.size() * sizeof(SectionRecord)) != h.directory_crc)
        fail(path, "has a corrupt section directory (directory checksum mismatch)");

    const Scheme scheme = Scheme(h.scheme);
    const bool exact = scheme == Scheme::Exact48 || scheme == Scheme::Exact96;
    const bool scene = h.flags & kHeaderFlagSceneSubset;
    const ExpectedSection expected[] = {
        {SectionKind::Geometry, sizeof(Isoplane), true},
        {SectionKind::Flags, 1, true},
        {SectionKind::Residual, 4, true},
        {SectionKind::Remap, 4, exact},
        {SectionKind::SceneClasses, 4, scene},
    };
    std::vector<bool> found(6, false);
    for (const SectionRecord& rec : out.records) {
        const std::string sname = "section " + sectionKindName(rec.kind);
        checkRecordPlacement(rec, out);
        for (const SectionRecord& other : out.records) {
            if (&other == &rec) continue;
            if (other.kind == rec.kind) fail(path, "has two " + sectionKindName(rec.kind) + " sections");
            if (rec.offset < other.offset + other.stored_bytes && other.offset < rec.offset + rec.stored_bytes &&
                rec.stored_bytes > 0 && other.stored_bytes > 0)
                fail(path, sname + " overlaps section " + sectionKindName(other.kind));
        }
        bool known = false;
        for (const ExpectedSection& e : expected) {
            if (uint32_t(e.kind) != rec.kind) continue;
            known = true;
            const uint64_t count = e.kind == SectionKind::Remap ? h.index_count : h.entry_count;
            if (rec.element_bytes != e.element_bytes || rec.element_count != count)
                fail(path, sname + " holds " + std::to_string(rec.element_count) + " elements of " +
                               std::to_string(rec.element_bytes) + " bytes; the header implies " +
                               std::to_string(count) + " of " + std::to_string(e.element_bytes));
            found[size_t(e.kind)] = true;
        }
        if (rec.kind == uint32_t(SectionKind::EntryErrors)) {
            if (rec.element_bytes != 4 || h.entry_count == 0 || rec.element_count % h.entry_count != 0)
                fail(path, sname + " is not a whole number of float32 rows per entry");
            known = true;
        }
        if (!known && rec.kind < 0x8000) fail(path, "has an unknown required section (" + sectionKindName(rec.kind) + ")");
    }
    for (const ExpectedSection& e : expected)
        if (e.required && !found[size_t(e.kind)]) fail(path, "lacks its " + sectionKindName(uint32_t(e.kind)) + " section");
}

// Points the table's views at a section's decoded bytes.
void bindSection(const SectionRecord& rec, const uint8_t* data, OpenedTableFile& out) {
    switch (SectionKind(rec.kind)) {
        case SectionKind::Geometry: out.sections.geometry = reinterpret_cast<const Isoplane*>(data); break;
        case SectionKind::Flags: out.sections.flags = data; break;
        case SectionKind::Residual: out.sections.residuals = reinterpret_cast<const float*>(data); break;
        case SectionKind::Remap: out.sections.remap = reinterpret_cast<const uint32_t*>(data); break;
        case SectionKind::SceneClasses: out.sections.scene_classes = reinterpret_cast<const uint32_t*>(data); break;
        case SectionKind::EntryErrors:
            out.sections.entry_errors = reinterpret_cast<const float*>(data);
            out.sections.entry_error_stride = rec.element_count / out.header.entry_count;
            break;
    }
}

bool anyCompressed(const OpenedTableFile& f) {
    for (const SectionRecord& rec : f.records)
        if (rec.codec != uint16_t(SectionCodec::None)) return true;
    return false;
}

// Tier 3 for the stored bytes: their checksum (always for a compressed section, which is read
// whole to decode it anyway).
void checkStoredCrc(const SectionRecord& rec, const uint8_t* stored, Verify verify, const std::string& path) {
    if ((verify == Verify::Full || rec.codec != uint16_t(SectionCodec::None)) && crc32(stored, rec.stored_bytes) != rec.stored_crc)
        fail(path, "section " + sectionKindName(rec.kind) + " is corrupt (stored checksum mismatch)");
}

// Tier 3 and decoding: every section's bytes in place (raw) or decompressed into `decoded`.
// Returns each section's decoded bytes, in directory order.
std::vector<const uint8_t*> decodeSections(const Mapping& mapping, Verify verify, OpenedTableFile& out) {
    const std::string& path = out.path;
    std::vector<const uint8_t*> data_of;
    for (const SectionRecord& rec : out.records) {
        const std::string sname = "section " + sectionKindName(rec.kind);
        const uint8_t* stored = static_cast<const uint8_t*>(mapping.base) + rec.offset;
        checkStoredCrc(rec, stored, verify, path);
        const uint8_t* data = stored;
        if (rec.codec == uint16_t(SectionCodec::Zstd)) {
            const unsigned long long content = ZSTD_getFrameContentSize(stored, rec.stored_bytes);
            if (content != rec.raw_bytes) fail(path, sname + " has a zstd frame whose size disagrees with the directory");
            std::unique_ptr<uint8_t[]> buffer(new uint8_t[rec.raw_bytes + 1]);
            const size_t got = ZSTD_decompress(buffer.get(), rec.raw_bytes, stored, rec.stored_bytes);
            if (ZSTD_isError(got) || got != rec.raw_bytes)
                fail(path, sname + " does not decompress: " + (ZSTD_isError(got) ? ZSTD_getErrorName(got) : "short output"));
            data = buffer.get();
            out.decoded.push_back(std::move(buffer));
        }
        if ((verify == Verify::Full || rec.codec != uint16_t(SectionCodec::None)) && crc32(data, rec.raw_bytes) != rec.raw_crc)
            fail(path, sname + " is corrupt (decoded checksum mismatch)");
        bindSection(rec, data, out);
        data_of.push_back(data);
    }
    return data_of;
}

// The checks of the decoded contents: reserved flag bits (Verify::Full) and remap words.
// `remap_in_memory`: the remap was decompressed at this open, so its words are in memory
// already and checking them is one pass over a buffer just written, reading no extra page. A
// mapped remap is checked only by Verify::Full; the look-up path bounds its words instead
// (runtime/table.cpp), so that Verify::Structure never has to read the whole section.
void checkContents(Verify verify, bool remap_in_memory, OpenedTableFile& out) {
    const TableFileHeader& h = out.header;
    if (verify == Verify::Full) {
        for (uint64_t i = 0; i < h.entry_count; ++i)
            if (out.sections.flags[i] & ~uint8_t(kFlagEmpty | kFlagAmbiguous | kFlagHole))
                fail(out.path, "entry " + std::to_string(i) + " has reserved flag bits set");
    }
    if (out.sections.remap && (verify == Verify::Full || remap_in_memory)) checkRemapWords(out.path, h, out.sections.remap);
}

bool remapCompressed(const OpenedTableFile& f) {
    for (const SectionRecord& rec : f.records)
        if (rec.kind == uint32_t(SectionKind::Remap)) return rec.codec != uint16_t(SectionCodec::None);
    return false;
}

// Tiers 1 and 2 of the bytes `mapping` holds, which the result keeps alive.
OpenedTableFile readStructure(const std::shared_ptr<Mapping>& mapping, const std::string& path) {
    OpenedTableFile out;
    readHeader(*mapping, path, out);
    readDirectory(*mapping, out);
    out.mapping = std::shared_ptr<const void>(mapping, mapping->base);
    return out;
}

// Tier 3 and the content checks, without a cache. Returns each section's decoded bytes.
std::vector<const uint8_t*> decodeAndCheck(const Mapping& mapping, Verify verify, OpenedTableFile& out) {
    std::vector<const uint8_t*> data = decodeSections(mapping, verify, out);
    checkContents(verify, remapCompressed(out), out);
    return data;
}

// Whether the cache may hold a raw copy of this file: only compressed files big enough that
// decoding costs more than mapping (runtime/table_cache.h).
bool worthCaching(const OpenedTableFile& f) {
    uint64_t raw_bytes = 0;
    for (const SectionRecord& rec : f.records) raw_bytes += rec.raw_bytes;
    return anyCompressed(f) && raw_bytes >= kTableCacheMinRawBytes;
}

// A refused or replaced cache entry is something the user must hear of (someone else's file, a
// rewritten entry, a full disk): the message goes to TableInfo::cache_message, for the program
// to show.
void noteCacheProblem(const std::string& message, OpenedTableFile& out) { out.cache_message = message; }

// A cache hit (runtime/table_cache.h): the entry's bytes become the sections' bytes. Under
// Verify::Full only an entry read with its digest checked is used, the source's bytes must hash
// to the digest the entry stores, and the source's stored bytes and the copy's section CRCs are
// checked as decoding would have checked them; a copy failing them is treated as damaged
// (rebuilt), since the copy, not the source, is then at fault.
bool useCacheEntry(const Mapping& source, const TableCacheEntry& entry, const RawCopyLayout& layout, Verify verify,
                   OpenedTableFile& out, bool check_source_digest = true) {
    const uint8_t* base = entry.bytes.get();
    if (verify == Verify::Full && !entry.verified) return false;
    if (verify == Verify::Full && check_source_digest) {
        uint8_t source_digest[32];
        tableCacheSourceDigest(source.base, source.bytes, source_digest);
        if (std::memcmp(source_digest, entry.source_digest, sizeof source_digest) != 0) return false;
    }
    if (verify == Verify::Full) {
        for (const SectionRecord& rec : out.records)
            checkStoredCrc(rec, static_cast<const uint8_t*>(source.base) + rec.offset, verify, out.path);
        for (const SectionRecord& rec : layout.records)
            if (crc32(base + rec.offset, rec.raw_bytes) != rec.raw_crc) return false;
    }
    for (const SectionRecord& rec : layout.records) bindSection(rec, base + rec.offset, out);
    // The copy's remap words were checked when it was written from a decompressed remap, and
    // only this user's cache writes entries (runtime/table_cache.h).
    checkContents(verify, false, out);
    out.cache_mapping = std::shared_ptr<const void>(entry.bytes, entry.bytes.get());
    return true;
}

// The entry another table of this process holds for the same source, when it may serve.
bool useRememberedEntry(const Mapping& source, const RememberedEntry& known, const RawCopyLayout& layout, Verify verify,
                        OpenedTableFile& out) {
    if (!known.bytes || (verify == Verify::Full && !known.verified)) return false;
    TableCacheEntry entry;
    entry.bytes = known.bytes;
    entry.verified = known.verified;
    // A verified entry was checked against the source's digest when it was read, and the source's
    // identity is the same (a change to its bytes would change its change time).
    if (!useCacheEntry(source, entry, layout, verify, out, false)) return false;
    out.cache = CacheUse::Hit;
    out.cache_path = known.path;
    return true;
}

// Cache::Use with the cache on: a hit, or decompressing and writing the entry.
void openThroughCache(const Mapping& source, const TableCacheConfig& config, Verify verify, Load load,
                      OpenedTableFile& out) {
    const RawCopyLayout layout = rawCopyLayout(out.header, out.records);
    RememberedEntry known = rememberedEntry(source.identity);
    if (useRememberedEntry(source, known, layout, verify, out)) return;
    const TableCacheFolder folder(config.folder);
    if (folder.fd() < 0) {
        out.cache = folder.unsafe() ? CacheUse::Refused : CacheUse::Unavailable;
        if (folder.unsafe()) noteCacheProblem(folder.problem(), out);
        else out.cache_message = folder.problem();
        decodeAndCheck(source, verify, out);
        return;
    }
    if (known.key.empty()) known.key = tableCacheKey(source.identity, out.header, out.records);
    const std::string name = tableCacheEntryName(out.path, known.key);
    out.cache_path = folder.path() + "/" + name;
    const TableCacheRead how = verify == Verify::Full ? TableCacheRead::CopyVerified
                               : load == Load::Read   ? TableCacheRead::Copy
                                                      : TableCacheRead::Map;
    const TableCacheEntry entry = readTableCacheEntry(folder, name, known.key, layout, how);
    if (entry.status == TableCacheEntry::Status::Read && useCacheEntry(source, entry, layout, verify, out)) {
        out.cache = CacheUse::Hit;
        rememberEntry(source.identity, RememberedEntry{known.key, out.cache_path, entry.bytes, entry.verified});
        sweepTableCache(folder, config.max_bytes, name);
        return;
    }
    if (entry.status == TableCacheEntry::Status::Read)
        noteCacheProblem("table cache entry '" + out.cache_path +
                             "' does not match its source's SHA-256 or has a section that fails its CRC; replaced",
                         out);
    else if (entry.status != TableCacheEntry::Status::Missing) noteCacheProblem(entry.problem + "; replaced", out);
    const std::vector<const uint8_t*> data = decodeAndCheck(source, verify, out);
    uint8_t source_digest[32];
    tableCacheSourceDigest(source.base, source.bytes, source_digest);
    const std::string problem = writeTableCacheEntry(folder, name, known.key, layout, data, source_digest);
    rememberEntry(source.identity, RememberedEntry{known.key, out.cache_path, nullptr, false});
    out.cache = problem.empty() ? CacheUse::Written : CacheUse::Unavailable;
    if (problem.find("file size limit") != std::string::npos) noteCacheProblem(problem, out);
    else if (!problem.empty()) out.cache_message = problem;
    sweepTableCache(folder, config.max_bytes, name);
}

}  // namespace

OpenedTableFile openTableFile(const std::string& path, Verify verify, Load load, Cache cache) {
    const std::shared_ptr<Mapping> mapping = mapFile(path, load);
    OpenedTableFile out = readStructure(mapping, path);
    const TableCacheConfig config = cache == Cache::Use && worthCaching(out) ? tableCacheConfig() : TableCacheConfig{};
    if (config.enabled) {
        openThroughCache(*mapping, config, verify, load, out);
        return out;
    }
    if (!config.problem.empty()) {
        out.cache = CacheUse::Refused;
        noteCacheProblem(config.problem, out);
    }
    decodeAndCheck(*mapping, verify, out);
    return out;
}

OpenedTableFile openTableMemory(const void* bytes, size_t size, const std::string& name, Verify verify) {
    // A private copy, as Load::Read makes: the sections are used in place and must be aligned
    // for their floats and words (operator new aligns to 16), and the caller's buffer may go.
    auto mapping = std::make_shared<Mapping>();
    mapping->bytes = size;
    mapping->copy.reset(new uint8_t[size + 1]);
    mapping->base = mapping->copy.get();
    if (size > 0) std::memcpy(mapping->copy.get(), bytes, size);
    OpenedTableFile out = readStructure(mapping, name);
    decodeAndCheck(*mapping, verify, out);
    return out;
}

}  // namespace isoplane
