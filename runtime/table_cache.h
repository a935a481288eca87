// SPDX-License-Identifier: BSD-3-Clause
// The decompressed-table cache: a folder of raw copies of compressed table files, so that a
// renderer pays zstd once per table instead of on every start, while the shipped files (and
// their checksums in tables/MANIFEST.tsv) stay compressed.
//
// Trust. The folder and every file in it must belong to the effective user and be writable by
// nobody else; the folder is opened without following a symbolic link and every entry is
// reached relative to that open folder, so a folder or file another user planted, a folder
// swapped for a link, or a FIFO under an entry's name is refused with a message (and an unsafe
// entry inside a safe folder is replaced). Inside such a folder only the user's own processes can
// create or change a file, and the cache itself only ever renames complete entries into place,
// so an entry that passes those checks is one this user's cache wrote (an attacker running as
// the user is beyond what any per-user cache can stop).
//
// Keys. An entry is named by the SHA-256 of the cache's layout version, the source file's
// identity (device, inode, size, modification and change times to the nanosecond) and its
// header and directory (every section's CRCs): any change to the source's bytes changes its
// change time, which no user can set, so a source rewritten, replaced or crafted never shares an
// entry with the file an entry was made from, and naming a hit costs no read of the source.
//
// An entry is the raw copy (below), a 32-byte SHA-256 of the key and those bytes, and the 32-byte
// source digest (tableCacheSourceDigest) of the bytes it was decoded from.
//
// Hits. Under Verify::Structure a hit maps the entry privately and read-only after those
// checks and checks its size, header and directory against what the source implies
// (Load::Read copies it into private memory instead). Under Verify::Full the whole entry is read
// into private anonymous memory and its trailing SHA-256 checked on what was read, and the
// source's bytes are hashed and compared with the source digest the entry stores, so no rewrite
// of the entry during or after the open, and no source whose bytes differ, changes the table.
//
// The raw copy is the source's header and directory with every section stored raw (codec 0,
// stored CRC = raw CRC), laid out as a writer lays out an uncompressed table (runtime/SPEC.md).
// It is used only when its header, directory and size are byte for byte what rawCopyLayout()
// derives from the source's validated header and directory.
//
// Housekeeping: entries are written to temporaries named by process id and random, created 0600
// whatever the umask; a temporary whose writer is gone and that has not changed for
// kTableCacheStaleSeconds is removed by the next open. The folder is kept under a size bound
// by removing the least recently used entries (a hit sets the entry's modification time).
// Within a process, a source opened again while a table still holds its entry shares that
// entry's memory, which costs neither a read nor a hash.
#pragma once

#include <sys/stat.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "runtime/isoplane.h"
#include "runtime/table_layout.h"

