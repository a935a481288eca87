// SPDX-License-Identifier: BSD-3-Clause
// Surface-cell tuples of a volume (render/scene/scene_tuples.h). The cells and their tuples come
// from the traversal's own volume scan (render/cpu/volume_scan.h) on a traversal whose
// quantization is set up as render/renderer.cpp sets up each mode, so the tuples are those the
// bands look up.
#include "render/scene/scene_tuples.h"

#include <algorithm>
#include <cmath>

#include "render/cpu/band.h"
#include "render/cpu/volume_scan.h"
#include "runtime/indexing.h"

namespace isoplane {
namespace {

// Largest integer threshold t with (v > t) == (v > iso) for every integer v in 0..255, clamped to
// -1 (every sample inside) .. 255 (none): the uint8 scan's inside test.
int uint8Threshold(double iso) {
    if (iso < 0) return -1;
    if (iso >= 255) return 255;
    return int(std::floor(iso));
}

// The quantization of t for the volume in options' mode, as the renderer sets it up: cell mode
// reads the volume (uint8 through cell_lut); clamp and scale map uint8 samples through t.lut and
// quantize a copy of other types into quantized.
void setUpScan(Traversal& t, const Volume& vol, const RenderOptions& opt, const QuantMap& map, double level,
               CellQuantLut& cell_lut, std::vector<uint8_t>& quantized) {
    t.dims = vol.dims;
    for (int a = 0; a < 3; ++a) t.cell_end[a] = vol.dims[a] > 1 ? vol.dims[a] - 1 : 0;
    if (opt.quant == QuantMode::Cell) {
        t.cell_quant = true;
        t.data = vol.data;
        t.type = vol.type;
        t.below_max = int(std::floor(level));
        t.threshold_u8 = uint8Threshold(t.iso);
        if (vol.type == ScalarType::UInt8) {
            cell_lut = buildCellQuantLut(t.iso, level, t.r);
            t.cell_lut = &cell_lut;
        }
        return;
    }
    t.below_max = map.below_max;
    t.type = ScalarType::UInt8;
    if (vol.type == ScalarType::UInt8) {
        t.lut = buildQuantLut(map);
        t.data = vol.data;
        t.threshold_u8 = uint8Threshold(t.iso);
    } else {
        quantized = quantizeVolume(vol, map);
        for (int v = 0; v < 256; ++v) t.lut[v] = uint8_t(v);
        t.data = quantized.data();
        t.threshold_u8 = map.below_max;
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
    QuantMap map = makeClampMap(out.iso, level, r, opt.quant == QuantMode::Clamp ? opt.clamp_step : 1.0);
    if (opt.quant == QuantMode::Scale)
        map = makeScaleMap(out.iso, level, r, std::isnan(opt.window_lo) ? lo : opt.window_lo,
                           std::isnan(opt.window_hi) ? hi : opt.window_hi);
    Traversal t;
    t.iso = out.iso, t.level = level, t.r = r;
    CellQuantLut cell_lut;
    std::vector<uint8_t> quantized;
    setUpScan(t, vol, opt, map, level, cell_lut, quantized);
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
