// SPDX-License-Identifier: BSD-3-Clause
/* isoplane C API: table files opened and looked up from C99 (or Rust, Julia, ctypes...) without
 * C++. A thin layer over isoplane::Table (isoplane.h), in the same library; the conventions of
 * isoplane.h apply (vertex numbering, the normal's direction, the entry flags).
 *
 * Errors: functions returning a pointer return NULL on failure, functions returning int return
 * 0 on success and -1 on failure; isoplane_last_error() then gives the message. No C++ exception
 * ever leaves these functions. A table handle may be used by any number of threads at once for
 * look-ups and info; close it once, after the last use. */
#ifndef ISOPLANE_C_H
#define ISOPLANE_C_H

#include <stddef.h>
#include <stdint.h>

#include "isoplane_export.h"
#include "isoplane_version.h"

#ifdef __cplusplus
extern "C" {
#endif

/* An open table file (opaque). */
typedef struct isoplane_table isoplane_table;

/* How much of the file isoplane_table_open() checks: everything (every section checksum, reads
 * the whole file), or the header and directory only (a renderer then reads only the mapped pages
 * its cells touch). Values equal to isoplane::Verify. */
typedef enum isoplane_verify { ISOPLANE_VERIFY_FULL = 0, ISOPLANE_VERIFY_STRUCTURE = 1 } isoplane_verify;

/* How the file's bytes are held: memory-mapped, or read into memory at open (safe against the
 * file changing underneath, e.g. on network storage). Values equal to isoplane::Load. */
typedef enum isoplane_load { ISOPLANE_LOAD_MAP = 0, ISOPLANE_LOAD_READ = 1 } isoplane_load;

/* Fitting methods and folding schemes, values equal to isoplane::Method and isoplane::Scheme
 * (isoplane_c.cpp checks every pair at compile time; tests/structure/check_c_enums.py checks that
 * every C++ enumerator has its twin here). */
enum {
    ISOPLANE_METHOD_ALL_VOXELS = 0,
    ISOPLANE_METHOD_EDGE_CROSSINGS = 1,
    ISOPLANE_METHOD_SANS_CLAMPED = 2,
    ISOPLANE_METHOD_VECTOR_AREA = 3
};
enum { ISOPLANE_SCHEME_FULL = 0, ISOPLANE_SCHEME_PAPER = 1, ISOPLANE_SCHEME_EXACT48 = 2, ISOPLANE_SCHEME_EXACT96 = 3 };

/* Entry flags (runtime/SPEC.md, "flags"). */
enum {
    ISOPLANE_FLAG_EMPTY = 1,     /* the cell does not straddle the level: area 0, normal 0 */
    ISOPLANE_FLAG_AMBIGUOUS = 2, /* straddles, but the fit has no gradient */
    ISOPLANE_FLAG_HOLE = 4,      /* straddles, but the plane misses the cell: area 0 */
    ISOPLANE_FLAG_MISSING = 8    /* a scene table does not hold this class */
};

typedef struct isoplane_table_info {
    int r;                    /* quantization range: tuple values are 0 .. r-1 */
    double level;             /* the isoplane level l' */
    int method;               /* ISOPLANE_METHOD_* */
    int scheme;               /* ISOPLANE_SCHEME_* */
    uint64_t entries;         /* stored entries */
    uint64_t index_entries;   /* entries of the paper-index remap (exact schemes), else 0 */
    int scene_subset;         /* 1 for a scene table (only the classes one volume uses) */
    const char* method_name;  /* "edge-crossings" ...: static strings */
    const char* scheme_name;  /* "exact48" ... */
    const char* generator;    /* generator version; valid until the table is closed */
} isoplane_table_info;

/* One look-up: the plane in the cell's own orientation. */
typedef struct isoplane_lookup_result {
    float normal[3];   /* unit gradient, towards increasing values */
    float area;        /* area of the plane clipped to the unit cell */
    float residual;    /* sum of squared residuals of the fit */
    uint32_t entry;    /* index of the stored entry that answered (UINT32_MAX: none) */
    uint8_t flags;     /* ISOPLANE_FLAG_* bits */
} isoplane_lookup_result;

/* The linked library's version, "MAJOR.MINOR.PATCH". */
ISOPLANE_API const char* isoplane_version(void);

/* The name of method ISOPLANE_METHOD_* ("all-voxels", "edge-crossings", ...: what file names and
 * the tools' --method use), a static string; NULL for a value that is no method. Counting up from
 * 0 until NULL lists every method the library knows. */
ISOPLANE_API const char* isoplane_method_name(int method);

/* The message of the latest failed call on the calling thread (thread-local), or "" when none
 * has failed. Valid until the thread's next failing call. */
ISOPLANE_API const char* isoplane_last_error(void);

/* Opens and validates a table file; NULL on failure. A compressed table is decompressed once and
 * kept in the runtime's cache folder for later opens, as isoplane::Table::open does with
 * Cache::Use (isoplane.h: $ISOPLANE_CACHE_DIR, ISOPLANE_TABLE_CACHE=off to switch it off, or
 * isoplane_set_table_cache()). */
ISOPLANE_API isoplane_table* isoplane_table_open(const char* path, isoplane_verify verify, isoplane_load load);
/* The table cache's settings for the whole process, in place of the environment's (isoplane.h,
 * TableCacheSettings): enabled 0 switches it off; folder is an absolute path, or NULL for the
 * environment's folder; max_bytes bounds the folder's size, 0 for the environment's bound (1 GiB
 * by default). Fails (-1) for a relative folder. Applies to the opens that follow. */
ISOPLANE_API int isoplane_set_table_cache(int enabled, const char* folder, uint64_t max_bytes);
/* Back to the environment's settings. */
ISOPLANE_API void isoplane_reset_table_cache(void);
/* Why the cache was refused for this table, or why its entry was replaced (another user's folder,
 * a rewritten entry, the file size limit), for the program to show; "" when nothing happened.
 * Valid until the table is closed. */
ISOPLANE_API const char* isoplane_table_cache_message(const isoplane_table* table);

/* Closes a table (NULL is accepted and ignored). */
ISOPLANE_API void isoplane_table_close(isoplane_table* table);

ISOPLANE_API int isoplane_table_get_info(const isoplane_table* table, isoplane_table_info* out);

/* The isoplane of the cell with values v[0..7]. Fails (-1) when a value is >= r. */
ISOPLANE_API int isoplane_table_lookup(const isoplane_table* table, const uint8_t v[8], isoplane_lookup_result* out);

/* n tuples stored back to back (8 bytes each, e.g. an (n, 8) uint8 array) -> n results, equal
 * to n calls of isoplane_table_lookup() and faster for large n. Fails (-1), writing nothing,
 * when any value is >= r. */
ISOPLANE_API int isoplane_table_lookup_batch(const isoplane_table* table, const uint8_t* tuples, size_t n,
                                             isoplane_lookup_result* out);

/* The optional entry-errors section (SPEC.md section 4.3): info.entries rows of *columns float32,
 * row after row in entry order, valid until the table is closed. NULL, with *columns = 0, when
 * the file has none or table is NULL. */
ISOPLANE_API const float* isoplane_table_entry_errors(const isoplane_table* table, size_t* columns);

#ifdef __cplusplus
}
#endif

#endif
