// SPDX-License-Identifier: BSD-3-Clause
// The table set's manifest (tables/MANIFEST.tsv, written by tablegen --manifest): one row per
// table file, tab-separated: file, r, method, scheme, level, entries, bytes, sha256 of the file.
// Lines starting with '#' are comments; blank lines are skipped.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/isoplane.h"

namespace isoplane {

struct ManifestRow {
    std::string file;   // a bare file name, no folder
    int r = 0;
    Method method = Method::EdgeCrossings;
    Scheme scheme = Scheme::Exact48;
    double level = 0;
    uint64_t entries = 0;
    uint64_t bytes = 0;
    std::string sha256;  // 64 lowercase hexadecimal digits
};

// Parses a manifest's text; throws Error naming `name`, the line and the field on a row that does
// not have 8 fields, an r outside 2..10, an unknown method or scheme, a level that is not a
// finite number in 0..r-1, a count that is not a decimal integer, a checksum that is not 64
// hexadecimal digits, a file name with a folder in it, or a file listed twice.
std::vector<ManifestRow> parseManifest(const std::string& text, const std::string& name);

}  // namespace isoplane
