// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target for the table file reader (runtime/table_reader.cpp) with Verify::Full:
// any bytes must give a table or an isoplane::Error, never a crash, a hang or a read past the
// buffer; a table that opens answers look-ups. In memory (Table::openMemory): no file per input.
#include <cstdint>
#include <cstring>

#include "runtime/isoplane.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        const isoplane::Table table = isoplane::Table::openMemory(data, size, isoplane::Verify::Full, "fuzz.iptab");
        const int r = table.range();
        uint8_t v[8];
        for (int t = 0; t < 64; ++t) {
            for (int k = 0; k < 8; ++k) v[k] = uint8_t((t * 7 + k * 13 + (t >> k)) % r);
            const isoplane::LookupResult full = table.lookupFull(v);
            // Verify::Full checked every remap word: no answer may be "missing" but a scene's.
            if ((full.flags & isoplane::kFlagMissing) && !table.info().scene_subset) __builtin_trap();
            if (!(full.flags & isoplane::kFlagMissing) && full.entry >= table.info().entries) __builtin_trap();
        }
    } catch (const isoplane::Error&) {
    }
    return 0;
}
