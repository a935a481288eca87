// SPDX-License-Identifier: BSD-3-Clause
// Writing a set of table files, e.g. the standard set (r = 2..10 x three methods, exact48, the
// midpoint level; tables/MANIFEST.tsv), as one graph of tasks on the thread pool (TaskGraph):
// per r its enumeration, then per file its fits in ranges of entries, the compression and
// checksums of each of its sections (the remap, the same for every method, once per r), and its
// layout, SHA-256 and atomic write. The stages of different files overlap, so that every worker
// stays busy to the end. Each task's bytes depend only on its inputs, never on the schedule or
// the thread count, so the files are identical to one-at-a-time generateTableFile.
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
    double seconds = 0;          // its tasks' times, its r's enumeration and remap shared equally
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
