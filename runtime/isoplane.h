// SPDX-License-Identifier: BSD-3-Clause
// isoplane runtime: the public interface a renderer or a validation tool uses to read isoplane
// tables. Depends on the C++17 standard library and zstd only.
//
// Conventions shared by every part of isoplane (Durkin & Hughes 1994, section 4.1):
// - A cell is the unit cube; vertex i sits at (x, y, z) = ((i >> 2) & 1, (i >> 1) & 1, i & 1), so
//   i = 4x + 2y + z and vertex 6 is (1, 1, 0). Vertices 1, 2 and 4 are the neighbours of vertex 0.
// - A cell's 8-tuple lists the quantized values v[0..7] at those vertices, each in 0..r-1.
// - The fitted function is f(p) = A x + B y + C z + D; the isoplane is f = level (the paper's l').
//   A vertex is "above" the level when v > level, "below" otherwise (v == level counts as below).
// - Isoplane::normal is the unit gradient (A, B, C) / |(A, B, C)|: it points towards increasing
//   values, i.e. into the material of a bright object. Isoplane::area is the area of the plane
//   clipped to the unit cell (0 .. sqrt(2)). A renderer looking along direction d (from the eye
//   into the scene) sees a fragment as front-facing when dot(normal, d) > 0, and its projected
//   area is area * dot(normal, d).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "isoplane_export.h"
#include "isoplane_version.h"

