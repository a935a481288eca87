// SPDX-License-Identifier: BSD-3-Clause
// The cut-aways the cut tests build: a crop box from its three ranges (the --crop form, sample
// indices) and one clip plane (the --clip form: the world points with n.p <= d are kept), so that
// every test states its scene in the command line's terms.
#pragma once

#include "render/scene_options.h"

namespace isoplane {

inline Cutaway crop(double x0, double x1, double y0, double y1, double z0, double z1) {
    Cutaway c;
    c.has_crop = true;
    c.crop = {{{x0, x1}, {y0, y1}, {z0, z1}}};
    return c;
}

inline Cutaway clip(double nx, double ny, double nz, double d) {
    Cutaway c;
    c.planes = {{nx, ny, nz, d}};
    return c;
}

}  // namespace isoplane
