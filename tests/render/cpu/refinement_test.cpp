// SPDX-License-Identifier: BSD-3-Clause
// Refinement's sub-cells (render/cpu/refinement.h): the lattice of interpolated samples, the
// sub-cells' order for each sign pattern of the view direction and their offsets in the lattice,
// and a sub-cell's fragment.
#include <catch2/catch.hpp>

#include <set>

#include "render/cpu/refinement.h"
#include "tests/render/cpu/cpu_scene.h"

using namespace isoplane;

namespace {

// f(x, y, z) = 1 + 2x + 3y + 5z at the cell's vertices (vertex bit 2: x, bit 1: y, bit 0: z).
float linear(double x, double y, double z) { return float(1 + 2 * x + 3 * y + 5 * z); }
void linearCell(float v[8]) {
    for (int i = 0; i < 8; ++i) v[i] = linear(i >> 2 & 1, i >> 1 & 1, i & 1);
}

}  // namespace

TEST_CASE("the sub-cell lattice interpolates the cell's samples", "[cpu][refinement]") {
    float v[8];
    linearCell(v);
    SubcellLattice lattice;
    subcellLattice(v, lattice);
    for (int ix = 0; ix < 3; ++ix)
        for (int iy = 0; iy < 3; ++iy)
            for (int iz = 0; iz < 3; ++iz) CHECK(lattice[ix][iy][iz] == linear(0.5 * ix, 0.5 * iy, 0.5 * iz));
    // One corner: which vertex is which axis.
    const float corner[8] = {0, 0, 0, 0, 8, 0, 0, 0};  // vertex 4: x = 1, y = z = 0
    subcellLattice(corner, lattice);
    CHECK(lattice[2][0][0] == 8);
    CHECK(lattice[1][0][0] == 4);
    CHECK(lattice[0][2][0] == 0);
    CHECK(lattice[0][0][2] == 0);
    CHECK(lattice[1][1][1] == 1);
}

TEST_CASE("the sub-cells' samples are the lattice's at their origin", "[cpu][refinement]") {
    float v[8];
    linearCell(v);
    SubcellLattice lattice;
    subcellLattice(v, lattice);
    for (int o = 0; o < 8; ++o) {
        const std::array<int, 3> origin{o >> 2 & 1, o >> 1 & 1, o & 1};
        float sv[8];
        subcellValues(lattice, origin, sv);
        for (int i = 0; i < 8; ++i)
            CHECK(sv[i] == linear(0.5 * (origin[0] + (i >> 2 & 1)), 0.5 * (origin[1] + (i >> 1 & 1)),
                                  0.5 * (origin[2] + (i & 1))));
    }
}

TEST_CASE("the sub-cells come in visibility order", "[cpu][refinement]") {
    for (int signs = 0; signs < 8; ++signs) {
        const std::array<double, 3> d{signs & 1 ? -0.6 : 0.6, signs & 2 ? -0.48 : 0.48, signs & 4 ? -0.64 : 0.64};
        std::set<std::array<int, 3>> seen;
        for (int k = 0; k < 8; ++k) {
            const std::array<int, 3> o = subcellOrigin(k, d);
            for (int a = 0; a < 3; ++a) CHECK((o[a] == 0 || o[a] == 1));
            seen.insert(o);
            // The first sub-cell is nearest the eye on every axis, the last farthest.
            if (k == 0)
                for (int a = 0; a < 3; ++a) CHECK(o[a] == (d[a] >= 0 ? 0 : 1));
            if (k == 7)
                for (int a = 0; a < 3; ++a) CHECK(o[a] == (d[a] >= 0 ? 1 : 0));
            for (int m = k + 1; m < 8; ++m) {
                // On the outermost axis where they differ (z, then y, then x), k is in front.
                const std::array<int, 3> p = subcellOrigin(m, d);
                int a = 2;
                while (a > 0 && o[a] == p[a]) --a;
                CHECK((p[a] - o[a]) * d[a] > 0);
            }
        }
        CHECK(seen.size() == 8);
    }
}

TEST_CASE("a sub-cell's fragment lies on its plane and faces the eye", "[cpu][refinement]") {
    ViewSpec view;
    view.azimuth_deg = 35, view.elevation_deg = 20;
    isoplane_test::CpuScene scene(view);
    const std::array<double, 3> spacing{1, 1, 1};
    const CellProjection footprint =
        buildCellProjection(scene.camera, spacing, kMarkerSteps, coverageFootprintMargin(scene.camera, spacing));
    const CoverageView cell_view = makeCoverageView(scene.camera, spacing, footprint);
    const CoverageView subcell_view = makeSubcellView(cell_view, footprint.K);
    scene.t.subcell_view = &subcell_view;
    // The plane x = 0.5 of a sub-cell, values rising or falling along x.
    const float rising[8] = {0, 0, 0, 0, 1, 1, 1, 1}, falling[8] = {1, 1, 1, 1, 0, 0, 0, 0};
    SubcellFragment a, b;
    const bool drawn_a = subcellFragment(scene.t, rising, 0.5f, &a);
    const bool drawn_b = subcellFragment(scene.t, falling, 0.5f, &b);
    CHECK(drawn_a != drawn_b);  // opposite normals: exactly one faces the eye
    const SubcellFragment& f = drawn_a ? a : b;
    CHECK(std::fabs(f.normal[0]) == Approx(1).margin(1e-3));
    CHECK(f.rho == Approx(0.5 * f.normal[0]).margin(1e-3));
    const float flat[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    CHECK_FALSE(subcellFragment(scene.t, flat, 0.5f, &a));  // no crossing
}