namespace isoplane {

// Tables whose sections decode to fewer bytes than this are not cached: zstd decodes them in
// well under a millisecond, and a cache file per small table would only fill the folder.
constexpr uint64_t kTableCacheMinRawBytes = 1u << 20;
// The default size bound (ISOPLANE_CACHE_MAX_MB, TableCacheSettings::max_bytes): the three
// standard r = 10 tables (63 MB each) and everything below them.
constexpr uint64_t kTableCacheDefaultMaxBytes = uint64_t(1) << 30;
// A temporary unchanged this long whose writer is gone is a kill's leftover: writing the largest
// entry takes about a second.
constexpr int kTableCacheStaleSeconds = 10 * 60;
// The digest after the raw copy in an entry file, and the source's digest after that.
constexpr uint64_t kTableCacheDigestBytes = 32;
constexpr uint64_t kTableCacheSourceDigestBytes = 32;

// The settings in force: setTableCacheSettings()'s, else the environment's
// (ISOPLANE_TABLE_CACHE=0|off|no|false, ISOPLANE_CACHE_DIR, ISOPLANE_CACHE_MAX_MB, XDG_CACHE_HOME,
// HOME). `problem` is set, and `enabled` false, when the folder named is unusable as named (a
// relative ISOPLANE_CACHE_DIR, no HOME): a sentence saying so.
struct TableCacheConfig {
    bool enabled = false;
    std::string folder;
    uint64_t max_bytes = kTableCacheDefaultMaxBytes;
    std::string problem;
};
TableCacheConfig tableCacheConfig();

// The folder of tableCacheConfig(), or "" when the cache is off or unusable.
std::string tableCacheFolder();

// The cache folder, created (0700, parents too) if missing and opened for the entries.
class TableCacheFolder {
public:
    // Never throws: on failure fd() is -1 and problem() a sentence naming the folder; unsafe()
    // tells a folder that must not be trusted (not absolute, a symbolic link, not a folder,
    // owned by another user, writable by its group or others) from one that cannot be made.
    explicit TableCacheFolder(const std::string& path);
    ~TableCacheFolder();
    TableCacheFolder(const TableCacheFolder&) = delete;
    TableCacheFolder& operator=(const TableCacheFolder&) = delete;
    int fd() const { return fd_; }
    const std::string& path() const { return path_; }
    const std::string& problem() const { return problem_; }
    bool unsafe() const { return unsafe_; }

private:
    void open();
    std::string path_;
    std::string problem_;
    bool unsafe_ = false;
    int fd_ = -1;
};

// A source file as fstat saw it: any change to the file's bytes changes its ctime (which no
// user can set), so an unchanged identity means unchanged bytes.
struct SourceIdentity {
    uint64_t device = 0, inode = 0, size = 0;
    int64_t mtime_s = 0, mtime_ns = 0, ctime_s = 0, ctime_ns = 0;
};
SourceIdentity sourceIdentity(const struct stat& st);

// The key of a source with this identity, header and directory (as the file holds them): 64 hex
// digits.
std::string tableCacheKey(const SourceIdentity& source, const TableFileHeader& header,
                          const std::vector<SectionRecord>& records);
// The digest of a source's bytes an entry stores: the chunked SHA-256 (below) of them with the
// layout version in place of a key.
void tableCacheSourceDigest(const void* source_bytes, uint64_t size, uint8_t out[32]);
// The entry's file name in the folder: <source name without .iptab>.<key>.raw.iptab.
std::string tableCacheEntryName(const std::string& source_path, const std::string& key);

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

// How a hit reaches the entry's bytes: mapped privately (Verify::Structure), copied into private
// memory (Load::Read), or copied and its digest checked (Verify::Full).
enum class TableCacheRead { Map, Copy, CopyVerified };

// An entry's bytes (read-only, page-aligned).
struct TableCacheEntry {
    enum class Status { Missing, Read, Unsafe, Damaged };
    Status status = Status::Missing;
    std::shared_ptr<const uint8_t> bytes;  // the raw copy, layout.file_bytes bytes (Read only)
    uint8_t source_digest[32] = {};        // the stored tableCacheSourceDigest (Read only)
    bool verified = false;                 // read as CopyVerified
    std::string problem;                   // Unsafe, Damaged: a sentence naming the file
};
// Unsafe: not a regular file (a FIFO is never waited on), a link (symbolic, or a second hard
// link), another user's, writable by others. Damaged: the wrong size, a short read, a layout
// mismatch, and under CopyVerified a digest mismatch. On Read the entry's modification time is
// set to now (its place in the LRU order).
TableCacheEntry readTableCacheEntry(const TableCacheFolder& folder, const std::string& name, const std::string& key,
                                    const RawCopyLayout& layout, TableCacheRead how = TableCacheRead::CopyVerified);

// The digest an entry ends with: SHA-256(key || SHA-256(chunk 0) || SHA-256(chunk 1) || ...) over
// the raw copy's 4 MiB chunks (the last one shorter), which a hit hashes on several cores.
void tableCacheEntryDigest(const std::string& key, const uint8_t* raw_copy, uint64_t size, uint8_t out[32]);

// Writes an entry, section i's decoded bytes at section_data[i] and the source's digest
// (tableCacheSourceDigest; zeros when null), atomically: a temporary of
// this process in the folder (0600), fsync, rename. A file size limit (RLIMIT_FSIZE) fails the
// write with EFBIG instead of raising SIGXFSZ. Returns "" or the problem (nothing is left
// behind on failure).
std::string writeTableCacheEntry(const TableCacheFolder& folder, const std::string& name, const std::string& key,
                                 const RawCopyLayout& layout, const std::vector<const uint8_t*>& section_data,
                                 const uint8_t* source_digest = nullptr);

// What this process already knows of a source: its key and, while some table still holds it,
// the entry it read (so that a later open shares it instead of reading it again; a Verify::Full
// open shares only an entry read as CopyVerified).
struct RememberedEntry {
    std::string key;                       // "" when unknown
    std::string path;                      // the entry file it came from
    std::shared_ptr<const uint8_t> bytes;  // null when no table holds it any more
    bool verified = false;                 // bytes were read as CopyVerified
};
RememberedEntry rememberedEntry(const SourceIdentity& source);
void rememberEntry(const SourceIdentity& source, const RememberedEntry& entry);

// Removes stale temporaries (see above) and, while the entries total more than max_bytes, the
// least recently used one other than `keep`. Touches only files of the cache's own naming.
void sweepTableCache(const TableCacheFolder& folder, uint64_t max_bytes, const std::string& keep);

}  // namespace isoplane
