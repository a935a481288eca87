// SPDX-License-Identifier: BSD-3-Clause
// The refinement's sub-cells (render/coverage.h: makeSubcellView, subcellShift): a sub-cell
// (ox, oy, oz) drawn with the sub-cell view at its parent's marker shifted by subcellShift covers
// exactly the sub-samples whose rays meet its plane inside the half-size cell at offset
// (ox, oy, oz) / 2 of the parent, worked out in the parent's index coordinates; the shift is the
// projection of that offset, from the camera alone; the view's index steps double and its screen
// steps halve.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "render/coverage.h"
#include "render/fragment_masks.h"
#include "render/camera/projection_table.h"
#include "render/camera/camera.h"

using namespace isoplane;

namespace {

struct Scene {
    Camera cam;
    std::array<double, 3> spacing;
    CoverageView cell_view, sub_view;
    int K = 0;
};

Scene makeScene(const ViewSpec& spec, const std::array<double, 3>& spacing) {
    Scene s;
    s.spacing = spacing;
    s.cam = makeCamera(spec, {64, 64, 64}, spacing);
    const CellProjection footprint = buildCellProjection(s.cam, spacing, kMarkerSteps, coverageFootprintMargin(s.cam, spacing));
    s.K = footprint.K;
    s.cell_view = makeCoverageView(s.cam, spacing, footprint);
    s.sub_view = makeSubcellView(s.cell_view, s.K);
    return s;
}

const std::vector<std::pair<ViewSpec, std::array<double, 3>>>& scenes() {
    static const std::vector<std::pair<ViewSpec, std::array<double, 3>>> list = {
        {ViewSpec{30, 20, false, {0, 0, -1}, 1.0}, {1, 1, 1}},
        {ViewSpec{-110, -40, false, {0, 0, -1}, 1.2}, {1, 1, 1}},
        {ViewSpec{0, 0, true, {0.4, -0.3, -1}, 0.8}, {1, 1.5, 2}},
    };
    return list;
}

// Whether the ray through sub-sample (i, j) of footprint pixel (col, row), marker (fu, fv) of the
// parent cell, meets n.x = rho (sub-cell units) inside the dilated sub-cell o, by more than margin.
bool clearlyCovered(const Scene& sc, const FragmentShape& s, float rho, const int o[3], float fu, float fv, int col,
                    int row, int i, int j, double margin) {
    const CoverageView& p = sc.cell_view;
    const double su = col + (2 * i + 1) / 8.0 - (p.vertex0[0] + fu);
    const double sv = row + (2 * j + 1) / 8.0 - (p.vertex0[1] + fv);
    // Parent index point X(t) = su a + sv b + t e; sub-cell point x = 2 X - o.
    double n_base = 0, n_e = 0;
    for (int k = 0; k < 3; ++k) {
        n_base += s.normal[k] * (2 * (su * p.a[k] + sv * p.b[k]) - o[k]);
        n_e += s.normal[k] * 2 * p.e[k];
    }
    const double t = (rho - n_base) / n_e;
    for (int k = 0; k < 3; ++k) {
        const double x = 2 * (su * p.a[k] + sv * p.b[k] + t * p.e[k]) - o[k];
        if (!(x + p.dilation > margin && 1 + p.dilation - x > margin)) return false;
    }
    return true;
}

}  // namespace

TEST_CASE("sub-cell view: index steps doubled, screen steps halved, the parent's marker origin", "[refine]") {
    for (const auto& spec : scenes()) {
        const Scene sc = makeScene(spec.first, spec.second);
        for (int k = 0; k < 3; ++k) {
            CHECK(sc.sub_view.a[k] == 2 * sc.cell_view.a[k]);
            CHECK(sc.sub_view.b[k] == 2 * sc.cell_view.b[k]);
            CHECK(sc.sub_view.e[k] == 2 * sc.cell_view.e[k]);
            CHECK(sc.sub_view.step[k][0] == sc.cell_view.step[k][0] / 2);
            CHECK(sc.sub_view.step[k][1] == sc.cell_view.step[k][1] / 2);
        }
        CHECK(sc.sub_view.vertex0 == sc.cell_view.vertex0);
    }
}

