// SPDX-License-Identifier: BSD-3-Clause
// The traversal outside cell mode (render/cpu/band.h): uint8 samples through the quantization
// table, the volume's own or its quantized copy. In a translation unit of its own.
#include "render/cpu/band_definitions.h"

ISOPLANE_CPU_BAND_INSTANCES(uint8_t, false)
