// SPDX-License-Identifier: BSD-3-Clause
// The C API: every entry point catches every exception, since none may unwind into C.
#include "runtime/isoplane_c.h"

#include <cstdint>
#include <cstring>
#include <exception>
#include <new>
#include <string>

#include "runtime/isoplane.h"
#include "runtime/methods.h"

struct isoplane_table {
    isoplane::Table table;
};

// Every C enumerator equals its C++ twin: a C caller's int means what the C++ API means by it.
static_assert(ISOPLANE_VERIFY_FULL == int(isoplane::Verify::Full), "isoplane_verify");
static_assert(ISOPLANE_VERIFY_STRUCTURE == int(isoplane::Verify::Structure), "isoplane_verify");
static_assert(ISOPLANE_LOAD_MAP == int(isoplane::Load::Map), "isoplane_load");
static_assert(ISOPLANE_LOAD_READ == int(isoplane::Load::Read), "isoplane_load");
static_assert(ISOPLANE_METHOD_ALL_VOXELS == int(isoplane::Method::AllVoxels), "ISOPLANE_METHOD_*");
static_assert(ISOPLANE_METHOD_EDGE_CROSSINGS == int(isoplane::Method::EdgeCrossings), "ISOPLANE_METHOD_*");
static_assert(ISOPLANE_METHOD_SANS_CLAMPED == int(isoplane::Method::SansClamped), "ISOPLANE_METHOD_*");
static_assert(ISOPLANE_METHOD_VECTOR_AREA == int(isoplane::Method::VectorArea), "ISOPLANE_METHOD_*");
static_assert(ISOPLANE_METHOD_VECTOR_AREA + 1 == isoplane::kMethodCount, "a C++ method without its C twin");
static_assert(ISOPLANE_SCHEME_FULL == int(isoplane::Scheme::Full), "ISOPLANE_SCHEME_*");
static_assert(ISOPLANE_SCHEME_PAPER == int(isoplane::Scheme::Paper), "ISOPLANE_SCHEME_*");
static_assert(ISOPLANE_SCHEME_EXACT48 == int(isoplane::Scheme::Exact48), "ISOPLANE_SCHEME_*");
static_assert(ISOPLANE_SCHEME_EXACT96 == int(isoplane::Scheme::Exact96), "ISOPLANE_SCHEME_*");
static_assert(ISOPLANE_FLAG_EMPTY == int(isoplane::kFlagEmpty), "ISOPLANE_FLAG_*");
static_assert(ISOPLANE_FLAG_AMBIGUOUS == int(isoplane::kFlagAmbiguous), "ISOPLANE_FLAG_*");
static_assert(ISOPLANE_FLAG_HOLE == int(isoplane::kFlagHole), "ISOPLANE_FLAG_*");
static_assert(ISOPLANE_FLAG_MISSING == int(isoplane::kFlagMissing), "ISOPLANE_FLAG_*");

namespace {

thread_local std::string g_last_error;

int fail(const char* message) {
    try {
        g_last_error = message;
    } catch (...) {  // out of memory while keeping the message: keep the old one
    }
    return -1;
}

int failCurrentException() {
    try {
        throw;
    } catch (const std::exception& e) {
        return fail(e.what());
    } catch (...) {
        return fail("isoplane: unknown error");
    }
}

void copyResult(const isoplane::LookupResult& in, isoplane_lookup_result* out) {
    for (int k = 0; k < 3; ++k) out->normal[k] = in.plane.normal[k];
    out->area = in.plane.area;
    out->residual = in.residual;
    out->entry = in.entry;
    out->flags = in.flags;
}

// The C++ look-ups leave values >= r unchecked for speed; a C caller's tuples are checked.
bool tuplesInRange(const uint8_t* tuples, size_t n, int r, size_t* bad) {
    const uint8_t limit = uint8_t(r);
    for (size_t i = 0; i < n * 8; ++i)
        if (tuples[i] >= limit) {
            *bad = i;
            return false;
        }
    return true;
}

// n tuples of 8 bytes and n results must each fit in one object (PTRDIFF_MAX bytes) and end
// inside the address space, or n * 8 wraps and the range check covers fewer tuples than the
// look-ups read.
bool batchSizeFits(const void* tuples, const void* out, size_t n) {
    const size_t largest = sizeof(isoplane_lookup_result) > 8 ? sizeof(isoplane_lookup_result) : 8;
    if (n > size_t(PTRDIFF_MAX) / largest) return false;
    const uintptr_t t = reinterpret_cast<uintptr_t>(tuples), o = reinterpret_cast<uintptr_t>(out);
    return t <= UINTPTR_MAX - 8 * n && o <= UINTPTR_MAX - sizeof(isoplane_lookup_result) * n;
}

int failOutOfRange(const uint8_t* tuples, size_t bad, int r) {
    const std::string message = "isoplane: tuple " + std::to_string(bad / 8) + " has value " +
                                std::to_string(int(tuples[bad])) + " at vertex " + std::to_string(bad % 8) +
                                ", outside 0.." + std::to_string(r - 1) + " of this table";
    return fail(message.c_str());
}

}  // namespace

