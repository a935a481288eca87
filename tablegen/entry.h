// SPDX-License-Identifier: BSD-3-Clause
// One isoplane table entry from one 8-tuple: marking, least-squares fit and clipping, exactly as
// paper section 4.1 describes (the decisions where it is vague are in docs/design/tables.md):
// - a vertex is above the level when v > level; the cell straddles when some vertex is above and
//   some is not; a cell that does not straddle is `empty` (area 0, normal 0, residual 0);
// - all-voxels marks every vertex; edge-crossings marks both ends of every edge whose ends lie on
//   opposite sides; sans-clamped unmarks a vertex whose value is 0 or r-1 and whose three
//   neighbours all have that same value, and marks every other vertex;
// - f = Ax + By + Cz + D minimises the squared residuals over the marked vertices; a marked set
//   that does not determine f (fewer than 4 affinely independent points) takes the minimum-norm
//   solution and is flagged `ambiguous`, and so is a fit with A = B = C = 0 (then area 0);
// - the plane f = level is clipped to the unit cell; a straddling cell whose plane misses the
//   cell (area 0) is flagged `hole`.
#pragma once

#include <cstdint>

#include "runtime/isoplane.h"

namespace isoplane {

struct EntryValue {
    Isoplane plane{{0, 0, 0}, 0};
    float residual = 0;
    uint8_t flags = 0;
};

// Bit i set: vertex i is marked (0 for a method that fits no plane).
uint8_t markedVertices(const uint8_t v[8], int r, double level, Method method);
// The markings of the least-squares methods, as tablegen/method_registry.h's rows name them.
uint8_t markAllVoxels(const uint8_t v[8], int r, double level);
uint8_t markEdgeCrossings(const uint8_t v[8], int r, double level);
uint8_t markSansClamped(const uint8_t v[8], int r, double level);

// The fast path used by tablegen (tablegen/plane_fit.h, tablegen/plane_clip.h).
EntryValue computeEntry(const uint8_t v[8], int r, double level, Method method);

}  // namespace isoplane
