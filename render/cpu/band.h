// SPDX-License-Identifier: BSD-3-Clause
// The traversal's entry points per sample type and quantization, behind traversal.h's functions.
// The (T, kCellQuant) pairs are instantiated through band_definitions.h in two translation units
// of about equal size (render/cpu/band_narrow.cpp, band_wide.cpp), which a build compiles side by
// side. dispatchSamples picks the instantiation a traversal's data and quantization need.
// Internal to the renderer.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "formats/volume/scalar_type.h"
#include "render/traversal.h"

namespace isoplane {

// traverseBand by the volume scan, for samples T (the quantized uint8 copy outside cell mode) and
// cell quantization kCellQuant; the rows already cleared.
template <class T, bool kCellQuant>
void traverseBandOf(Traversal& t, int row0, int row1, Image& image, BandCounters& counters,
                    std::vector<PixelEvent>* log);

// traverseBand from the kept cells (t.surface_cells), whatever the sample type: they read no
// samples (their tuples, offsets and normals are kept, and refinement, which reads samples, does
// not keep cells), so their band loop is compiled once per operator (render/cpu/band_wide.cpp).
void traverseKeptBand(Traversal& t, int row0, int row1, Image& image, BandCounters& counters,
                      std::vector<PixelEvent>* log);

// The surface cells of each of the n blocks into counts, stopping early when t.cancelled().
template <class T, bool kCellQuant>
void countSurfaceCellsOf(Traversal& t, Image& image, const BlockVisit* blocks, size_t n, uint32_t* counts);

// Fills the kept cells of each of the n blocks with kept[k] >= 0 into out.blocks[kept[k]] and
// tuples (see collectSurfaceCells), stopping early when t.cancelled().
template <class T, bool kCellQuant>
void fillSurfaceCellsOf(Traversal& t, Image& image, const BlockVisit* blocks, const int32_t* kept, size_t n,
                        SurfaceCells& out, LargeArray<std::array<uint8_t, 8>>& tuples);

// The traversal's sample type T and quantization, as a tag.
template <class T, bool kCellQuant>
struct SampleKind {
    using Type = T;
    static constexpr bool kCell = kCellQuant;
};

// f(SampleKind<T, kCellQuant>{}) for t's data and quantization: outside cell mode the data are
// uint8 (the volume's, or its quantized copy).
template <class F>
void dispatchSamples(const Traversal& t, F&& f) {
    if (!t.cell_quant) return f(SampleKind<uint8_t, false>{});
    return visitScalar(t.type, [&](auto tag) { return f(SampleKind<typename decltype(tag)::type, true>{}); });
}

}  // namespace isoplane
