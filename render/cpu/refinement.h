// SPDX-License-Identifier: BSD-3-Clause
// Refinement (paper section 7: "subdivide the cell, interpolating interior values as necessary,
// and recursively apply our surface approximation method to the resulting sub-cells"), one level,
// in coverage mode: a cell whose entry's vector-area error exceeds RenderOptions::refine is drawn
// as its 2 x 2 x 2 sub-cells. The cell's real samples are interpolated trilinearly at the 27
// points of the sub-cells; each sub-cell is quantized with its own range (cell mode, section 5.1),
// looked up, and drawn like a cell at half size (coverage.h's sub-cell view, its parent's
// footprint with the marker shifted), the sub-cells in visibility order, shaded with the
// sub-cell's gradient. The coverage composite step (render/cpu/composite_coverage.h) draws them.
// Internal to the renderer.
#pragma once

#include <array>
#include <cstdint>

#include "render/coverage.h"
#include "render/traversal.h"

namespace isoplane {

// The samples v (vertex numbering of the table: bit 2 x, bit 1 y, bit 0 z) interpolated
// trilinearly at the points (ix, iy, iz) / 2 of the cell, ix, iy, iz in {0, 1, 2}.
using SubcellLattice = float[3][3][3];
void subcellLattice(const float v[8], SubcellLattice& lattice);

// The origin (ox, oy, oz) in {0, 1}^3, in half cells, of the k-th sub-cell (k in [0, 8)) in
// visibility order for view direction d: z outer, y, x inner, each axis rising when d's component
// is >= 0 (the order of the cells themselves, traversal.h).
std::array<int, 3> subcellOrigin(int k, const std::array<double, 3>& d);

// The eight samples of the sub-cell at origin o, in vertex numbering.
void subcellValues(const SubcellLattice& lattice, const std::array<int, 3>& o, float sv[8]);

// A sub-cell's fragment: its table normal, its shape in the sub-cell view, its samples relative
// to the first and its plane offset.
struct SubcellFragment {
    float normal[3];
    FragmentShape shape;
    float rel[8];
    float rho;
};

// The fragment of the sub-cell with samples sv at isovalue iso (relative to the parent's first
// sample, as CellWork::value), for t's table, level and range. False when it draws nothing:
// no crossing, a missing tuple (recorded in t as the traversal records it), a normal that is not
// a unit normal, facing away from the eye, or no shape.
bool subcellFragment(Traversal& t, const float sv[8], float iso, SubcellFragment* out);

// The sub-cell fragment's packed colour: the shading of its samples' gradient at the fragment, in
// world orientation; the table's normal where that vanishes or is not finite, or with table
// normals.
uint32_t subcellColor(const Traversal& t, const SubcellFragment& f);

}  // namespace isoplane
