// SPDX-License-Identifier: BSD-3-Clause
// The smooth normal of VTK's contour filters and of volume renderers: at each of a cell's 8 corner
// samples the central-difference gradient of the samples (one-sided differences on the volume's
// border), interpolated trilinearly at a point of the cell. Unlike the cell's own trilinear
// gradient (render/reference/trilinear_cell.h) it is continuous across cell faces, so the second
// reference mode does not favour a renderer that shades each cell by its own interpolant.
#pragma once

#include <array>
#include <cstddef>

#include "formats/volume/volume.h"

namespace isoplane {

// The gradient per index unit, like SurfaceHit::gradient: the caller's division by the spacing
// makes each corner's term the world-space difference (v[i+1] - v[i-1]) / (2 spacing), or
// (v[i+1] - v[i]) / spacing on the border. cell is the cell's lowest corner (each coordinate at
// most dims - 2), local the point in cell coordinates [0, 1]^3. The volume needs at least 2
// samples on every axis.
std::array<double, 3> centralDifferenceGradient(const Volume& volume, const std::array<size_t, 3>& cell,
                                                const std::array<double, 3>& local);

}  // namespace isoplane
