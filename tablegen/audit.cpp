// SPDX-License-Identifier: BSD-3-Clause
// Table audit (tablegen/audit.h).
#include "tablegen/audit.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <random>
#include <sstream>

#include "runtime/indexing.h"
#include "common/parallel.h"
#include "tablegen/reference_entry.h"

namespace isoplane {
namespace {

long double angleBetween(const float a[3], const std::array<long double, 3>& b) {
    const long double cx = a[1] * b[2] - a[2] * b[1], cy = a[2] * b[0] - a[0] * b[2], cz = a[0] * b[1] - a[1] * b[0];
    const long double dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    return std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), dot);
}

int checkRank(const std::string& check) {
    return check == "values" ? 0 : check == "class" ? 1 : check == "entry" ? 2 : 3;
}

bool failureBefore(const AuditFailure& a, const AuditFailure& b) {
    const int ra = checkRank(a.check), rb = checkRank(b.check);
    if (ra != rb) return ra < rb;
    if (a.entry != b.entry) return a.entry < b.entry;
    if (a.tuple != b.tuple) return a.tuple < b.tuple;
    return a.field < b.field;
}

// Keeps the `max` first failures in order: a worker meets its failures in any order (random
// samples), and the report must not depend on which thread got which.
void keepFirst(std::vector<AuditFailure>& kept, AuditFailure&& f, size_t max) {
    if (max == 0 || (kept.size() == max && !failureBefore(f, kept.back()))) return;
    kept.insert(std::upper_bound(kept.begin(), kept.end(), f, failureBefore), std::move(f));
    if (kept.size() > max) kept.pop_back();
}

struct Accumulator {
    std::mutex mutex;
    AuditReport& report;
    size_t max_failures;
    Accumulator(AuditReport& r, size_t max) : report(r), max_failures(max) {}
    void fail(const std::string& message) {
        std::lock_guard<std::mutex> lock(mutex);
        if (report.first_failure.empty()) report.first_failure = message;
    }
    // Folds one worker's figures into the report: maxima of the errors, sums of the counts.
    void merge(const AuditReport& local) {
        std::lock_guard<std::mutex> lock(mutex);
        report.max_area_error = std::max(report.max_area_error, local.max_area_error);
        report.max_angle_error = std::max(report.max_angle_error, local.max_angle_error);
        report.max_lookup_area_error = std::max(report.max_lookup_area_error, local.max_lookup_area_error);
        report.max_lookup_angle_error = std::max(report.max_lookup_angle_error, local.max_lookup_angle_error);
        report.flag_mismatches += local.flag_mismatches;
        report.class_mismatches += local.class_mismatches;
        report.nan_values += local.nan_values;
        report.tuples_checked += local.tuples_checked;
        for (AuditFailure f : local.failures) keepFirst(report.failures, std::move(f), max_failures);
    }
};

std::string tupleText(const uint8_t v[8]) {
    std::ostringstream s;
    s << "[";
    for (int i = 0; i < 8; ++i) s << (i ? " " : "") << int(v[i]);
    s << "]";
    return s.str();
}

// Compares one stored or looked-up value with the reference; returns the errors measured.
struct Comparison {
    double area_error = 0, angle_error = 0;
    bool flags_match = true, has_nan = false;
};

std::string json9(double x) {
    std::ostringstream s;
    s.precision(9);
    s << x;
    return s.str();
}

std::string normalText(const float n[3]) {
    std::ostringstream s;
    s.precision(9);
    s << "[" << n[0] << " " << n[1] << " " << n[2] << "]";
    return s.str();
}

std::string normalText(const std::array<long double, 3>& n) {
    const float f[3] = {float(n[0]), float(n[1]), float(n[2])};
    return normalText(f);
}

// The failures one comparison shows, kept in `local` (flags, then area and normal beyond the
// tolerance). check: "entry" or "lookup".
void recordFailures(const char* check, uint64_t entry, const uint8_t tuple[8], const Isoplane& plane, uint8_t flags,
                    const ReferenceEntry& ref, const Comparison& c, const AuditOptions& options,
                    AuditReport& local);

