// SPDX-License-Identifier: BSD-3-Clause
// The plane a cut cell is drawn with (render/cpu/cut_cell_plane.h): for a linear field it is the
// field's level set exactly, on the side asked for; it is refused where it does not face the eye
// or is not defined.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <limits>

#include "render/camera/camera.h"
#include "render/camera/projection_table.h"
#include "render/cpu/cut_cell_plane.h"

using namespace isoplane;

namespace {

CoverageView viewOf(double azimuth, double elevation) {
    const std::array<double, 3> spacing{1, 1, 1};
    ViewSpec spec;
    spec.azimuth_deg = azimuth, spec.elevation_deg = elevation;
    const Camera cam = makeCamera(spec, {64, 64, 64}, spacing);
    const CellProjection footprint = buildCellProjection(cam, spacing, kMarkerSteps, coverageFootprintMargin(cam, spacing));
    return makeCoverageView(cam, spacing, footprint);
}

// The samples of f(x) = g.x + b at the cell's vertices (vertex i = 4x + 2y + z).
std::array<float, 8> linearCell(const std::array<float, 3>& g, float b) {
    std::array<float, 8> v{};
    for (int i = 0; i < 8; ++i) v[size_t(i)] = g[0] * float((i >> 2) & 1) + g[1] * float((i >> 1) & 1) + g[2] * float(i & 1) + b;
    return v;
}

double dotE(const CoverageView& view, const float n[3]) {
    return n[0] * view.e[0] + n[1] * view.e[1] + n[2] * view.e[2];
}

}  // namespace

TEST_CASE("cut cell plane: a linear field's cell is drawn with the field's own level set") {
    const CoverageView view = viewOf(30, 20);
    // A gradient far from any table normal's direction; iso crosses the cell obliquely.
    const std::array<float, 3> g{0.83f, 0.41f, 0.27f};
    const float len = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    const std::array<float, 8> v = linearCell(g, -0.4f);
    const float iso = 0.35f;
    for (bool back : {false, true}) {
        CutCellPlane plane;
        const bool facing = dotE(view, g.data()) > 0 ? !back : back;
        REQUIRE(cutCellPlane(view, v.data(), iso, back, &plane) == facing);
        if (!facing) continue;
        const float sign = back ? -1.0f : 1.0f;
        for (int k = 0; k < 3; ++k) CHECK(plane.shape.normal[k] == Approx(sign * g[size_t(k)] / len).margin(1e-6));
        // The level set g.x = iso - b, along the unit normal.
        CHECK(plane.rho == Approx(sign * (iso + 0.4f) / len).margin(1e-5));
        CHECK(plane.shape.back_side == (back ? 1 : 0));
        CHECK(dotE(view, plane.shape.normal) > 0);
    }
}

TEST_CASE("cut cell plane: the side facing away, no crossing and a vanishing gradient are refused") {
    const CoverageView view = viewOf(30, 20);
    const std::array<float, 3> g{0.5f, 0.7f, -0.2f};
    const std::array<float, 8> v = linearCell(g, 0);
    CutCellPlane plane;
    // Exactly one side of a plane faces the eye.
    CHECK(cutCellPlane(view, v.data(), 0.4f, false, &plane) != cutCellPlane(view, v.data(), 0.4f, true, &plane));
    // The level lies above every sample: no edge crossing.
    CHECK_FALSE(cutCellPlane(view, v.data(), 5.0f, false, &plane));
    CHECK_FALSE(cutCellPlane(view, v.data(), 5.0f, true, &plane));
    // A saddle whose gradient vanishes at its crossings' centroid (the cell's centre).
    const std::array<float, 8> saddle{1, -1, -1, 1, -1, 1, 1, -1};
    CHECK_FALSE(cutCellPlane(view, saddle.data(), 0.0f, false, &plane));
    CHECK_FALSE(cutCellPlane(view, saddle.data(), 0.0f, true, &plane));
    const float inf = std::numeric_limits<float>::infinity();
    const std::array<float, 8> infinite{0, 0, 0, 0, inf, inf, inf, inf};
    CHECK_FALSE(cutCellPlane(view, infinite.data(), 1.0f, false, &plane));
}
