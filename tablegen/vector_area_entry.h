// SPDX-License-Identifier: BSD-3-Clause
// The vector-area table method: the entry's area and normal are the exact vector area of the
// trilinear isosurface patch of the cell's 8 values, A = ∫_S n dA (n = ∇t/|∇t|, towards
// increasing values), stored as area |A| and normal A/|A|.
//
// Why: a renderer that projects an entry along a view direction d covers |A·d| of the image
// plane for any single-sheeted patch, so this method has the exact projected area where the
// paper's least-squares planes (section 4.1) over- or under-cover, and it has no holes: every
// straddling cell with a non-zero vector area draws something.
//
// Derivation. Let V = {p in [0,1]^3 : t(p) > level}. Its boundary is S together with the parts of
// the six faces where t > level, and a closed surface has zero vector area, so
//     ∫_S n dA = Σ_faces n_out · area(face ∩ {t > level})
// (n on S points out of V's complement, i.e. into V). This is Stokes' ½∮ x × dx over the
// patch's boundary curves, evaluated as face areas. On each face t is bilinear; along one face
// coordinate it is linear for a fixed other coordinate, so the super-level set's length per
// line is a ratio of two linear functions between break points where a face edge value crosses
// the level, and its integral has the closed form in superLevelArea's comment.
//
// Decisions: a vertex is above when v > level, as for the paper's methods; a cell that does not
// straddle is `empty`; a straddling cell whose vector area vanishes (|A| below 1e-12, e.g. two
// opposite caps whose normals cancel) is `ambiguous` with area 0; the method never flags
// `hole`; the residual column is 0 (there is no fit).
#pragma once

#include <array>
#include <cstdint>

#include "tablegen/entry.h"

namespace isoplane {

// Area of {(u, v) in [0,1]^2 : f(u, v) > level} for the bilinear f with corner values
// f(0,0) = f00, f(1,0) = f10, f(0,1) = f01, f(1,1) = f11. Exact up to rounding.
double superLevelArea(double f00, double f10, double f01, double f11, double level);

// ∫_S n dA of the trilinear patch of v (vertex i at ((i>>2)&1, (i>>1)&1, i&1)) at `level`.
std::array<double, 3> trilinearVectorArea(const double v[8], double level);

// The table entry of the vector-area method for a tuple that straddles the level (computeEntry
// flags the others empty first); decisions above.
EntryValue vectorAreaEntry(const uint8_t v[8], double level);

}  // namespace isoplane