Comparison compare(const Isoplane& plane, uint8_t flags, const ReferenceEntry& ref) {
    Comparison c;
    for (float x : {plane.normal[0], plane.normal[1], plane.normal[2], plane.area}) c.has_nan |= !std::isfinite(x);
    c.flags_match = (flags & (kFlagEmpty | kFlagAmbiguous | kFlagHole)) == ref.flags;
    if (!c.flags_match || (ref.flags & (kFlagEmpty | kFlagAmbiguous))) return c;
    c.area_error = double(std::fabs(plane.area - ref.area));
    c.angle_error = double(angleBetween(plane.normal, ref.normal));
    return c;
}

void recordFailures(const char* check, uint64_t entry, const uint8_t tuple[8], const Isoplane& plane, uint8_t flags,
                    const ReferenceEntry& ref, const Comparison& c, const AuditOptions& options, AuditReport& local) {
    AuditFailure f;
    f.check = check;
    f.entry = entry;
    f.tuple = tupleText(tuple);
    if (!c.flags_match) {
        f.field = "flags";
        f.value_text = flagNames(flags & (kFlagEmpty | kFlagAmbiguous | kFlagHole));
        f.expected_text = flagNames(ref.flags);
        f.message = std::string(check) + " " + std::to_string(entry) + " " + f.tuple + " has flags " + f.value_text +
                    ", the reference says " + f.expected_text;
        keepFirst(local.failures, std::move(f), options.max_failures);
        return;
    }
    if (!(c.area_error <= options.tolerance) && !(ref.flags & (kFlagEmpty | kFlagAmbiguous))) {
        AuditFailure a = f;
        a.field = "area";
        a.value = plane.area, a.expected = double(ref.area), a.error = c.area_error, a.tolerance = options.tolerance;
        a.message = std::string(check) + " " + std::to_string(entry) + " " + a.tuple + " has area " +
                    json9(a.value) + ", the reference says " + json9(a.expected);
        keepFirst(local.failures, std::move(a), options.max_failures);
    }
    if (!(c.angle_error <= options.tolerance) && !(ref.flags & (kFlagEmpty | kFlagAmbiguous))) {
        f.field = "normal";
        f.value_text = normalText(plane.normal), f.expected_text = normalText(ref.normal);
        f.error = c.angle_error, f.tolerance = options.tolerance;
        f.message = std::string(check) + " " + std::to_string(entry) + " " + f.tuple + " has normal " + f.value_text +
                    ", the reference says " + f.expected_text + " (angle error in radians)";
        keepFirst(local.failures, std::move(f), options.max_failures);
    }
}

// Every stored entry's normal, area and residual: finite, the area and the residual >= 0.
void checkStoredValues(const Table& table, const AuditOptions& options, AuditReport& report, Accumulator& acc) {
    const uint64_t n = table.info().entries;
    const Isoplane* g = table.geometry();
    const float* residual = table.residuals();
    for (uint64_t i = 0; i < n; ++i) {
        const float values[5] = {g[i].normal[0], g[i].normal[1], g[i].normal[2], g[i].area, residual[i]};
        const char* fields[5] = {"normal", "normal", "normal", "area", "residual"};
        bool finite = true;
        int bad = -1;
        for (int k = 0; k < 5; ++k) {
            finite &= std::isfinite(values[k]);
            if (bad < 0 && (!std::isfinite(values[k]) || (k >= 3 && values[k] < 0))) bad = k;
        }
        report.nonfinite_entries += !finite;
        // Entries come in order: once the list is full and a message kept, later ones add nothing.
        if (bad < 0 || (report.failures.size() >= options.max_failures && !report.first_failure.empty())) continue;
        AuditFailure f;
        f.check = "values";
        f.entry = i;
        f.field = fields[bad];
        f.value = values[bad];
        if (bad < 3) f.value_text = normalText(g[i].normal);
        std::ostringstream s;
        s << "entry " << i << " has " << (bad < 3 ? "normal " + normalText(g[i].normal) : std::string(fields[bad]))
          << (bad < 3 ? "" : " " + json9(values[bad]))
          << (std::isfinite(values[bad]) ? ", which is negative" : ", which is not a finite number");
        f.message = s.str();
        acc.fail(f.message);
        keepFirst(report.failures, std::move(f), options.max_failures);
    }
    if (report.nonfinite_entries)
        acc.fail(std::to_string(report.nonfinite_entries) + " stored entries have a normal, area or residual that is not finite");
}

