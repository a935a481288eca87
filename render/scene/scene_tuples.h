// SPDX-License-Identifier: BSD-3-Clause
// The quantized 8-tuples a volume's surface cells present to the renderer, for scene tables
// (tables that model only what a scene needs). The quantization is the renderer's own
// (render/quantize.h), with the same options and defaults as render/renderer.h's RenderOptions,
// so a scene table built from these tuples answers every look-up of any view of that volume.
#pragma once

#include <cstdint>
#include <vector>

#include "formats/volume/volume.h"
#include "render/renderer.h"

namespace isoplane {

struct SceneTuples {
    std::vector<uint32_t> keys;  // distinct tupleKey()s, sorted
    std::vector<uint64_t> cells; // how many surface cells present each key
    uint64_t surface_cells = 0;  // cells with vertices on both sides of iso
    double iso = 0;              // the isovalue used in stored units (options.iso, or the data's midpoint)
    double data_min = 0, data_max = 0;  // the samples' range in stored units, NaN left out
};

// Throws isoplane::Error on an impossible option (as the renderer would), and naming the volume
// when every sample is NaN.
SceneTuples sceneTuples(const Volume& volume, const RenderOptions& options, int r, double level);

}  // namespace isoplane
