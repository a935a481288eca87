// SPDX-License-Identifier: BSD-3-Clause
// The entries of a scheme: which 8-tuple each entry holds and, for the exact schemes, the remap
// from paper indices to classes (runtime/indexing.h describes both).
//
// Exact enumeration (derivation): the representative of a class is its smallest-key tuple, which
// is in paper form (v0 is a minimum, and the key order then prefers v1 <= v2 <= v4), so walking
// the paper entries and keeping those that are their own representative lists every class once,
// in paper order. For a paper-form tuple t only the symmetries that bring a minimal vertex of t
// (or, with the complement, a maximal one) to vertex 0 can reach a smaller key, so at most
// 6 x (number of such vertices) images are compared instead of 48 (or 96).
#pragma once

#include <cstdint>
#include <vector>

#include "runtime/indexing.h"

namespace isoplane {

struct SchemeEnumeration {
    Scheme scheme = Scheme::Exact48;
    int r = 0;
    uint64_t entries = 0;
    std::vector<uint32_t> entry_keys;  // tupleKey of each entry's tuple (empty for Full)
    std::vector<uint32_t> remap;       // per paper index (exact schemes only)

    void entryTuple(uint64_t entry, uint8_t out[8]) const {
        if (scheme == Scheme::Full) fullUnrank(entry, r, out);
        else keyToTuple(entry_keys[entry], out);
    }
};

// Throws Error for Exact96 at an odd r (the complement is not a symmetry of the v > l' rule).
SchemeEnumeration enumerateScheme(Scheme scheme, int r, int threads);
// The checks enumerateScheme makes first: r in 2..10, and the rule above.
void checkScheme(Scheme scheme, int r);

// Every paper-form tuple's key, in paper-index order.
std::vector<uint32_t> paperFormKeys(int r);

// The smallest-key image of a paper-form tuple under the 48 (or 96) symmetries, fast version.
CanonicalForm canonicalOfPaperForm(const uint8_t t[8], int r, bool with_complement);

}  // namespace isoplane