// The stored entries' flags, counted into the report.
void countStoredFlags(const Table& table, AuditReport& report) {
    for (uint64_t i = 0; i < table.info().entries; ++i) {
        report.empty += table.flags()[i] & kFlagEmpty ? 1 : 0;
        report.ambiguous += table.flags()[i] & kFlagAmbiguous ? 1 : 0;
        report.hole += table.flags()[i] & kFlagHole ? 1 : 0;
    }
}

// Exact schemes: the key of each entry's representative, from the remap words of every paper
// index (0xFFFFFFFF for an entry no index reaches); an index whose symmetry leads to another
// representative than its class's is a class mismatch.
std::vector<uint32_t> representativeKeys(const Table& table, const PaperIndexer& paper, AuditReport& report,
                                         Accumulator& acc) {
    const TableInfo& info = table.info();
    const int r = info.r;
    std::vector<uint32_t> tuple_of_entry(info.entries, 0xFFFFFFFFu);
    const uint32_t* remap = table.remap();
    for (uint64_t p = 0; p < info.index_entries; ++p) {
        uint8_t c[8], rep[8];
        paper.unrank(p, c);
        const uint32_t w = remap[p];
        if (w == kRemapMissing) continue;  // a class a scene table does not hold
        const bool complement = remapComplement(w);
        if (complement)
            for (auto& x : c) x = uint8_t(r - 1 - x);
        applySymmetry(int(remapSymmetry(w)), c, rep);
        const uint32_t key = tupleKey(rep);
        uint32_t& slot = tuple_of_entry[remapClass(w)];
        if (slot == 0xFFFFFFFFu) slot = key;
        else if (slot != key) {
            ++report.class_mismatches;
            AuditFailure f;
            f.check = "class", f.entry = remapClass(w), f.tuple = tupleText(c), f.field = "remap";
            f.message = "paper index " + std::to_string(p) + " maps to class " + std::to_string(remapClass(w)) +
                        " through a symmetry that does not reach that class's representative";
            acc.fail(f.message);
            keepFirst(report.failures, std::move(f), acc.max_failures);
        }
    }
    return tuple_of_entry;
}

// Reports progress every 4096 checks of a worker, over the entries and the tuples together.
struct AuditProgress {
    const AuditOptions& options;
    uint64_t total;
    std::atomic<uint64_t> done{0};
    void tick(uint64_t k) {
        if (options.progress && (k & 4095) == 4095) options.progress(done += 4096, total);
    }
};

// What the entry check needs: the table, how its entries map to tuples, and where results go.
struct EntryAudit {
    const Table& table;
    const AuditOptions& options;
    const PaperIndexer& paper;
    const std::vector<uint32_t>& tuple_of_entry;  // exact schemes
    Accumulator& acc;
    AuditProgress& progress;
};

// The entries begin..end of the check (all entries when exhaustive, else random ones), each
// from the tuple it stores, against the reference.
void checkEntryRange(const EntryAudit& a, bool exhaustive, uint64_t begin, uint64_t end) {
    const TableInfo& info = a.table.info();
    const int r = info.r;
    const bool exact = info.scheme == Scheme::Exact48 || info.scheme == Scheme::Exact96;
    std::mt19937_64 rng(a.options.seed * 7919 + begin);
    AuditReport local;
    for (uint64_t k = begin; k < end; ++k) {
        const uint64_t e = exhaustive ? k : rng() % info.entries;
        uint8_t t[8];
        if (info.scheme == Scheme::Full) fullUnrank(e, r, t);
        else if (info.scheme == Scheme::Paper) a.paper.unrank(e, t);
        else keyToTuple(a.tuple_of_entry[e], t);
        if (exact && canonicalForm(t, r, info.scheme == Scheme::Exact96).key != tupleKey(t)) {
            ++local.class_mismatches;
            AuditFailure f;
            f.check = "class", f.entry = e, f.tuple = tupleText(t), f.field = "class";
            f.message = "entry " + std::to_string(e) + " holds " + tupleText(t) + ", which is not its class's representative";
            a.acc.fail(f.message);
            keepFirst(local.failures, std::move(f), a.options.max_failures);
        }
        const ReferenceEntry ref = referenceEntry(t, r, info.level, info.method);
        const Comparison c = compare(a.table.geometry()[e], a.table.flags()[e], ref);
        local.nan_values += c.has_nan;
        recordFailures("entry", e, t, a.table.geometry()[e], a.table.flags()[e], ref, c, a.options, local);
        if (!c.flags_match) {
            ++local.flag_mismatches;
            a.acc.fail("entry " + std::to_string(e) + " " + tupleText(t) + " has flags " + flagNames(a.table.flags()[e]) +
                       ", the reference says " + flagNames(ref.flags));
        }
        local.max_area_error = std::max(local.max_area_error, c.area_error);
        local.max_angle_error = std::max(local.max_angle_error, c.angle_error);
        a.progress.tick(k - begin);
    }
    a.acc.merge(local);
}

