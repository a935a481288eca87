// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target for the table manifest parser (tablegen/manifest.cpp, tables/MANIFEST.tsv):
// any text must give rows or an isoplane::Error, and every row it gives is well formed.
#include "tablegen/manifest.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        const auto rows = isoplane::parseManifest(std::string(reinterpret_cast<const char*>(data), size), "fuzz.tsv");
        for (const isoplane::ManifestRow& row : rows)
            if (row.r < 2 || row.r > 10 || !std::isfinite(row.level) || row.sha256.size() != 64 || row.file.empty())
                __builtin_trap();
    } catch (const isoplane::Error&) {
    }
    return 0;
}
