// SPDX-License-Identifier: BSD-3-Clause
// Surface-cell tuples of a volume (render/scene/scene_tuples.h). One pass over the cells; the
// quantization follows render/renderer.cpp's set-up of each mode.
#include "render/scene/scene_tuples.h"

#include <algorithm>
#include <cmath>

#include "runtime/indexing.h"

namespace isoplane {
namespace {

template <class T>
void collect(const Volume& vol, const T* data, double iso, const RenderOptions& opt, const QuantMap* map, int r,
             double level, std::vector<uint32_t>& keys, uint64_t& surface) {
    const size_t X = vol.dims[0], Y = vol.dims[1], Z = vol.dims[2];
    const int below_max = int(std::floor(level));
    for (size_t z = 0; z + 1 < Z; ++z)
        for (size_t y = 0; y + 1 < Y; ++y)
            for (size_t x = 0; x + 1 < X; ++x) {
                double v[8];
                bool above = false, below = false;
                for (int k = 0; k < 8; ++k) {
                    v[k] = double(data[(x + ((k >> 2) & 1)) + X * ((y + ((k >> 1) & 1)) + Y * (z + (k & 1)))]);
                    (v[k] > iso ? above : below) = true;
                }
                if (!(above && below)) continue;
                ++surface;
                uint8_t q[8];
                if (opt.quant == QuantMode::Cell) quantizeCell(v, iso, level, r, below_max, q);
                else
                    for (int k = 0; k < 8; ++k) q[k] = quantize(*map, v[k]);
                keys.push_back(tupleKey(q));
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
    switch (vol.type) {
        case ScalarType::Int8: collect(vol, vol.as<int8_t>(), out.iso, opt, &map, r, level, out.keys, out.surface_cells); break;
        case ScalarType::UInt8: collect(vol, vol.as<uint8_t>(), out.iso, opt, &map, r, level, out.keys, out.surface_cells); break;
        case ScalarType::Int16: collect(vol, vol.as<int16_t>(), out.iso, opt, &map, r, level, out.keys, out.surface_cells); break;
        case ScalarType::UInt16: collect(vol, vol.as<uint16_t>(), out.iso, opt, &map, r, level, out.keys, out.surface_cells); break;
        case ScalarType::Int32: collect(vol, vol.as<int32_t>(), out.iso, opt, &map, r, level, out.keys, out.surface_cells); break;
        case ScalarType::UInt32: collect(vol, vol.as<uint32_t>(), out.iso, opt, &map, r, level, out.keys, out.surface_cells); break;
        case ScalarType::Float32: collect(vol, vol.as<float>(), out.iso, opt, &map, r, level, out.keys, out.surface_cells); break;
        case ScalarType::Float64: collect(vol, vol.as<double>(), out.iso, opt, &map, r, level, out.keys, out.surface_cells); break;
    }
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
