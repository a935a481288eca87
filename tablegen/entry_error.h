// SPDX-License-Identifier: BSD-3-Clause
// Per-entry error of an isoplane table against the trilinear isosurface of the same 8 quantized
// values (the paper's section 6 names per-entry error as future work).
//
// Derivation. The reference surface is S = {p in [0,1]^3 : t(p) = level}, t the trilinear
// interpolant of v[0..7] at the cell vertices (vertex i at ((i>>2)&1, (i>>1)&1, i&1)). Its
// vector area ∫_S n dA (n = ∇t/|∇t|, towards increasing values like the table's normal) and its
// area ∫_S dA are computed on s^3 sub-cells: on each sub-cell the six Kuhn tetrahedra sharing
// the diagonal 0-7 carry the linear interpolant of t at the sub-cell corners, and marching
// tetrahedra sums the exact vector areas of the resulting flat pieces. The error of this
// piecewise-linear surface falls as O(1/s^2) on smooth surfaces. A trilinear function restricted
// to an axis-aligned box is trilinear in the box's own coordinates, so its minimum and maximum
// over the box are at the box's corners: boxes whose 8 corners lie on one side of the level are
// skipped whole (an octree descent), and only O(s^2) sub-cells are visited.
//
// The EntryErrors section (kind 0x8001, docs/design/table-error.md) stores kEntryErrorColumns float32
// per entry, in the order of EntryErrorColumn.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "runtime/table_reader.h"
#include "runtime/isoplane.h"
#include "tablegen/orthogonal_plane_fit.h"

namespace isoplane {

enum EntryErrorColumn : int {
    kColAreaError = 0,         // table area − trilinear area (signed)
    kColAngleError = 1,        // angle(table normal, trilinear mean normal), radians; -1 undefined
    kColVectorAreaError = 2,   // |table area · table normal − ∫_S n dA|: what projected coverage sees
    kColTrilinearArea = 3,     // ∫_S dA
    kColTrilinearVector = 4,   // |∫_S n dA| (≤ ∫_S dA; the ratio is the surface's flatness)
    kColFitAngle = 5,          // angle(orthogonal-fit normal, trilinear mean normal); -1 not computed/undefined
    kColFitAreaError = 6,      // clipped area of the orthogonal-fit plane − trilinear area; 0 if not computed
    kColFitRmsDistance = 7,    // rms orthogonal distance of S to that plane; -1 not computed (the marker)
    kColSubdivision = 8,       // s used for the row
    kColNonlinearity = 9,      // Σ squared residuals of the linear fit to all 8 values (0: linear data)
};
constexpr int kEntryErrorColumns = 10;
constexpr float kNotComputed = -1.0f;

struct TrilinearSurface {
    double area = 0;
    Vec3 vector_area{{0, 0, 0}};
    SurfaceMoments moments;  // filled only when asked for
    int triangles = 0;
};

// The trilinear isosurface of vertex values v at `level` on subdivision^3 sub-cells (>= 1). A
// vertex is above the level when v > level, as in the table. Thread-safe.
TrilinearSurface trilinearSurface(const double v[8], double level, int subdivision, bool want_moments);

// One row of the EntryErrors section for an entry holding tuple v with the table's plane and
// flags; the orthogonal fit only when fit_plane. Rules: empty entries give 0 errors (both
// surfaces empty); hole entries give area error −trilinear area and angle −1; an angle is −1
// whenever either normal is undefined (zero table normal, zero trilinear vector area).
void entryErrorRow(const uint8_t v[8], double level, const Isoplane& plane, uint8_t flags, int subdivision,
                   bool fit_plane, float row[kEntryErrorColumns]);

struct TableErrorOptions {
    int subdivision = 16;
    uint64_t plane_fit_sample = UINT64_MAX;  // fit planes for this many evenly spaced entries
    int threads = 1;
    // When set, called from the workers now and then with the entries done and their total
    // (for a progress line: r = 10 takes minutes).
    std::function<void(uint64_t done, uint64_t total)> progress;
};

// Rows for every entry of an opened table (entry_count × kEntryErrorColumns floats). The
// tuples come from the scheme's enumeration (scene tables: through their scene-classes
// section). Results do not depend on the thread count.
std::vector<float> computeTableErrors(const OpenedTableFile& table, const TableErrorOptions& options);

// Writes `table` again to out_path (atomically) with `errors` as its EntryErrors section,
// replacing an existing one; the other sections keep their stored bytes. The new section is
// zstd-compressed at zstd_level (0: stored raw).
void writeTableWithErrors(const OpenedTableFile& table, const std::vector<float>& errors, size_t stride,
                          const std::string& out_path, int zstd_level);

}  // namespace isoplane
