// SPDX-License-Identifier: BSD-3-Clause
// The fragment's footprint bounds (render/coverage.h, FragmentShape::bbox, and the rectangle
// render/fragment_masks.h derives from it): they must contain every pixel the fragment covers,
// for every plane offset planeOffset may choose (within kPlaneShift of the tuple's), every marker
// position and every view. Checked against the ray-plane-cell test in double precision over the
// whole K x K footprint, not only inside the rectangle.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "render/coverage.h"
#include "render/fragment_masks.h"
#include "render/camera/projection_table.h"
#include "render/camera/camera.h"
#include "tests/render/random_shapes.h"

using namespace isoplane;

namespace {

struct Scene {
    CoverageView view;
    int K = 0;
};

Scene makeScene(const ViewSpec& spec, const std::array<double, 3>& spacing) {
    const Camera cam = makeCamera(spec, {64, 64, 64}, spacing);
    const CellProjection footprint = buildCellProjection(cam, spacing, kMarkerSteps, coverageFootprintMargin(cam, spacing));
    return Scene{makeCoverageView(cam, spacing, footprint), footprint.K};
}

// A random facing fragment of a tuple at level 3.5 (r = 8), not grazing the view.
bool randomShape(const CoverageView& view, std::mt19937& rng, FragmentShape* shape) {
    return randomFacingShape(view, rng, 0.3, shape);
}

// Whether the ray through sub-sample (i, j) of pixel (col, row) meets n.x = rho inside the
// dilated cell, by more than `margin` cells from its faces (0: outside or undecided).
bool clearlyCovered(const CoverageView& view, const FragmentShape& s, float rho, float fu, float fv, int col, int row,
                    int i, int j, double margin) {
    const double n[3] = {s.normal[0], s.normal[1], s.normal[2]};
    double ne = 0, na = 0, nb = 0;
    for (int k = 0; k < 3; ++k) ne += n[k] * view.e[k], na += n[k] * view.a[k], nb += n[k] * view.b[k];
    const double su = col + (2 * i + 1) / 8.0 - (view.vertex0[0] + fu);
    const double sv = row + (2 * j + 1) / 8.0 - (view.vertex0[1] + fv);
    const double t = (rho - su * na - sv * nb) / ne;
    for (int k = 0; k < 3; ++k) {
        const double x = su * view.a[k] + sv * view.b[k] + t * view.e[k];
        if (!(x + view.dilation > margin && 1 + view.dilation - x > margin)) return false;
    }
    return true;
}

// Checks one fragment at one offset and marker position; returns the clearly covered sub-samples.
int checkFragment(const Scene& scene, const FragmentShape& s, float rho, float fu, float fv) {
    const int K = scene.K;
    std::vector<uint16_t> masks(size_t(K) * size_t(K), 0);
    const int whole[4] = {0, K - 1, 0, K - 1};
    int rect[4];
    forFragmentMasks(scene.view, s, rho, K, fu, fv, whole, rect,
                     [&](int row, int col, uint32_t m) { masks[size_t(row) * size_t(K) + size_t(col)] = uint16_t(m); });
    int covered = 0;
    for (int row = 0; row < K; ++row)
        for (int col = 0; col < K; ++col)
            for (int j = 0; j < 4; ++j)
                for (int i = 0; i < 4; ++i) {
                    if (!clearlyCovered(scene.view, s, rho, fu, fv, col, row, i, j, 0.03)) continue;
                    ++covered;
                    INFO("pixel " << col << ", " << row << " sub-sample " << i << ", " << j << "; rect " << rect[0]
                                  << ".." << rect[1] << " x " << rect[2] << ".." << rect[3] << "; rho - tuple's "
                                  << rho - s.rho);
                    REQUIRE(col >= rect[0]);
                    REQUIRE(col <= rect[1]);
                    REQUIRE(row >= rect[2]);
                    REQUIRE(row <= rect[3]);
                    REQUIRE(((masks[size_t(row) * size_t(K) + size_t(col)] >> (4 * j + i)) & 1) == 1);
                }
    return covered;
}

}  // namespace

