// SPDX-License-Identifier: BSD-3-Clause
// The table methods' fit rows (tablegen/method_registry.h).
#include "tablegen/method_registry.h"

#include <string>

#include "runtime/methods.h"
#include "tablegen/vector_area_entry.h"

namespace isoplane {
namespace {

constexpr MethodFitRow kMethodFits[] = {
    {Method::AllVoxels, markAllVoxels, referenceMarkedAllVoxels, nullptr, nullptr},
    {Method::EdgeCrossings, markEdgeCrossings, referenceMarkedEdgeCrossings, nullptr, nullptr},
    {Method::SansClamped, markSansClamped, referenceMarkedSansClamped, nullptr, nullptr},
    {Method::VectorArea, nullptr, nullptr, vectorAreaEntry, referenceVectorAreaEntry},
};
static_assert(sizeof kMethodFits / sizeof *kMethodFits == sizeof kMethodRows / sizeof *kMethodRows,
              "one fit row per row of runtime/methods.h");

constexpr bool fitRowsFollowMethodRows() {
    for (size_t i = 0; i < sizeof kMethodFits / sizeof *kMethodFits; ++i) {
        const MethodFitRow& f = kMethodFits[i];
        if (f.method != kMethodRows[i].method) return false;
        // Either a marking (fast and reference) or an entry of its own (fast and reference).
        const bool fitted = f.marked && f.reference_marked && !f.unfitted_entry && !f.reference_unfitted_entry;
        const bool unfitted = !f.marked && !f.reference_marked && f.unfitted_entry && f.reference_unfitted_entry;
        if (!fitted && !unfitted) return false;
    }
    return true;
}
static_assert(fitRowsFollowMethodRows(), "kMethodFits[i] is the fit of kMethodRows[i], fitted or not, both paths");

}  // namespace

const MethodFitRow& methodFit(Method method) {
    const size_t i = size_t(method);
    if (i >= sizeof kMethodFits / sizeof *kMethodFits)
        throw Error("table method " + std::to_string(i) + " is not one of " + methodNameList());
    return kMethodFits[i];
}

}  // namespace isoplane
