// SPDX-License-Identifier: BSD-3-Clause
// The traversal from the kept cells (render/cpu/band.h), once per compositing operator. The
// sample type parameter is uint8_t for every volume: nothing in this loop reads t.data through it
// (the kept cells hold what the samples would give; RealNormals reads samples only without kept
// cells, refinement only in a traversal that keeps none).
#include "render/cpu/band_definitions.h"

namespace isoplane {

void traverseKeptBand(Traversal& t, int row0, int row1, Image& image, BandCounters& counters,
                      std::vector<PixelEvent>* log) {
    constexpr CompositeMode kAdd = CompositeMode::Add, kCoverage = CompositeMode::Coverage;
    if (t.composite == kAdd)
        BandLoop<uint8_t, false, kAdd, KeptCellSource<uint8_t, kAdd>>(t, row0, row1, image, counters, log).run();
    else
        BandLoop<uint8_t, false, kCoverage, KeptCellSource<uint8_t, kCoverage>>(t, row0, row1, image, counters, log).run();
}

}  // namespace isoplane