TEST_CASE("coverage bounds: every covered pixel lies in the fragment's rectangle, at every allowed offset",
          "[coverage]") {
    const std::vector<std::pair<ViewSpec, std::array<double, 3>>> scenes = {
        {ViewSpec{30, 20, false, {0, 0, -1}, 1.0}, {1, 1, 1}},
        {ViewSpec{-70, 55, false, {0, 0, -1}, 1.3}, {1, 1, 1}},
        {ViewSpec{160, -35, false, {0, 0, -1}, 1.0}, {1, 1, 2}},
        {ViewSpec{0, 0, true, {0.3, -0.2, -1}, 0.7}, {1.5, 1, 1}},
    };
    for (const auto& sc : scenes) {
        const Scene scene = makeScene(sc.first, sc.second);
        INFO("view " << sc.first.azimuth_deg << ", " << sc.first.elevation_deg << ", K " << scene.K);
        std::mt19937 rng(23);
        std::uniform_real_distribution<float> frac(0.0f, 0.999f);
        long covered = 0;
        int shapes = 0;
        while (shapes < 150) {
            FragmentShape s;
            if (!randomShape(scene.view, rng, &s)) continue;
            ++shapes;
            const float shift = float(kPlaneShift);
            for (float rho : {s.rho - shift, s.rho - 0.5f * shift, s.rho, s.rho + 0.5f * shift, s.rho + shift})
                covered += checkFragment(scene, s, rho, frac(rng), frac(rng));
        }
        CHECK(covered > 5000);
    }
}

TEST_CASE("coverage bounds: the rectangle follows the marker's position on each axis on its own", "[coverage]") {
    // The same fragment at markers that differ in u only, or in v only: its rectangle moves by
    // whole pixels along that axis alone, as its covered pixels do.
    const Scene scene = makeScene(ViewSpec{35, 25, false, {0, 0, -1}, 1.0}, {1, 1, 1});
    const int K = scene.K;
    std::mt19937 rng(7);
    int moved_u = 0, moved_v = 0, shapes = 0;
    while (shapes < 200) {
        FragmentShape s;
        if (!randomShape(scene.view, rng, &s)) continue;
        ++shapes;
        const int whole[4] = {0, K - 1, 0, K - 1};
        auto rectAt = [&](float fu, float fv, int out[4]) { forFragmentMasks(scene.view, s, s.rho, K, fu, fv, whole, out, [](int, int, uint32_t) {}); };
        int base[4], u_only[4], v_only[4];
        rectAt(0.1f, 0.1f, base);
        rectAt(0.9f, 0.1f, u_only);
        rectAt(0.1f, 0.9f, v_only);
        CHECK(u_only[2] == base[2]);
        CHECK(u_only[3] == base[3]);
        CHECK(v_only[0] == base[0]);
        CHECK(v_only[1] == base[1]);
        moved_u += u_only[0] != base[0] || u_only[1] != base[1];
        moved_v += v_only[2] != base[2] || v_only[3] != base[3];
        for (float fu : {0.1f, 0.9f})
            for (float fv : {0.1f, 0.9f}) checkFragment(scene, s, s.rho, fu, fv);
    }
    CHECK(moved_u > 20);
    CHECK(moved_v > 20);
}

TEST_CASE("coverage bounds: a sub-cell's bounds lie within its half-size projection", "[coverage][refine]") {
    // A sub-cell's screen offsets from its vertex 0 are half its parent's: its dilated corners
    // project inside half the parent's dilated box, and so must every bound.
    for (const auto& spec : {ViewSpec{30, 20, false, {0, 0, -1}, 1.0}, ViewSpec{-120, 50, false, {0, 0, -1}, 1.4}}) {
        const Scene scene = makeScene(spec, {1, 1, 1});
        const CoverageView sub = makeSubcellView(scene.view, scene.K);
        double box[4] = {HUGE_VAL, -HUGE_VAL, HUGE_VAL, -HUGE_VAL};
        for (const auto& c : scene.view.corner_screen) {
            box[0] = std::min(box[0], c[0] / 2), box[1] = std::max(box[1], c[0] / 2);
            box[2] = std::min(box[2], c[1] / 2), box[3] = std::max(box[3], c[1] / 2);
        }
        std::mt19937 rng(3);
        for (int shapes = 0; shapes < 200;) {
            FragmentShape s;
            if (!randomShape(sub, rng, &s)) continue;
            ++shapes;
            INFO("bounds " << s.bbox[0] << " " << s.bbox[1] << " " << s.bbox[2] << " " << s.bbox[3] << " (1/256 pixel)");
            CHECK(s.bbox[0] >= std::floor(box[0] * 256) - 1);
            CHECK(s.bbox[1] <= std::ceil(box[1] * 256) + 1);
            CHECK(s.bbox[2] >= std::floor(box[2] * 256) - 1);
            CHECK(s.bbox[3] <= std::ceil(box[3] * 256) + 1);
        }
    }
}
