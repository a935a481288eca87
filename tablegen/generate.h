// SPDX-License-Identifier: BSD-3-Clause
// Generation of one table: every entry of a scheme computed with tablegen/entry.h, in parallel
// chunks whose results depend only on the entry index (bytes identical for any thread count).
#pragma once

#include <string>
#include <vector>

#include "formats/table/table_writer.h"
#include "tablegen/enumerate.h"

namespace isoplane {

struct GeneratedTable {
    TableParameters params;
    std::vector<Isoplane> geometry;
    std::vector<uint8_t> flags;
    std::vector<float> residuals;
    const std::vector<uint32_t>* remap = nullptr;  // the enumeration's, exact schemes only
    // Scene subsets (runtime/SPEC.md section 6) own their remap and list their classes.
    std::vector<uint32_t> scene_remap, scene_classes;

    const std::vector<uint32_t>* remapWords() const { return params.scene_subset ? &scene_remap : remap; }
};

// level must lie in [0, r-1]; Exact96 needs level == (r-1)/2 (throws Error otherwise).
GeneratedTable generateTable(const SchemeEnumeration& scheme, Method method, double level, int threads);

// The pieces of generateTable, for callers that schedule the work themselves (tablegen/table_set.h):
// the checks it makes (before anything is computed), the parameters of the table, and the entries
// [begin, end) written into caller-owned arrays of the scheme's entry count. An entry depends only
// on its index, so any split into ranges gives generateTable's values.
void checkTableLevel(Scheme scheme, int r, double level);
TableParameters tableParameters(const SchemeEnumeration& scheme, Method method, double level);
struct EntryArrays {
    Isoplane* geometry;
    uint8_t* flags;
    float* residuals;
};
void computeEntries(const SchemeEnumeration& scheme, Method method, double level, uint64_t begin, uint64_t end,
                    const EntryArrays& out);

// A scene subset of an exact scheme: only the classes of `tuple_keys` (any orientation), the
// others absent (a look-up of one reports it missing). Throws Error for a non-exact scheme.
GeneratedTable generateSceneTable(const SchemeEnumeration& scheme, Method method, double level,
                                  const std::vector<uint32_t>& tuple_keys, int threads);

// The sections of a generated table, in file order, pointing into `table` (not encoded yet).
std::vector<SectionPayload> tableSections(const GeneratedTable& table);
// The same for entries held elsewhere: geometry, flags, residual, then the remap when given.
std::vector<SectionPayload> tableSections(const TableParameters& params, const Isoplane* geometry, const uint8_t* flags,
                                          const float* residuals, const std::vector<uint32_t>* remap);

// Enumerates, generates and writes one table file in one call (zstd_level 0: uncompressed).
void generateTableFile(const std::string& path, Scheme scheme, int r, Method method, double level, int zstd_level,
                       int threads);

// "isoplane-r8-edge-crossings-exact48-L3.5.iptab": the name renderers look for.
std::string standardTableName(int r, Method method, Scheme scheme, double level);

// The zstd level of the standard set's sections (tablegen's default): the golden SHA-256s in
// tables/MANIFEST.tsv are those of files written at this level.
constexpr int kStandardZstdLevel = 3;

}  // namespace isoplane
