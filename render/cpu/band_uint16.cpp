// SPDX-License-Identifier: BSD-3-Clause
// The traversal of uint16 samples (render/cpu/band.h), in a translation unit of its own.
#include "render/cpu/band_definitions.h"

ISOPLANE_CPU_BAND_INSTANCES(uint16_t, true)
