// SPDX-License-Identifier: BSD-3-Clause
// The traversal of int32 samples (render/cpu/band.h), in a translation unit of its own.
#include "render/cpu/band_definitions.h"

ISOPLANE_CPU_BAND_INSTANCES(int32_t, true)
