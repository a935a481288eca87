// SPDX-License-Identifier: BSD-3-Clause
// The traversal's instantiations for 8- and 16-bit samples (render/cpu/band.h): uint8 through the
// quantization table outside cell mode (every type's path there), and each 8- and 16-bit type in
// cell mode. With render/cpu/band_wide.cpp, one of two translation units of about equal size, so
// that a 2-core build compiles them side by side.
#include "render/cpu/band_definitions.h"

ISOPLANE_CPU_BAND_INSTANCES(uint8_t, false)
ISOPLANE_CPU_BAND_INSTANCES(uint8_t, true)
ISOPLANE_CPU_BAND_INSTANCES(int8_t, true)
ISOPLANE_CPU_BAND_INSTANCES(int16_t, true)
ISOPLANE_CPU_BAND_INSTANCES(uint16_t, true)
