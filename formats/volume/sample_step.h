// SPDX-License-Identifier: BSD-3-Clause
// A coarse copy of a volume for previews: every N-th sample along each axis.
#pragma once

#include <cstddef>

#include "formats/volume/volume.h"

namespace isoplane {

// Samples (N i, N j, N k) of v, at N times its spacing, so that each kept sample keeps its world
// position (the world box loses less than N spacings along an axis whose last sample is not
// kept): dims (d - 1) / N + 1; type, value scaling, orientation and source as v's; a copy that
// owns its samples. step 1 gives v itself.
Volume everyNthSample(const Volume& v, size_t step);

}  // namespace isoplane