extern "C" {

const char* isoplane_last_error(void) { return g_last_error.c_str(); }

const char* isoplane_method_name(int method) {
    return method >= 0 && method < isoplane::kMethodCount ? isoplane::kMethodRows[method].name : nullptr;
}

isoplane_table* isoplane_table_open(const char* path, isoplane_verify verify, isoplane_load load) {
    if (!path) {
        fail("isoplane_table_open: path is NULL");
        return nullptr;
    }
    if (verify != ISOPLANE_VERIFY_FULL && verify != ISOPLANE_VERIFY_STRUCTURE) {
        fail("isoplane_table_open: verify must be ISOPLANE_VERIFY_FULL or ISOPLANE_VERIFY_STRUCTURE");
        return nullptr;
    }
    if (load != ISOPLANE_LOAD_MAP && load != ISOPLANE_LOAD_READ) {
        fail("isoplane_table_open: load must be ISOPLANE_LOAD_MAP or ISOPLANE_LOAD_READ");
        return nullptr;
    }
    try {
        const auto v = verify == ISOPLANE_VERIFY_FULL ? isoplane::Verify::Full : isoplane::Verify::Structure;
        const auto l = load == ISOPLANE_LOAD_MAP ? isoplane::Load::Map : isoplane::Load::Read;
        return new isoplane_table{isoplane::Table::open(path, v, l)};
    } catch (...) {
        failCurrentException();
        return nullptr;
    }
}

int isoplane_set_table_cache(int enabled, const char* folder, uint64_t max_bytes) {
    try {
        isoplane::TableCacheSettings settings;
        settings.enabled = enabled != 0;
        settings.folder = folder ? folder : "";
        settings.max_bytes = max_bytes;
        isoplane::setTableCacheSettings(settings);
        return 0;
    } catch (...) {
        return failCurrentException();
    }
}

void isoplane_reset_table_cache(void) { isoplane::resetTableCacheSettings(); }

const char* isoplane_table_cache_message(const isoplane_table* table) {
    return table ? table->table.info().cache_message.c_str() : "";
}

void isoplane_table_close(isoplane_table* table) { delete table; }

int isoplane_table_get_info(const isoplane_table* table, isoplane_table_info* out) {
    if (!table || !out) return fail("isoplane_table_get_info: table or out is NULL");
    const isoplane::TableInfo& info = table->table.info();
    out->r = info.r;
    out->level = info.level;
    out->method = int(info.method);
    out->scheme = int(info.scheme);
    out->entries = info.entries;
    out->index_entries = info.index_entries;
    out->scene_subset = info.scene_subset ? 1 : 0;
    out->method_name = isoplane::methodName(info.method);
    out->scheme_name = isoplane::schemeName(info.scheme);
    out->generator = info.generator.c_str();
    return 0;
}

int isoplane_table_lookup(const isoplane_table* table, const uint8_t v[8], isoplane_lookup_result* out) {
    if (!table || !v || !out) return fail("isoplane_table_lookup: table, v or out is NULL");
    const int r = table->table.range();
    size_t bad = 0;
    if (!tuplesInRange(v, 1, r, &bad)) return failOutOfRange(v, bad, r);
    copyResult(table->table.lookupFull(v), out);
    return 0;
}

int isoplane_table_lookup_batch(const isoplane_table* table, const uint8_t* tuples, size_t n,
                                isoplane_lookup_result* out) {
    if (n == 0) return 0;
    if (!table || !tuples || !out) return fail("isoplane_table_lookup_batch: table, tuples or out is NULL");
    if (!batchSizeFits(tuples, out, n)) {
        const std::string message = "isoplane_table_lookup_batch: n = " + std::to_string(n) +
                                    " tuples cannot be held in memory (n * 8 bytes of tuples or n results overflow)";
        return fail(message.c_str());
    }
    const int r = table->table.range();
    size_t bad = 0;
    if (!tuplesInRange(tuples, n, r, &bad)) return failOutOfRange(tuples, bad, r);
    // Blocks through a stack buffer: the C++ batch keeps its overlapped memory accesses and the
    // C layout needs no allocation.
    constexpr size_t kBlock = 256;
    isoplane::LookupResult block[kBlock];
    for (size_t start = 0; start < n; start += kBlock) {
        const size_t count = n - start < kBlock ? n - start : kBlock;
        table->table.lookupFullBatch(tuples + 8 * start, count, block);
        for (size_t i = 0; i < count; ++i) copyResult(block[i], out + start + i);
    }
    return 0;
}

const float* isoplane_table_entry_errors(const isoplane_table* table, size_t* columns) {
    const float* rows = table ? table->table.entryErrors() : nullptr;
    if (columns) *columns = rows ? table->table.entryErrorStride() : 0;
    return rows;
}

}  // extern "C"
