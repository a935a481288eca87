// SPDX-License-Identifier: BSD-3-Clause
// Surface-cell tuples of a volume (render/scene/scene_tuples.h). The cells and their tuples come
// from the traversal's own volume scan (render/cpu/volume_scan.h) on a traversal whose
// quantization is the frame plan's (planQuantization), so the tuples are those the bands look up.
#include "render/scene/scene_tuples.h"

#include <algorithm>
#include <cmath>

#include "render/cpu/band.h"
#include "render/cpu/volume_scan.h"
#include "render/plan/frame_plan.h"
#include "runtime/indexing.h"

namespace isoplane {
namespace {

// The quantization of t as the renderer plans it (render/plan/frame_plan.h): cell mode reads the
// volume (uint8 through cell_lut); clamp and scale map uint8 samples through t.lut and quantize a
// copy of other types into quantized.
void setUpScan(Traversal& t, const Volume& vol, const QuantizationPlan& q, CellQuantLut& cell_lut,
               std::vector<uint8_t>& quantized) {
    t.dims = vol.dims;
    for (int a = 0; a < 3; ++a) t.cell_end[a] = vol.dims[a] > 1 ? vol.dims[a] - 1 : 0;
    t.cell_quant = q.cell_quant;
    t.type = q.type;
    t.below_max = q.below_max;
    t.threshold_u8 = q.threshold_u8;
    t.lut = q.lut;
    t.data = vol.data;
    if (q.cell_lut) {
        cell_lut = buildCellQuantLut(t.iso, t.level, t.r);
        t.cell_lut = &cell_lut;
    }
    if (q.quantized_copy) {
        quantized = quantizeVolume(vol, q.map);
        t.data = quantized.data();
    }
}

}  // namespace

SceneTuples sceneTuples(const Volume& vol, const RenderOptions& physical, int r, double level) {
    const RenderOptions opt = inStoredUnits(vol, physical);
    SceneTuples out;
    double lo = 0, hi = 0;
    if (!sampleRange(vol, &lo, &hi))
        throw Error(vol.source + ": every sample is NaN, so the volume has no isosurface at any isovalue.");
    out.data_min = lo, out.data_max = hi;
    out.iso = std::isnan(opt.iso) ? 0.5 * (lo + hi) : opt.iso;
    TableInfo info;
    info.r = r, info.level = level;
    const QuantizationPlan q = planQuantization(vol.type, opt, info, lo, hi, out.iso);
    Traversal t;
    t.iso = out.iso, t.level = level, t.r = r;
    CellQuantLut cell_lut;
    std::vector<uint8_t> quantized;
    setUpScan(t, vol, q, cell_lut, quantized);
    dispatchSamples(t, [&](auto kind) {
        using K = decltype(kind);
        forEachSurfaceTuple<typename K::Type, K::kCell>(t, [&](const uint8_t* q) { out.keys.push_back(tupleKey(q)); });
    });
    out.surface_cells = out.keys.size();
    // One key per surface cell (4 bytes each), then counted: sort and run-length.
    std::sort(out.keys.begin(), out.keys.end());
    size_t distinct = 0;
    for (size_t i = 0; i < out.keys.size();) {
        size_t j = i;
        while (j < out.keys.size() && out.keys[j] == out.keys[i]) ++j;
        out.keys[distinct++] = out.keys[i];
        out.cells.push_back(j - i);
        i = j;
    }
    out.keys.resize(distinct);
    return out;
}

}  // namespace isoplane
