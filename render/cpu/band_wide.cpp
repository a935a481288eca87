// SPDX-License-Identifier: BSD-3-Clause
// The traversal's instantiations for 32- and 64-bit samples in cell mode (render/cpu/band.h), and
// the kept cells' band loop, once per operator: the kept cells read no samples (their tuples,
// offsets and normals are kept, and refinement, which reads samples, keeps no cells), so the loop's
// sample type parameter is uint8_t for every volume and nothing reads t.data through it. See
// render/cpu/band_narrow.cpp for why two units.
#include "render/cpu/band_definitions.h"

ISOPLANE_CPU_BAND_INSTANCES(int32_t, true)
ISOPLANE_CPU_BAND_INSTANCES(uint32_t, true)
ISOPLANE_CPU_BAND_INSTANCES(float, true)
ISOPLANE_CPU_BAND_INSTANCES(double, true)

namespace isoplane {

void traverseKeptBand(Traversal& t, int row0, int row1, Image& image, BandCounters& counters,
                      std::vector<PixelEvent>* log) {
    if (!t.layers.empty()) {  // several layers, each from its own kept cells
        LayeredBandLoop<uint8_t, false, KeptCellSource<uint8_t, OverOperator>>(t, row0, row1, image, counters, log).run();
        return;
    }
    visitOperator(t.composite, [&](auto op) {
        using Op = typename decltype(op)::type;
        BandLoop<uint8_t, false, Op, KeptCellSource<uint8_t, Op>>(t, row0, row1, image, counters, log).run();
    });
}

}  // namespace isoplane
