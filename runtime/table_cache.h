// The decompressed-table cache: a folder of raw copies of compressed table files, so that a
// renderer pays zstd once per table instead of on every start, while the shipped files (and
// their checksums in tables/MANIFEST.tsv) stay compressed.
//
// Trust. The folder and every file in it must belong to the effective user and be writable by
// nobody else; the folder is opened without following a symbolic link and every entry is
// reached relative to that open folder, so a folder or file another user planted, a folder
// swapped for a link, or a FIFO under an entry's name is refused with a message (and an unsafe
// entry inside a safe folder is replaced). An entry is named by a content key, the SHA-256 of
// the cache's layout version and the source file's bytes, so no crafted source with a forged
// CRC shares an entry with a genuine one. An entry is the raw copy (a valid table file, below)
// followed by a 32-byte SHA-256 of the key and those bytes; at every hit the whole entry is read
// into private anonymous memory and that digest checked over what was read, so a file rewritten
// during or after the open cannot change what the process uses.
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
// entry's verified memory, which costs neither a read nor a hash.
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
// The digest after the raw copy in an entry file.
constexpr uint64_t kTableCacheDigestBytes = 32;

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

// The content key of a source file's bytes: 64 hex digits.
std::string tableCacheKey(const void* source_bytes, uint64_t size);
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

// An entry read into private memory (read-only, page-aligned), its digest checked.
struct TableCacheEntry {
    enum class Status { Missing, Read, Unsafe, Damaged };
    Status status = Status::Missing;
    std::shared_ptr<const uint8_t> bytes;  // the raw copy, layout.file_bytes bytes (Read only)
    std::string problem;                   // Unsafe, Damaged: a sentence naming the file
};
// Unsafe: not a regular file (a FIFO is never waited on), a link, another user's, writable by
// others. Damaged: the wrong size, a short read, a digest or layout mismatch. On Read the
// entry's modification time is set to now (its place in the LRU order).
TableCacheEntry readTableCacheEntry(const TableCacheFolder& folder, const std::string& name, const std::string& key,
                                    const RawCopyLayout& layout);

// The digest an entry ends with: SHA-256(key || SHA-256(chunk 0) || SHA-256(chunk 1) || ...) over
// the raw copy's 4 MiB chunks (the last one shorter), which a hit hashes on several cores.
void tableCacheEntryDigest(const std::string& key, const uint8_t* raw_copy, uint64_t size, uint8_t out[32]);

// Writes an entry, section i's decoded bytes at section_data[i], atomically: a temporary of
// this process in the folder (0600), fsync, rename. A file size limit (RLIMIT_FSIZE) fails the
// write with EFBIG instead of raising SIGXFSZ. Returns "" or the problem (nothing is left
// behind on failure).
std::string writeTableCacheEntry(const TableCacheFolder& folder, const std::string& name, const std::string& key,
                                 const RawCopyLayout& layout, const std::vector<const uint8_t*>& section_data);

// A source file as fstat saw it: any change to the file's bytes changes its ctime (which no
// user can set), so an unchanged identity means unchanged bytes.
struct SourceIdentity {
    uint64_t device = 0, inode = 0, size = 0;
    int64_t mtime_s = 0, mtime_ns = 0, ctime_s = 0, ctime_ns = 0;
};
SourceIdentity sourceIdentity(const struct stat& st);

// What this process already knows of a source: its content key (so that a later open need not
// hash the source again) and, while some table still holds it, the entry it read and verified
// (so that a later open shares it instead of reading and hashing it again).
struct RememberedEntry {
    std::string key;                       // "" when unknown
    std::string path;                      // the entry file it came from
    std::shared_ptr<const uint8_t> bytes;  // null when no table holds it any more
};
RememberedEntry rememberedEntry(const SourceIdentity& source);
void rememberEntry(const SourceIdentity& source, const RememberedEntry& entry);

// Removes stale temporaries (see above) and, while the entries total more than max_bytes, the
// least recently used one other than `keep`. Touches only files of the cache's own naming.
void sweepTableCache(const TableCacheFolder& folder, uint64_t max_bytes, const std::string& keep);

}  // namespace isoplane
