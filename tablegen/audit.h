// SPDX-License-Identifier: BSD-3-Clause
// Auditing a table file against the slow reference path (tablegen/reference_entry.h) and the slow
// canonical forms (runtime/indexing.h canonicalForm). Used by `tableaudit` and the tests.
//
// - Entries: every entry (r <= exhaustive_max_r) or `samples` random entries is recomputed from
//   its tuple with the reference path; flags must agree exactly; for entries that are neither
//   empty nor ambiguous, area and normal angle errors are measured.
// - Symmetry: `samples` uniformly random 8-tuples are looked up through the runtime and compared
//   with the reference fit of the tuple itself, in its own orientation; for the exact schemes the
//   entry must also be the slow canonical form's class.
// - Values: every stored entry's normal, area and residual must be finite, the area and the
//   residual not negative (a NaN compares false with every tolerance, so the sampled checks alone
//   would let it through).
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "runtime/isoplane.h"

namespace isoplane {

struct AuditOptions {
    int exhaustive_max_r = 6;
    uint64_t samples = 1000000;  // random entries (r > exhaustive_max_r) and random tuples
    uint64_t seed = 1;
    double tolerance = 1e-6;     // on area (absolute) and normal angle (radians)
    int threads = 0;             // 0: all cores
    size_t max_failures = 10;    // failing entries kept in AuditReport::failures
    // When set, called from the worker threads now and then with the entries and tuples checked
    // so far and their total (for a progress line; an audit of r = 10 takes seconds).
    std::function<void(uint64_t done, uint64_t total)> progress;
};

// One failing entry or look-up, for scripts (tableaudit --json). `value` and `expected` are
// numbers (NaN when the stored value is not finite), or text when value_text/expected_text are
// set (flags, a normal as "[x y z]"); `error` is the difference measured against `tolerance`
// (NaN when the check is exact, as flags are).
struct AuditFailure {
    std::string check;  // "entry", "lookup", "class" or "values"
    uint64_t entry = 0;  // the stored entry's index
    std::string tuple;  // "[v0 .. v7]" of the entry or the look-up, empty when not known
    std::string field;  // "flags", "area", "normal", "residual" or "class"
    double value = NAN, expected = NAN, error = NAN, tolerance = NAN;
    std::string value_text, expected_text;
    std::string message;  // the sentence first_failure would hold for it
};

struct AuditReport {
    uint64_t entries_checked = 0, tuples_checked = 0;
    double max_area_error = 0, max_angle_error = 0;            // over entries
    double max_lookup_area_error = 0, max_lookup_angle_error = 0;  // over random tuples
    uint64_t flag_mismatches = 0, class_mismatches = 0, nan_values = 0;
    uint64_t empty = 0, ambiguous = 0, hole = 0;               // stored flags over all entries
    uint64_t nonfinite_entries = 0;  // stored entries whose normal, area or residual is not finite
    std::string first_failure;                                 // empty when passed
    // The first failures (by check, then entry index), at most AuditOptions::max_failures.
    std::vector<AuditFailure> failures;
    bool passed() const { return first_failure.empty(); }
};

// The table must have been opened with Verify::Full for the checksum part of an audit.
AuditReport auditTable(const Table& table, const AuditOptions& options);

}  // namespace isoplane
