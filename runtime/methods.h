// SPDX-License-Identifier: BSD-3-Clause
// The table methods (runtime/isoplane.h, Method) as rows, one per method in enumerator order:
// everything the runtime, the C API, the tools' help and Python say about a method comes from its
// row (methodName, parseMethod, the --method lists, Python's messages, the standard set). The
// fits themselves are tablegen's rows (tablegen/method_registry.h), which follow these one for
// one. tests/structure/check_c_enums.py checks that every row's C enumerator is in isoplane_c.h
// and that every row's name appears in the user docs or the help.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "runtime/isoplane.h"

namespace isoplane {

struct MethodRow {
    Method method;
    const char* name;          // file names, --method, Python's method=: "edge-crossings"
    const char* c_enumerator;  // its twin in runtime/isoplane_c.h
    bool standard;             // one of the standard table set's methods (tables/MANIFEST.tsv)
    const char* summary;       // one line for help and docs: what the table entry is
};

constexpr MethodRow kMethodRows[] = {
    {Method::AllVoxels, "all-voxels", "ISOPLANE_METHOD_ALL_VOXELS", true,
     "least-squares plane through all 8 vertices"},
    {Method::EdgeCrossings, "edge-crossings", "ISOPLANE_METHOD_EDGE_CROSSINGS", true,
     "least-squares plane through the ends of the edges that cross the level"},
    {Method::SansClamped, "sans-clamped", "ISOPLANE_METHOD_SANS_CLAMPED", true,
     "least-squares plane through every vertex but those at 0 or r-1 amid equal neighbours"},
    {Method::VectorArea, "vector-area", "ISOPLANE_METHOD_VECTOR_AREA", false,
     "no fit: the exact vector area of the cell's trilinear patch"},
};
static_assert(sizeof kMethodRows / sizeof *kMethodRows == size_t(kMethodCount), "one row per Method");

constexpr bool methodRowsInEnumeratorOrder() {
    for (size_t i = 0; i < size_t(kMethodCount); ++i)
        if (size_t(kMethodRows[i].method) != i) return false;
    return true;
}
static_assert(methodRowsInEnumeratorOrder(), "kMethodRows[i] is the row of Method(i)");

// The standard set's methods, in row order (tablegen's default --method list).
inline std::vector<Method> standardMethods() {
    std::vector<Method> out;
    for (const MethodRow& row : kMethodRows)
        if (row.standard) out.push_back(row.method);
    return out;
}

// Every method's name, in row order, joined by `separator`: "all-voxels, edge-crossings, ...".
inline std::string methodNameList(const char* separator = ", ") {
    std::string out;
    for (const MethodRow& row : kMethodRows) out += (out.empty() ? "" : separator) + std::string(row.name);
    return out;
}

// The standard set's method names, in row order, joined by `separator`.
inline std::string standardMethodNames(const char* separator = ",") {
    std::string out;
    for (const MethodRow& row : kMethodRows)
        if (row.standard) out += (out.empty() ? "" : separator) + std::string(row.name);
    return out;
}

}  // namespace isoplane
