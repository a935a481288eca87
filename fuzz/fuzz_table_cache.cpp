// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target for the table cache's entry reader (runtime/table_cache.cpp): any bytes in
// an entry file must be refused (damaged, unsafe) or read and then answer look-ups, never a
// crash, a hang or a read past the buffer. The input is the entry's table bytes; the raw-copy
// layout a source would imply is taken from the input's own header and directory, so that
// inputs reach past the layout check. Its first byte chooses whether the harness appends the
// right digest (the bytes then reach the table reader) or leaves the input as it is (the digest
// check refuses nearly all). The seeds begin with that byte. Every input is also read as a
// Verify::Structure hit reads it, mapped without its digest, which must then pass the layout
// check and answer look-ups just as safely.
#include <sys/stat.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "fuzz/fuzz_util.h"
#include "runtime/isoplane.h"
#include "runtime/table_cache.h"
#include "runtime/table_reader.h"

using namespace isoplane;

namespace {

const TableCacheFolder& folder() {
    static const std::string path = fuzz::privateDir() + "/cache";
    static const TableCacheFolder f(path);
    if (f.fd() < 0) __builtin_trap();
    return f;
}

// The layout the input's header and directory imply, as a validated source's would.
bool layoutOf(const uint8_t* data, size_t size, RawCopyLayout* layout) {
    if (size < sizeof(TableFileHeader)) return false;
    TableFileHeader header;
    std::memcpy(&header, data, sizeof header);
    try {
        validateHeader(header, size, "fuzz");
    } catch (const Error&) {
        return false;
    }
    std::vector<SectionRecord> records(header.section_count);
    std::memcpy(records.data(), data + sizeof header, records.size() * sizeof(SectionRecord));
    for (const SectionRecord& rec : records)
        if (rec.raw_bytes > (1u << 20)) return false;
    *layout = rawCopyLayout(header, records);
    // Files of a few MB per input would leave the fuzzer a few runs a second; chunks beyond the
    // first are the unit tests' (tests/runtime/table_cache_test.cpp).
    return layout->file_bytes <= (1u << 20);
}

void lookups(const uint8_t* bytes, uint64_t size) {
    try {
        const Table table = Table::openMemory(bytes, size, Verify::Full, "fuzz-entry");
        uint8_t v[8];
        for (int t = 0; t < 32; ++t) {
            for (int k = 0; k < 8; ++k) v[k] = uint8_t((t * 7 + k * 13) % table.range());
            const LookupResult full = table.lookupFull(v);
            if (!(full.flags & kFlagMissing) && full.entry >= table.info().entries) __builtin_trap();
        }
    } catch (const Error&) {
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) return 0;
    const bool add_digest = data[0] & 1;
    ++data, --size;
    RawCopyLayout layout;
    if (!layoutOf(data, size, &layout)) return 0;
    const std::string key = "fuzz-key";
    std::vector<uint8_t> file(data, data + size);
    if (add_digest) {
        // The layout's header and directory, the input's section bytes, the right size.
        file.resize(layout.file_bytes, 0);
        std::memcpy(file.data(), &layout.header, sizeof(TableFileHeader));
        std::memcpy(file.data() + sizeof(TableFileHeader), layout.records.data(),
                    layout.records.size() * sizeof(SectionRecord));
        uint8_t digest[32];
        tableCacheEntryDigest(key, file.data(), file.size(), digest);
        file.insert(file.end(), digest, digest + 32);
        file.insert(file.end(), kTableCacheSourceDigestBytes, 0);
    }
    const std::string name = "entry.raw.iptab";
    const TableCacheFolder& cache = folder();
    fuzz::writeInput("cache/" + name, file.data(), file.size());
    ::chmod((fuzz::privateDir() + "/cache/" + name).c_str(), 0600);
    const TableCacheEntry entry = readTableCacheEntry(cache, name, key, layout);
    if (entry.status == TableCacheEntry::Status::Read) {
        if (!matchesRawCopyLayout(entry.bytes.get(), layout.file_bytes, layout)) __builtin_trap();
        lookups(entry.bytes.get(), layout.file_bytes);
    } else if (add_digest && entry.status == TableCacheEntry::Status::Missing) {
        __builtin_trap();
    }
    // A Verify::Structure hit: mapped, no digest, the same layout check.
    const TableCacheEntry mapped = readTableCacheEntry(cache, name, key, layout, TableCacheRead::Map);
    if (mapped.status == TableCacheEntry::Status::Read) {
        if (!matchesRawCopyLayout(mapped.bytes.get(), layout.file_bytes, layout)) __builtin_trap();
        lookups(mapped.bytes.get(), layout.file_bytes);
    }
    return 0;
}