namespace isoplane {

// The linked library's version, "MAJOR.MINOR.PATCH" (the ISOPLANE_VERSION_* macros give the
// version this program was compiled against).
ISOPLANE_API const char* version();

constexpr int kMinRange = 2;   // smallest supported quantization range r
constexpr int kMaxRange = 10;  // largest: 8 values of 4 bits each still pack into 32 bits

// Which cell vertices take part in the least-squares fit (paper section 4.1).
enum class Method : uint8_t {
    AllVoxels = 0,      // every vertex
    EdgeCrossings = 1,  // endpoints of the edges whose ends lie on opposite sides of the level
    SansClamped = 2,    // all but the vertices at 0 or r-1 whose three neighbours share their value
    VectorArea = 3,     // no fit: area and normal are the exact vector area of the trilinear patch
                        // (tablegen/vector_area_entry.h); not in the standard table set
};
constexpr int kMethodCount = 4;

// How 8-tuples are folded into table entries.
enum class Scheme : uint8_t {
    Full = 0,     // r^8 entries, no symmetry (the paper's "uncompressed" table)
    Paper = 1,    // the paper's compression: v0 minimal and v1 <= v2 <= v4 (Table 1 counts)
    Exact48 = 2,  // one entry per equivalence class under the 48 cube symmetries
    Exact96 = 3,  // Exact48 plus the complement v -> r-1-v; only for level (r-1)/2 with r even
};

// Per-entry flags (runtime/SPEC.md, section "flags").
enum EntryFlag : uint8_t {
    kFlagEmpty = 1,      // the cell does not straddle the level: area 0, normal 0
    kFlagAmbiguous = 2,  // straddles, but A = B = C = 0 or the fit was rank-deficient
    kFlagHole = 4,       // straddles, but the plane misses the cell: area 0
    kFlagMissing = 8,    // look-up result only: a scene table does not hold this class, or the
                         // file's remap word for it is invalid (see Table)
};

ISOPLANE_API const char* methodName(Method m);     // "all-voxels", "edge-crossings", "sans-clamped", "vector-area"
ISOPLANE_API const char* schemeName(Scheme s);     // "full", "paper", "exact48", "exact96"
ISOPLANE_API bool parseMethod(const std::string& name, Method* out);
ISOPLANE_API bool parseScheme(const std::string& name, Scheme* out);
// The midpoint level (r-1)/2 of range r: every table's default level, and the only level the
// exact96 scheme allows (there v -> r-1-v maps the isosurface onto itself).
inline double midpointLevel(int r) { return (r - 1) / 2.0; }
// "empty,hole" style list of the flag names, or "-" when no flag is set.
ISOPLANE_API std::string flagNames(uint8_t flags);

// Every error isoplane reports: the message is a full sentence that names the file (where there
// is one) and the problem.
class ISOPLANE_API Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// The geometry of one entry: 16 bytes, the layout of the table file's geometry section.
struct Isoplane {
    float normal[3];
    float area;
};
static_assert(sizeof(Isoplane) == 16, "geometry entries are 16 bytes on disk");

struct LookupResult {
    Isoplane plane;     // transformed back to the cell's own orientation
    float residual;     // sum of squared residuals of the fit over the marked vertices
    uint8_t flags;      // EntryFlag bits
    uint32_t entry;     // index of the stored entry that answered
};

// What Table::open did with the decompressed-table cache (see Cache).
enum class CacheUse : uint8_t {
    None,         // not consulted: Cache::Off, the cache switched off, or nothing worth caching
                  // (no compressed section, or less than 1 MiB decompressed)
    Hit,          // the sections are the cache file's, mapped (or read, with Load::Read)
    Written,      // decompressed in memory, and the cache file written for the next open
    Unavailable,  // decompressed in memory; the cache folder could not be written (read-only,
                  // absent and not creatable, full): every open decompresses
    Refused,      // decompressed in memory; the cache folder failed a safety check (another
                  // user's, writable by others, a symbolic link, a relative path): see
                  // TableInfo::cache_message, which a program should show
};

struct TableInfo {
    int r = 0;
    double level = 0;
    Method method = Method::EdgeCrossings;
    Scheme scheme = Scheme::Exact48;
    uint64_t entries = 0;        // stored entries
    uint64_t index_entries = 0;  // entries of the paper-index remap (exact schemes), else 0
    bool scene_subset = false;   // a scene table: only the classes one volume uses
    std::string generator;       // generator version string
    CacheUse cache = CacheUse::None;
    std::string cache_file;      // the cache file consulted (Hit, Written, Unavailable), else ""
    std::string cache_message;   // why the cache was refused, or why an entry was replaced, else ""
};

class TableImpl;

// How much of a table file open() checks (runtime/SPEC.md, "validation").
enum class Verify {
    Full,       // header, directory and every section checksum: reads the whole file
    Structure,  // header and directory (their checksums too), not the sections' contents, so that
                // a renderer reads only the mapped pages its scene touches; tableaudit checks all
};

// How open() holds the file's bytes.
enum class Load {
    Map,   // mmap: uncompressed sections are used in place and only the pages used are read. If
           // the file shrinks while mapped (truncated, rewritten in place), a read past its new
           // end raises SIGBUS, as with every mapped file (LMDB and SQLite document the same). A
           // program can turn that into a message naming the file and exit status 1 with
           // exitOnMappedFileFault() (runtime/mapped_files.h), as the isoplane tools do. Files
           // isoplane writes are replaced by rename, never rewritten in place, so a mapped table
           // keeps its old contents when tablegen regenerates it.
    Read,  // read into memory at open: a later change to the file cannot reach the table. The
           // safe mode for tables on shared or network storage, at the cost of reading it all.
};

// Whether open() may keep a decompressed copy of a compressed table, so that later opens map
// it instead of decompressing (bench/table_open_bench measures both: a decompressing open of
// the standard r = 10 table costs hundreds of times a mapped one).
//   Use: the cache folder is setTableCacheSettings()'s, else $ISOPLANE_CACHE_DIR (absolute
//        only), else $XDG_CACHE_HOME/isoplane, else $HOME/.cache/isoplane;
//        ISOPLANE_TABLE_CACHE=0 (or off, no, false) switches it off for the process and
//        ISOPLANE_CACHE_MAX_MB bounds its size (default 1024; least recently used entries go).
//        The folder and its files must be the user's own and writable by nobody else, and no
//        symbolic link is followed: anything else is refused with a message (CacheUse::Refused)
//        and the table decompressed in memory. The copy is keyed by the source file's identity
//        (device, inode, size, modification and change times) and header, so a changed source
//        gets a copy of its own. Verify::Structure maps a hit (Load::Read reads it), since only
//        the user can have written a file in such a folder; Verify::Full reads it whole into
//        private memory and checks its SHA-256 and the source's before use, so a copy changed on
//        disk, before or after the open, never reaches the table; a copy that fails is replaced.
//        A folder that cannot be written means decompressing in memory (TableInfo::cache says
//        which happened).
//   Off: always decompress in memory.
// Tables under 1 MiB decompressed (r <= 5) are never cached: they decode in well under 1 ms.
enum class Cache : uint8_t { Use, Off };

// The cache's settings for the whole process, in place of the environment's (see Cache).
struct TableCacheSettings {
    bool enabled = true;
    std::string folder;      // an absolute path; "" = the environment's folder
    uint64_t max_bytes = 0;  // the folder's size bound; 0 = the environment's (1 GiB by default)
};
// Applies to the opens that follow, from any thread. Throws Error for a relative folder.
ISOPLANE_API void setTableCacheSettings(const TableCacheSettings& settings);
// Back to the environment's settings.
ISOPLANE_API void resetTableCacheSettings();

// A table file opened for look-ups. Opening validates the header, the directory and (with
// Verify::Full) every checksum, and throws Error on the first failure. Uncompressed sections are memory-mapped and
// used in place (only the pages a scene touches are read; see Load); compressed sections are decompressed
// at open, or mapped from the cache's raw copy (see Cache), and a remap decompressed at open has its words
// checked whatever the Verify level. All const
// members are safe to call from any number of threads at once.
//
// Look-ups are memory-safe for every file that opens, even one crafted with valid checksums and
// opened with Verify::Structure: a mapped remap word that names an entry past the table's entries
// or a symmetry beyond the 48 answers as a class the table does not hold (area 0, *missing set,
// kFlagMissing, entry UINT32_MAX). Only Verify::Full guarantees that every answer is meaningful.
class ISOPLANE_API Table {
public:
    static Table open(const std::string& path, Verify verify = Verify::Full, Load load = Load::Map,
                      Cache cache = Cache::Use);
    // A table file's bytes already in memory (received over a network, embedded, or a fuzzer's
    // input): validated exactly as open() validates a file, copied so that the caller's buffer
    // may go. `name` stands for the file in error messages.
    static Table openMemory(const void* bytes, size_t size, Verify verify = Verify::Full,
                            const std::string& name = "in-memory table");