// The random tuples begin..end through the runtime's look-up, against the reference of the tuple
// itself.
void checkLookupRange(const Table& table, const AuditOptions& options, Accumulator& acc, AuditProgress& progress,
                      uint64_t begin, uint64_t end) {
    const TableInfo& info = table.info();
    std::mt19937_64 rng(options.seed * 104729 + begin);
    AuditReport local;
    for (uint64_t k = begin; k < end; ++k) {
        uint8_t v[8];
        for (auto& x : v) x = uint8_t(rng() % uint64_t(info.r));
        const LookupResult got = table.lookupFull(v);
        if (got.flags & kFlagMissing) continue;  // scene tables hold only their scene's classes
        const ReferenceEntry ref = referenceEntry(v, info.r, info.level, info.method);
        const Comparison c = compare(got.plane, got.flags, ref);
        local.nan_values += c.has_nan;
        recordFailures("lookup", got.entry, v, got.plane, got.flags, ref, c, options, local);
        if (!c.flags_match) {
            ++local.flag_mismatches;
            acc.fail("look-up of " + tupleText(v) + " has flags " + flagNames(got.flags) + ", the reference says " +
                     flagNames(ref.flags));
        }
        local.max_lookup_area_error = std::max(local.max_lookup_area_error, c.area_error);
        local.max_lookup_angle_error = std::max(local.max_lookup_angle_error, c.angle_error);
        ++local.tuples_checked;
        progress.tick(k - begin);
    }
    acc.merge(local);
}

// The largest errors against the tolerance, and any value that is not finite.
void checkTolerances(const AuditReport& report, const AuditOptions& options, Accumulator& acc) {
    auto check = [&](double value, const char* what) {
        if (value > options.tolerance) {
            std::ostringstream s;
            s << what << " " << value << " exceeds the tolerance " << options.tolerance;
            acc.fail(s.str());
        }
    };
    check(report.max_area_error, "maximum entry area error");
    check(report.max_angle_error, "maximum entry normal angle error (rad)");
    check(report.max_lookup_area_error, "maximum look-up area error");
    check(report.max_lookup_angle_error, "maximum look-up normal angle error (rad)");
    if (report.nan_values) acc.fail(std::to_string(report.nan_values) + " values are not finite");
}

}  // namespace

AuditReport auditTable(const Table& table, const AuditOptions& options) {
    AuditReport report;
    Accumulator acc(report, options.max_failures);
    const TableInfo& info = table.info();
    const int threads = options.threads > 0 ? options.threads : defaultThreadCount();
    countStoredFlags(table, report);
    checkStoredValues(table, options, report, acc);

    // 1. Entries, each from the tuple it stores.
    const bool exact = info.scheme == Scheme::Exact48 || info.scheme == Scheme::Exact96;
    const PaperIndexer paper(info.r);
    const std::vector<uint32_t> tuple_of_entry =
        exact ? representativeKeys(table, paper, report, acc) : std::vector<uint32_t>();
    const bool exhaustive = info.r <= options.exhaustive_max_r;
    const uint64_t entry_count = exhaustive ? info.entries : std::min<uint64_t>(options.samples, info.entries);
    AuditProgress progress{options, entry_count + options.samples};
    const EntryAudit entries{table, options, paper, tuple_of_entry, acc, progress};
    parallelFor(entry_count, threads,
                [&](uint64_t begin, uint64_t end) { checkEntryRange(entries, exhaustive, begin, end); });
    report.entries_checked = entry_count;

    // 2. Random tuples through the runtime, against the reference of the tuple itself.
    parallelFor(options.samples, threads,
                [&](uint64_t begin, uint64_t end) { checkLookupRange(table, options, acc, progress, begin, end); });

    checkTolerances(report, options, acc);
    return report;
}

}  // namespace isoplane
