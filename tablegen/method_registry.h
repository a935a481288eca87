// SPDX-License-Identifier: BSD-3-Clause
// How each table method computes an entry, one row per Method in the order of runtime/methods.h's
// rows (its name, C twin and standard-set membership): the fast marking tablegen uses, the
// reference's own marking that tableaudit compares against, and, for a method that fits no plane,
// the entry itself. computeEntry (tablegen/entry.h) and referenceEntry (tablegen/reference_entry.h)
// read only these rows, so a method is its two rows and its functions (docs/design/registries.md).
#pragma once

#include <cstdint>

#include "runtime/isoplane.h"
#include "tablegen/entry.h"
#include "tablegen/reference_entry.h"

namespace isoplane {

struct MethodFitRow {
    Method method;
    // Bit i set: vertex i takes part in the least-squares fit. Null for a method without a plane
    // fit; its entry then comes from unfitted_entry.
    uint8_t (*marked)(const uint8_t v[8], int r, double level);
    // The reference's marking of vertex i, written apart from `marked`; null with it.
    bool (*reference_marked)(const uint8_t v[8], int r, double level, int i);
    // A straddling cell's entry for a method without a plane fit (null for the fitted ones), and
    // the reference's independent computation of it.
    EntryValue (*unfitted_entry)(const uint8_t v[8], double level);
    ReferenceEntry (*reference_unfitted_entry)(const uint8_t v[8], double level);
};

// The row of `method`. Throws Error for a value outside the enumeration.
const MethodFitRow& methodFit(Method method);

}  // namespace isoplane