TEST_CASE("sub-cell shift: the screen offset of (ox, oy, oz) / 2, from the camera alone", "[refine]") {
    for (const auto& spec : scenes()) {
        const Scene sc = makeScene(spec.first, spec.second);
        for (int o = 0; o < 8; ++o) {
            const int ox = (o >> 2) & 1, oy = (o >> 1) & 1, oz = o & 1;
            // The sub-cell's vertex 0 in world units from its parent's, projected on the image axes.
            const double w[3] = {0.5 * ox * sc.spacing[0], 0.5 * oy * sc.spacing[1], 0.5 * oz * sc.spacing[2]};
            const double u = (w[0] * sc.cam.u[0] + w[1] * sc.cam.u[1] + w[2] * sc.cam.u[2]) / sc.cam.pixel_size;
            const double v = (w[0] * sc.cam.v[0] + w[1] * sc.cam.v[1] + w[2] * sc.cam.v[2]) / sc.cam.pixel_size;
            const std::array<float, 2> shift = subcellShift(sc.cell_view, ox, oy, oz);
            INFO("sub-cell " << ox << oy << oz);
            CHECK(shift[0] == Approx(u).margin(1e-6));
            CHECK(shift[1] == Approx(v).margin(1e-6));
        }
    }
}

TEST_CASE("a sub-cell's masks are its half-size cell's ray test in the parent's coordinates", "[refine]") {
    std::mt19937 rng(41);
    std::uniform_int_distribution<int> sample(0, 7);
    std::uniform_real_distribution<float> frac(0.0f, 0.999f);
    for (const auto& spec : scenes()) {
        const Scene sc = makeScene(spec.first, spec.second);
        const int K = sc.K;
        long decided = 0, covered = 0;
        for (int shapes = 0; shapes < 120;) {
            uint8_t q[8];
            for (uint8_t& v : q) v = uint8_t(sample(rng));
            float g[3] = {0, 0, 0};
            for (int i = 0; i < 8; ++i)
                for (int k = 0; k < 3; ++k) g[k] += float(q[i]) * (((i >> (2 - k)) & 1) ? 1.0f : -1.0f);
            const float len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
            if (!(len > 0)) continue;
            const float n[3] = {g[0] / len, g[1] / len, g[2] / len};
            const double ne = n[0] * sc.sub_view.e[0] + n[1] * sc.sub_view.e[1] + n[2] * sc.sub_view.e[2];
            FragmentShape s;
            if (!(ne > 0.3 * 2) || !makeFragmentShape(sc.sub_view, n, q, 3.5, &s)) continue;
            ++shapes;
            const int o[3] = {sample(rng) & 1, sample(rng) & 1, sample(rng) & 1};
            const std::array<float, 2> shift = subcellShift(sc.cell_view, o[0], o[1], o[2]);
            const float fu = frac(rng), fv = frac(rng);
            std::vector<uint16_t> masks(size_t(K) * size_t(K), 0);
            const int whole[4] = {0, K - 1, 0, K - 1};
            int rect[4];
            forFragmentMasks(sc.sub_view, s, s.rho, K, fu + shift[0], fv + shift[1], whole, rect,
                             [&](int row, int col, uint32_t m) { masks[size_t(row) * size_t(K) + size_t(col)] = uint16_t(m); });
            for (int row = 0; row < K; ++row)
                for (int col = 0; col < K; ++col)
                    for (int j = 0; j < 4; ++j)
                        for (int i = 0; i < 4; ++i) {
                            const bool in = clearlyCovered(sc, s, s.rho, o, fu, fv, col, row, i, j, 0.05);
                            const bool out = !clearlyCovered(sc, s, s.rho, o, fu, fv, col, row, i, j, -0.05);
                            if (!in && !out) continue;  // within the fixed point's rounding
                            ++decided;
                            covered += in;
                            INFO("sub-cell " << o[0] << o[1] << o[2] << ", pixel " << col << ", " << row << ", sub-sample "
                                             << i << ", " << j);
                            REQUIRE(bool((masks[size_t(row) * size_t(K) + size_t(col)] >> (4 * j + i)) & 1) == in);
                        }
        }
        CHECK(decided > 10000);
        CHECK(covered > 200);
    }
}
