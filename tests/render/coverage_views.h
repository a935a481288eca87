// SPDX-License-Identifier: BSD-3-Clause
// A coverage view of the 64 x 48 x 80 test grid, as a frame builds it (camera, footprint table
// with the coverage margin, the view's constants), for the tests that draw shapes and masks
// without a renderer: they then test the same view a frame would.
#pragma once

#include <array>

#include "render/camera/camera.h"
#include "render/camera/projection_table.h"
#include "render/coverage.h"

namespace isoplane {

inline CoverageView testCoverageView(double azimuth, double elevation, const std::array<double, 3>& spacing,
                                     double scale) {
    ViewSpec spec;
    spec.azimuth_deg = azimuth, spec.elevation_deg = elevation, spec.scale = scale;
    const Camera cam = makeCamera(spec, {64, 48, 80}, spacing);
    const CellProjection footprint = buildCellProjection(cam, spacing, kMarkerSteps, coverageFootprintMargin(cam, spacing));
    return makeCoverageView(cam, spacing, footprint);
}

}  // namespace isoplane
