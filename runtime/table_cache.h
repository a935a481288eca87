// The decompressed-table cache: a folder of raw copies of compressed table files, so that a
// renderer pays zstd once per table instead of on every start, while the shipped files (and
// their checksums in tables/MANIFEST.tsv) stay compressed.
//
// A cache file is itself a valid table file (runtime/SPEC.md): the source's header and
// directory with every section stored raw (codec 0, stored CRC = raw CRC), laid out as a writer
// lays out an uncompressed table. Its name carries the source's header and directory CRCs, which
// cover every section's stored and decoded CRC, so the key is the source's content, never its
// path's modification time. A cache file is used only when its header, directory and size are
// byte for byte what rawCopyLayout() derives from the source's (validated) header and directory:
// a truncated, damaged or stale file is ignored and replaced. Section contents are not read to
// check them under Verify::Structure, the same contract as an uncompressed table file; under
// Verify::Full their CRCs are checked, and a mismatch also means "rebuild".
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/table_layout.h"

namespace isoplane {

// Tables whose sections decode to fewer bytes than this are not cached: zstd decodes them in
// well under a millisecond, and a cache file per small table would only fill the folder.
constexpr uint64_t kTableCacheMinRawBytes = 1u << 20;

// The cache folder: $ISOPLANE_CACHE_DIR, else $XDG_CACHE_HOME/isoplane, else
// $HOME/.cache/isoplane. Empty when the cache is switched off ($ISOPLANE_TABLE_CACHE is "0",
// "off", "no" or "false") or no folder can be named.
std::string tableCacheFolder();

// <folder>/<source file name without .iptab>.<header CRC><directory CRC>.raw.iptab
std::string tableCachePath(const std::string& folder, const std::string& source_path, const TableFileHeader& source);

// The header and directory of the raw copy of a source with this header and directory.
struct RawCopyLayout {
    TableFileHeader header{};
    std::vector<SectionRecord> records;
    uint64_t file_bytes = 0;
};
RawCopyLayout rawCopyLayout(const TableFileHeader& source, const std::vector<SectionRecord>& source_records);

// Whether `bytes` (a file of `size` bytes) begins with exactly layout's header and directory and
// has exactly its size. Reads only the header and directory.
bool matchesRawCopyLayout(const void* bytes, uint64_t size, const RawCopyLayout& layout);

// Writes the raw copy, section i's decoded bytes at section_data[i], to `path` atomically: a
// temporary file in the same folder (created if missing), fsync, rename. Concurrent writers of
// one path are safe, the last rename wins and every reader sees a whole file. Returns false
// (leaving nothing behind) when the folder cannot be created or written, e.g. read-only.
bool writeRawCopy(const std::string& path, const RawCopyLayout& layout, const std::vector<const uint8_t*>& section_data);

}  // namespace isoplane
