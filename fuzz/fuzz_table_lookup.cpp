// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target for what a renderer does with a table it was handed: open with
// Verify::Structure (header and directory only, mapped sections unchecked), then look up. Every
// look-up must be memory-safe for any file that opens, and the four look-up paths must agree.
#include <cstdint>
#include <cstring>
#include <vector>

#include "runtime/isoplane.h"

namespace {

bool samePlane(const isoplane::Isoplane& a, const isoplane::Isoplane& b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

// lookup() reads a full table's entry as stored, lookupFull() carries it through the identity
// transform, which quiets a signalling NaN of a crafted file: equal values, NaN matching NaN.
bool sameValue(const isoplane::Isoplane& a, const isoplane::Isoplane& b) {
    const float x[4] = {a.normal[0], a.normal[1], a.normal[2], a.area};
    const float y[4] = {b.normal[0], b.normal[1], b.normal[2], b.area};
    for (int k = 0; k < 4; ++k)
        if (!(x[k] == y[k] || (x[k] != x[k] && y[k] != y[k]))) return false;
    return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::vector<uint8_t> tuples;
    try {
        const isoplane::Table table = isoplane::Table::openMemory(data, size, isoplane::Verify::Structure, "fuzz.iptab");
        const int r = table.range();
        // Every tuple of r <= 3 (6561); otherwise 512 tuples from a generator seeded by the input.
        size_t n = 1;
        for (int k = 0; k < 8; ++k) n *= size_t(r);
        if (r <= 3) {
            tuples.resize(n * 8);
            for (size_t i = 0; i < n; ++i) {
                size_t x = i;
                for (int k = 0; k < 8; ++k, x /= size_t(r)) tuples[i * 8 + k] = uint8_t(x % size_t(r));
            }
        } else {
            n = 512;
            tuples.resize(n * 8);
            uint64_t s = 0x9E3779B97F4A7C15ull ^ size;
            for (size_t i = 0; i < size && i < 256; ++i) s = (s ^ data[i]) * 0x100000001B3ull;
            for (size_t i = 0; i < n * 8; ++i) {
                s ^= s << 13, s ^= s >> 7, s ^= s << 17;
                tuples[i] = uint8_t(s % uint64_t(r));
            }
        }
        std::vector<isoplane::Isoplane> batch(n);
        std::vector<isoplane::LookupResult> full_batch(n);
        table.lookupBatch(tuples.data(), n, batch.data());
        table.lookupFullBatch(tuples.data(), n, full_batch.data());
        const uint64_t entries = table.info().entries;
        for (size_t i = 0; i < n; ++i) {
            const uint8_t* v = &tuples[i * 8];
            bool missing = false;
            const isoplane::Isoplane one = table.lookup(v, &missing);
            const isoplane::LookupResult full = table.lookupFull(v);
            if (!samePlane(one, batch[i]) || !samePlane(full.plane, full_batch[i].plane) ||
                full.entry != full_batch[i].entry || full.flags != full_batch[i].flags)
                __builtin_trap();
            if (missing != bool(full.flags & isoplane::kFlagMissing)) __builtin_trap();
            if (!missing && full.entry >= entries) __builtin_trap();
            if (!missing && !sameValue(one, full.plane)) __builtin_trap();
        }
    } catch (const isoplane::Error&) {
    }
    return 0;
}
