// SPDX-License-Identifier: BSD-3-Clause
// Refinement's sub-cells (render/cpu/refinement.h).
#include "render/cpu/refinement.h"

#include <algorithm>
#include <cmath>

#include "render/cell_samples.h"
#include "render/cpu/entries.h"

namespace isoplane {

void subcellLattice(const float v[8], SubcellLattice& lattice) {
    for (int ix = 0; ix < 3; ++ix)
        for (int iy = 0; iy < 3; ++iy)
            for (int iz = 0; iz < 3; ++iz) {
                const float x = 0.5f * ix, y = 0.5f * iy, z = 0.5f * iz;
                const float c00 = v[0] + (v[4] - v[0]) * x, c01 = v[1] + (v[5] - v[1]) * x;
                const float c10 = v[2] + (v[6] - v[2]) * x, c11 = v[3] + (v[7] - v[3]) * x;
                const float c0 = c00 + (c10 - c00) * y, c1 = c01 + (c11 - c01) * y;
                lattice[ix][iy][iz] = c0 + (c1 - c0) * z;
            }
}

std::array<int, 3> subcellOrigin(int k, const std::array<double, 3>& d) {
    const int xi = k & 1, yi = (k >> 1) & 1, zi = (k >> 2) & 1;
    return {d[0] >= 0 ? xi : 1 - xi, d[1] >= 0 ? yi : 1 - yi, d[2] >= 0 ? zi : 1 - zi};
}

void subcellValues(const SubcellLattice& lattice, const std::array<int, 3>& o, float sv[8]) {
    for (int i = 0; i < 8; ++i) sv[i] = lattice[o[0] + ((i >> 2) & 1)][o[1] + ((i >> 1) & 1)][o[2] + (i & 1)];
}

bool subcellFragment(Traversal& t, const float sv[8], float iso, SubcellFragment* out) {
    double sd[8];
    bool above = false, below = false;
    for (int i = 0; i < 8; ++i) {
        sd[i] = sv[i];
        above |= sv[i] > iso, below |= !(sv[i] > iso);
    }
    if (!(above && below)) return false;
    uint8_t q[8];
    quantizeCell(sd, iso, t.level, t.r, int(std::floor(t.level)), q);
    const LookupResult found = t.table->lookupFull(q);
    if (found.flags & kFlagMissing) {
        recordMissing(t, q);
        return false;
    }
    const float* n = found.plane.normal;
    if (!(n[0] * n[0] + n[1] * n[1] + n[2] * n[2] > 0.25f)) return false;
    const CoverageView& view = *t.subcell_view;
    const double ne = n[0] * view.e[0] + n[1] * view.e[1] + n[2] * view.e[2];
    if (!(ne > 0)) return false;
    if (!makeFragmentShape(view, n, q, t.level, &out->shape)) return false;
    std::copy(n, n + 3, out->normal);
    for (int i = 0; i < 8; ++i) out->rel[i] = sv[i] - sv[0];
    out->rho = planeOffset(out->shape, out->rel, iso - sv[0]);
    return true;
}

uint32_t subcellColor(const Traversal& t, const SubcellFragment& f) {
    const float* n = f.normal;
    float centre[3], g[3];
    const float off = f.rho - 0.5f * (n[0] + n[1] + n[2]);
    for (int k = 0; k < 3; ++k) centre[k] = std::clamp(0.5f + off * n[k], 0.0f, 1.0f);
    trilinearGradient(f.rel, centre, g);
    // The factor 2 of the sub-cell's units does not change the direction.
    float nx = -g[0] * float(t.inv_spacing[0]), ny = -g[1] * float(t.inv_spacing[1]),
          nz = -g[2] * float(t.inv_spacing[2]);
    if (t.normals == NormalSource::Table || (nx == 0 && ny == 0 && nz == 0) || !std::isfinite(nx + ny + nz))
        nx = -n[0] * float(t.inv_spacing[0]), ny = -n[1] * float(t.inv_spacing[1]), nz = -n[2] * float(t.inv_spacing[2]);
    return t.normal_shading->color(nx, ny, nz);
}

}  // namespace isoplane