    Table(Table&&) noexcept;
    Table& operator=(Table&&) noexcept;
    ~Table();

    const TableInfo& info() const;
    int range() const { return info().r; }
    double level() const { return info().level; }

    // The isoplane of the cell with values v[0..7] (each < r; unchecked in release builds),
    // already in the cell's orientation. For a scene table, a class it does not hold returns
    // area 0 and sets *missing (when given) to true.
    Isoplane lookup(const uint8_t v[8], bool* missing = nullptr) const;
    LookupResult lookupFull(const uint8_t v[8]) const;
    // n tuples stored back to back (8 bytes each) -> n results, equal to n calls of lookup()
    // (a scene table's missing classes give area 0). Faster than single look-ups when the table
    // does not fit in cache: the look-ups of a block of 32 overlap their memory accesses.
    void lookupBatch(const uint8_t* tuples, size_t n, Isoplane* out) const;
    // The same pipeline for lookupFull(): out[i] == lookupFull(tuples + 8 i).
    void lookupFullBatch(const uint8_t* tuples, size_t n, LookupResult* out) const;

    // Raw stored sections, for tools and audits (entry order of the file).
    const Isoplane* geometry() const;
    const uint8_t* flags() const;
    const float* residuals() const;
    const uint32_t* remap() const;  // nullptr for Full and Paper
    // Optional per-entry error section (tablegen/entry_error.h): nullptr when absent.
    const float* entryErrors() const;
    size_t entryErrorStride() const;

private:
    explicit Table(std::unique_ptr<TableImpl> impl);
    std::unique_ptr<TableImpl> impl_;
};

}  // namespace isoplane
