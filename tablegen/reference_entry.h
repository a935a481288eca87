// SPDX-License-Identifier: BSD-3-Clause
// The slow, independent reference for one table entry, kept beside the fast path (zstd's
// educational decoder is the model): the same specification (tablegen/entry.h), different code.
// Marking walks an explicit list of the cube's 12 edges; the fit solves the 4x4 normal equations
// in long double by Gaussian elimination with partial pivoting; the area comes from the polygon
// of all plane-edge intersections ordered by angle in the plane, by the 3-D shoelace formula.
// The vector-area method integrates each face's super-level set by Gauss-Legendre quadrature
// instead of the fast path's closed form.
// tableaudit compares every table entry (or a sample) with this.
#pragma once

#include <array>

#include "tablegen/entry.h"

namespace isoplane {

struct ReferenceEntry {
    std::array<long double, 3> normal{};  // unit gradient, 0 when empty or zero gradient
    long double area = 0;
    long double residual = 0;
    uint8_t flags = 0;
};

ReferenceEntry referenceEntry(const uint8_t v[8], int r, double level, Method method);

// The reference's markings (vertex i marked?) of the least-squares methods and its vector-area
// entry, as tablegen/method_registry.h's rows name them.
bool referenceMarkedAllVoxels(const uint8_t v[8], int r, double level, int i);
bool referenceMarkedEdgeCrossings(const uint8_t v[8], int r, double level, int i);
bool referenceMarkedSansClamped(const uint8_t v[8], int r, double level, int i);
ReferenceEntry referenceVectorAreaEntry(const uint8_t v[8], double level);

// Area of n . p = c inside the unit cube by the brute-force polygon.
long double referencePlaneArea(const std::array<long double, 3>& n, long double c);

}  // namespace isoplane
