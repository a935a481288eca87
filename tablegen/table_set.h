// Writing a set of table files, e.g. the standard set (r = 2..10 x three methods, exact48, the
// midpoint level; tables/MANIFEST.tsv): the tables are generated range by range (each fit runs on
// every thread), then every section of every file is compressed and checksummed as one task of a
// pool, largest first, and then every file is laid out, hashed (SHA-256) and written atomically as
// one task of a pool, largest first. Each task's bytes depend only on its inputs, never on the
// schedule or the thread count, so the files are identical to one-at-a-time generateTableFile.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "runtime/isoplane.h"

namespace isoplane {

struct TableSetRequest {
    std::vector<int> ranges;     // each in kMinRange..kMaxRange
    std::vector<Method> methods;
    Scheme scheme = Scheme::Exact48;
    bool have_level = false;     // false: each r's midpoint level (r-1)/2
    double level = 0;
    std::string out_dir;         // must exist
    int threads = 1;
    int zstd_level = 3;          // 0: sections stored uncompressed
};

struct WrittenTable {
    std::string name, path;      // standardTableName(...) and out_dir/name
    int r = 0;
    Method method = Method::EdgeCrossings;
    Scheme scheme = Scheme::Exact48;
    double level = 0;
    uint64_t entries = 0, bytes = 0;
    std::string sha256;          // hex, of the whole file
    double seconds = 0;          // wall time of its r shared equally among that r's files
};

// Generates and writes every (r, method) file of the request, returns them in request order
// (r, then method). Throws Error for what generateTable refuses (a level outside 0..r-1, exact96
// at an odd r) before anything is written, and for a file that cannot be written. `progress`,
// when set, is called from any of the workers with the steps done so far and their total: two
// per file, its table generated and the file written.
std::vector<WrittenTable> writeTableSet(const TableSetRequest& request,
                                        const std::function<void(uint64_t done, uint64_t total)>& progress = {});

// tables/MANIFEST.tsv's text for `tables`: a header line, then per file the TSV fields file, r,
// method, scheme, level, entries, bytes, sha256 (tablegen/manifest.h reads it).
std::string manifestText(const std::vector<WrittenTable>& tables);

}  // namespace isoplane
