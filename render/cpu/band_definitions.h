// SPDX-License-Identifier: BSD-3-Clause
// The definitions of render/cpu/band.h's entry points, included only by the thin translation
// units that instantiate them (render/cpu/band_narrow.cpp, band_wide.cpp): ISOPLANE_CPU_BAND_INSTANCES(T, cell)
// instantiates all three for one sample type and quantization.
#pragma once

#include "render/cpu/band.h"
#include "render/cpu/band_loop.h"
#include "render/cpu/layered_band_loop.h"
#include "render/cpu/surface_collection.h"

namespace isoplane {

template <class T, bool kCellQuant>
void traverseBandOf(Traversal& t, int row0, int row1, Image& image, BandCounters& counters,
                    std::vector<PixelEvent>* log) {
    if (!t.layers.empty()) {  // several layers: one loop over all of them
        LayeredBandLoop<T, kCellQuant>(t, row0, row1, image, counters, log).run();
        return;
    }
    // One band loop per operator of the list (render/ops/operators.h).
    visitOperator(t.composite, [&](auto op) {
        using Op = typename decltype(op)::type;
        BandLoop<T, kCellQuant, Op, VolumeScanSource<T, kCellQuant, Op>>(t, row0, row1, image, counters, log).run();
    });
}

template <class T, bool kCellQuant>
void countSurfaceCellsOf(Traversal& t, Image& image, const BlockVisit* blocks, size_t n, uint32_t* counts) {
    BandCounters unused;
    SurfaceCollector<T, kCellQuant> collector(BandContext(t, 0, t.height, image, unused, nullptr));
    for (size_t b = 0; b < n && !t.cancelled(); ++b) counts[b] = collector.countBlock(blocks[b]);
}

template <class T, bool kCellQuant>
void fillSurfaceCellsOf(Traversal& t, Image& image, const BlockVisit* blocks, const int32_t* kept, size_t n,
                        SurfaceCells& out, LargeArray<std::array<uint8_t, 8>>& tuples) {
    BandCounters unused;
    SurfaceCollector<T, kCellQuant> collector(BandContext(t, 0, t.height, image, unused, nullptr));
    for (size_t b = 0; b < n && !t.cancelled(); ++b)
        if (kept[b] >= 0) collector.fillBlock(blocks[b], out, tuples, out.blocks[size_t(kept[b])]);
}

}  // namespace isoplane

#define ISOPLANE_CPU_BAND_INSTANCES(T, cell)                                                                   \
    namespace isoplane {                                                                                       \
    template void traverseBandOf<T, cell>(Traversal&, int, int, Image&, BandCounters&, std::vector<PixelEvent>*); \
    template void countSurfaceCellsOf<T, cell>(Traversal&, Image&, const BlockVisit*, size_t, uint32_t*);      \
    template void fillSurfaceCellsOf<T, cell>(Traversal&, Image&, const BlockVisit*, const int32_t*, size_t,    \
                                              SurfaceCells&, LargeArray<std::array<uint8_t, 8>>&);            \
    }
